"""Peer benchmark: Exudyn's Hurty–Craig–Bampton reduction against cmsgen's constraint mode set
on the same solid component, same boundary nodes, same mode count, same process (issue 18).

    python benchmarks/bench_exudyn.py [--elements 130 11 11] [--modes 20] [--repeat 1]
                                      [--also-default]

Exudyn (https://github.com/jgerstmayr/EXUDYN) is **not** a cmsgen dependency: install it in
the environment that runs this script (``pip install exudyn``); without it the script says so
and stops.

The component: a free steel block 2 m × 0.15 m × 0.15 m of trilinear hexahedra
(:func:`cmsgen.fe.hexa.solid_block`, 3 DOFs per node; 130 × 11 × 11 elements = 56,592 DOFs
by default) with its two end faces as interfaces.

- **Exudyn**: ``FEMinterface`` with the block's nodes (``'Position'``) and its 3-DOF ``K``,
  ``M`` set directly, then ``ComputeHurtyCraigBamptonModes([face0, face1], modes,
  computationMode=RBE2, excludeRigidBodyMotion=False)``: 6 static modes per face (the face
  moved rigidly about its mid-point, the interior solved statically) and ``modes`` eigenmodes
  of the interior with both faces fixed.
- **cmsgen**: each face joined to a centre node at the same mid-point by an RBE2 spider
  (:func:`cmsgen.fe.spider.rbe2`), then the constraint set
  (:func:`cmsgen.modes.modeset.reduce_component`, no cache): 6 constraint modes per
  interface and ``modes`` fixed-interface normal modes.

Both bases span the same space (a face rigid about its mid-point is the RBE2 spider; the
interior's static response and its fixed-face modes are the same), so the eigenvalues of
the two reduced models ``Ψᵀ K Ψ``, ``Ψᵀ M Ψ`` agree to the eigen-solvers' accuracy: the
script checks them (flexible modes) and times both reductions, best of ``--repeat``.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time

import numpy as np
import scipy.linalg as sla


def _exudyn():
    try:
        import exudyn
        from exudyn.FEM import FEMinterface, HCBstaticModeSelection
    except ImportError:
        raise SystemExit("bench_exudyn: Exudyn is not installed in this environment "
                         f"({sys.executable}): pip install exudyn (it is not a cmsgen "
                         "dependency)") from None
    return exudyn, FEMinterface, HCBstaticModeSelection


def reduced_hz(basis: np.ndarray, k, m) -> np.ndarray:
    """Frequencies (Hz) of the reduced model (Ψᵀ K Ψ, Ψᵀ M Ψ), ascending."""
    kr, mr = basis.T @ (k @ basis), basis.T @ (m @ basis)
    lam = sla.eigh(0.5 * (kr + kr.T), 0.5 * (mr + mr.T), eigvals_only=True)
    return np.sqrt(np.abs(lam)) / (2 * np.pi)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--elements", type=int, nargs=3, default=[130, 11, 11])
    p.add_argument("--modes", type=int, default=20)
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--also-default", action="store_true",
                   help="also time cmsgen's default constraint set (imaginary constraints)")
    a = p.parse_args()
    exudyn, FEMinterface, HCB = _exudyn()

    from cmsgen.fe.hexa import solid_block
    from cmsgen.fe.rigid import rigid_body_modes
    from cmsgen.fe.spider import rbe2
    from cmsgen.modes import Interface
    from cmsgen.modes.modeset import reduce_component

    size = (2.0, 0.15, 0.15)
    fe = solid_block(size, tuple(a.elements), 2.1e11, 0.3, 7850.0)
    x = fe.coords[:, 0]
    faces = [np.flatnonzero(np.isclose(x, 0.0)), np.flatnonzero(np.isclose(x, size[0]))]
    mids = [fe.coords[f].mean(axis=0) for f in faces]
    active = np.flatnonzero(~fe.absent)               # ux uy uz of every node, node-major
    k3 = fe.stiffness[active][:, active].tocsr()
    m3 = fe.mass[active][:, active].tocsr()
    n_dof = int(active.size)

    def run_exudyn() -> np.ndarray:
        fem = FEMinterface()
        fem.nodes = {"Position": np.array(fe.coords)}
        fem.stiffnessMatrix, fem.massMatrix = k3, m3
        fem.ComputeHurtyCraigBamptonModes([f.tolist() for f in faces], a.modes,
                                          computationMode=HCB.RBE2,
                                          excludeRigidBodyMotion=False)
        return fem.modeBasis["matrix"]

    centre = int(fe.node_ids.max()) + 1

    def run_cmsgen(imaginary):
        sp_fe = fe
        for j, (f, mid) in enumerate(zip(faces, mids, strict=True)):
            sp_fe = rbe2(sp_fe, centre + j, mid, fe.node_ids[f])
        # face 0 the component's junction (inboard), face 1 where another attaches: the
        # synthesis's basis Z = [Φ | Φ_r(J)] (cmsgen.synthesis.blocks)
        joints = [Interface(centre, np.eye(3), (True, True, True), inboard=True),
                  Interface(centre + 1, np.eye(3), (True, True, True), inboard=False)]
        ms = reduce_component(sp_fe, joints, [], "constraint", a.modes, imaginary)
        rigid = rigid_body_modes(sp_fe.coords, mids[0])
        rigid[sp_fe.absent] = 0.0
        return sp_fe, np.hstack([np.asarray(ms.vectors), rigid])

    # plain II-10 (imaginary = ()): Craig–Bampton's basis; default: imaginary constraints at
    # the node nearest the centre of mass (II-12), what `cmsgen eig` uses for this component
    variants = {"exudyn": run_exudyn, "cmsgen": lambda: run_cmsgen(())}
    if a.also_default:
        variants["cmsgen-H"] = lambda: run_cmsgen(None)
    times: dict[str, list[float]] = {k: [] for k in variants}
    cpu: dict[str, list[float]] = {k: [] for k in variants}    # robust to other jobs' load
    out = {}
    for _ in range(a.repeat):                         # alternate, best of each
        for name, fn in variants.items():
            t0, c0 = time.perf_counter(), time.process_time()
            out[name] = fn()
            times[name].append(time.perf_counter() - t0)
            cpu[name].append(time.process_time() - c0)
    psi = out["exudyn"]
    hz = {"exudyn": reduced_hz(psi, k3, m3)}
    for name in variants.keys() - {"exudyn"}:
        sp_fe, z = out[name]
        hz[name] = reduced_hz(z, sp_fe.stiffness, sp_fe.mass)
    flex = slice(6, None)                            # 6 rigid-body modes of the free block
    best = {k: min(v) for k, v in times.items()}

    def diff(name: str) -> float:
        """Largest relative difference over Exudyn's flexible frequencies (the lowest ones of
        a larger basis)."""
        ref = hz["exudyn"][flex]
        return float(np.max(np.abs(hz[name][6:6 + ref.size] - ref) / ref))

    print(f"## Exudyn HCB against cmsgen's constraint set ({time.strftime('%Y-%m-%d')}, "
          f"{platform.node()}, Python {platform.python_version()}, Exudyn "
          f"{exudyn.__version__}, load average {os.getloadavg()[0]:.1f})\n")
    print(f"Solid block {size[0]} × {size[1]} × {size[2]} m, {a.elements[0]} × "
          f"{a.elements[1]} × {a.elements[2]} hexahedra: {n_dof:,} DOFs; two end faces of "
          f"{faces[0].size} nodes each (RBE2); {a.modes} eigenmodes; best of {a.repeat}.\n")
    print("| reduction | columns | time (s) | time ratio | max rel. freq. diff. |")
    print("|---|---|---|---|---|")
    print(f"| Exudyn `ComputeHurtyCraigBamptonModes` (RBE2) (baseline) | {psi.shape[1]} | "
          f"{best['exudyn']:.2f} | 1.00 | — |")
    print(f"| cmsgen RBE2 spiders + constraint set, plain II-10 (Craig–Bampton) | "
          f"{out['cmsgen'][1].shape[1]} | {best['cmsgen']:.2f} | "
          f"{best['cmsgen'] / best['exudyn']:.2f} | {diff('cmsgen'):.1e} |")
    if "cmsgen-H" in variants:
        print(f"| cmsgen, default imaginary constraint at the centre of mass (II-12; another "
              f"basis) | {out['cmsgen-H'][1].shape[1]} | {best['cmsgen-H']:.2f} | "
              f"{best['cmsgen-H'] / best['exudyn']:.2f} | {diff('cmsgen-H'):.1e} |")
    print(f"\nReduced models' {hz['exudyn'][flex].size} flexible frequencies: "
          f"{hz['exudyn'][6]:.3f} … {hz['exudyn'][-1]:.1f} Hz. cmsgen (plain II-10) takes "
          f"{best['cmsgen'] / best['exudyn']:.2f} of Exudyn's time (Exudyn "
          f"{best['exudyn'] / best['cmsgen']:.2f}×). All times (s): "
          + ", ".join(f"{k} {[round(t, 2) for t in v]}" for k, v in times.items())
          + "; CPU (s): " + ", ".join(f"{k} {[round(t, 2) for t in v]}" for k, v in cpu.items())
          + ".")
    if diff("cmsgen") > 1e-6:
        raise SystemExit(f"the Craig–Bampton bases disagree: {diff('cmsgen'):.2e}")


if __name__ == "__main__":
    main()
