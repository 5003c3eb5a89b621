"""Simulate the FMU of a spinning panel with fmpy and check it against the generated C.

Run: ``python docs/scripts/simulate.py [--fmi 2|3] [--plot spin.png]`` (20 s, most of it
compiling; needs the ``fmu`` extra: ``pip install -e '.[fmu]'``). The structure is a rigid hub
clamped in inertial space carrying a 6 m aluminium tube (Ø 30 × 2 mm, two fixed-interface modes,
0.80 Hz and 3.49 Hz in the assembly) on a free z axis. From rest, with a small initial
deflection of its first mode, the panel is spun up for 2 s by a constant joint torque of 1 N·m
while constant tip forces of 0.5 N (y) and 0.2 N (z) bend it.

1. ``cmsgen.api.fmu`` writes ``spin.fmu`` (FMI 2.0 Model Exchange, or 3.0 with ``--fmi 3``);
2. ``fmpy.validate_fmu`` checks it, and ``fmpy.simulate_fmu`` integrates it with SUNDIALS
   CVode (BDF) at relative tolerance 1e-12, the states' nominal magnitude set to 1e-4 so that
   CVode's absolute tolerance (relative tolerance × nominal, fmpy's rule) is 1e-16. With the
   default nominal 1 (absolute tolerance 1e-12) the 3.49 Hz modal velocity, whose peak is
   0.027, is off by 1.2e-7 of it; nominal 1e-2 gives 1.5e-8, 1e-3 2.5e-9 and 1e-4 1.4e-9, where
   the relative tolerance takes over (measured);
3. the very ``spin_dynamics`` compiled into the FMU's binary, loaded with ``casadi.external``,
   is integrated by ``scipy.integrate.solve_ivp`` (DOP853, rtol 1e-12, atol 1e-14) and sampled at
   fmpy's output points.

It prints, per state and output, the largest difference over the run relative to that
signal's largest magnitude; they agree to 1e-8 (the test
``tests/export/fmu/test_archive.py`` asserts it). fmpy's fixed-step ``Euler`` solver could not
get there (first order: 1e-8 would need ~1e8 steps), so CVode it is.
The functions are reused by that test.
"""

from __future__ import annotations

import argparse
import tempfile
import zipfile
from collections.abc import Mapping, Sequence
from pathlib import Path

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

SPIN_TOML = """
name = "spin"
root = "hub"

[material.al]
E = 7.2e10
rho = 2700.0
nu = 0.3

[section.hub]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.005

[section.thin]
type = "circular_tube"
outer_diameter = 0.03
thickness = 0.002

[component.hub]
fe = { generator = "beam", length = 1.0, elements = 2, material = "al", section = "hub" }
modes = { set = "fixed", normal = 0 }

[component.panel]
fe = { generator = "beam", length = 6.0, elements = 6, material = "al", section = "thin" }
modes = { set = "fixed", normal = 2 }
damping = { structural = 0.02 }

[boundary]
clamped = [1]

[[attach]]
name = "panel"
component = "panel"
parent = "hub"
parent_node = 3
node = 1
orientation = { sequence = "zyx", angles = [90, 0, 0] }
free_axes = ["z"]
"""
INPUTS = {"panel:7:uy": 0.5, "panel:7:uz": 0.2, "panel:z": 1.0}   # N, N, N·m
OUTPUTS = ["panel:7:uy:acceleration", "panel:z:rate"]
X0 = {"panel:eta1": 1e-3}
STOP, INTERVAL = 2.0, 0.01
RTOL = 1e-12
NOMINAL = 1e-4


def build(directory: Path, version: str = "2.0") -> Path:
    """Write the structure and its FMU (FMI ``version``, nominal ``NOMINAL`` for every state)
    into ``directory``; return the FMU's path."""
    from cmsgen.api import fmu

    toml = directory / "spin.toml"
    toml.write_text(SPIN_TOML)
    names = ("panel:rot_z", "panel:eta1", "panel:eta2")
    states = [*names, *(f"{n}_dot" for n in names)]
    out = directory / "spin.fmu"
    fmu(toml, out, inputs=list(INPUTS), outputs=OUTPUTS, start=X0,
        nominal=dict.fromkeys(states, NOMINAL), version=version)
    return out


def fmu_trajectory(path: Path, names: Sequence[str], values: Mapping[str, float], *,
                   stop: float = STOP, interval: float = INTERVAL) -> np.ndarray:
    """``fmpy.simulate_fmu`` with CVode at ``RTOL``: the structured result, fields ``time``
    and ``names``, at the regular output points only."""
    import fmpy

    return fmpy.simulate_fmu(str(path), stop_time=stop, solver="CVode",
                             relative_tolerance=RTOL, output_interval=interval,
                             start_values=dict(values), output=list(names),
                             record_events=False)


def binary(path: Path, into: Path) -> Path:
    """The FMU's ``binaries/linux64/<model>.so`` (FMI 3.0: ``x86_64-linux``), extracted into
    ``into``."""
    with zipfile.ZipFile(path) as z:
        name = next(n for n in z.namelist() if n.startswith("binaries/") and n.endswith(".so"))
        return Path(z.extract(name, into))


def reference_trajectory(library: Path, name: str, x0: np.ndarray, u: np.ndarray,
                         times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``<name>_dynamics`` of ``library`` (``casadi.external``) integrated by
    ``solve_ivp`` (DOP853, rtol 1e-12, atol 1e-14) from ``x0`` under constant ``u``; the states
    (len(times), n_x) and ``<name>_output`` (len(times), n_y) at ``times``."""
    f = ca.external(f"{name}_dynamics", str(library))
    g = ca.external(f"{name}_output", str(library))
    sol = solve_ivp(lambda _t, x: np.asarray(f(x, u)).ravel(), (times[0], times[-1]), x0,
                    method="DOP853", rtol=1e-12, atol=1e-14, t_eval=times)
    if not sol.success:
        raise RuntimeError(sol.message)
    y = np.array([np.asarray(g(x, u)).ravel() for x in sol.y.T])
    return sol.y.T, y


def relative_differences(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """max_t |a − b| / max_t |b| per column."""
    return np.abs(a - b).max(axis=0) / np.abs(b).max(axis=0)


def main() -> int:
    from fmpy.validation import validate_fmu

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plot", type=Path, help="write the panel angle and tip response")
    parser.add_argument("--fmi", choices=("2", "3"), default="2", help="FMI version")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        path = build(d, f"{args.fmi}.0")
        problems = validate_fmu(str(path))
        print(f"validate_fmu: {problems or 'no problems'}")
        states = ["panel:rot_z", "panel:eta1", "panel:eta2",
                  "panel:rot_z_dot", "panel:eta1_dot", "panel:eta2_dot"]
        res = fmu_trajectory(path, [*states, *OUTPUTS], {**INPUTS, **X0})
        x0 = np.array([X0.get(s, 0.0) for s in states])
        x_ref, y_ref = reference_trajectory(binary(path, d), "spin", x0,
                                            np.array(list(INPUTS.values())), res["time"])
        x = np.column_stack([res[s] for s in states])
        y = np.column_stack([res[o] for o in OUTPUTS])
        worst = 0.0
        for n, e in zip([*states, *OUTPUTS], np.concatenate(
                [relative_differences(x, x_ref), relative_differences(y, y_ref)]),
                strict=True):
            print(f"  {n:28s} {e:.2e}")
            worst = max(worst, e)
        if args.plot:
            import matplotlib.pyplot as plt

            fig, ax = plt.subplots(2, 1, sharex=True)
            ax[0].plot(res["time"], res["panel:rot_z"], label="fmpy")
            ax[0].plot(res["time"], x_ref[:, 0], "--", label="solve_ivp")
            ax[0].set_ylabel("panel angle [rad]")
            ax[0].legend()
            ax[1].plot(res["time"], res[OUTPUTS[0]])
            ax[1].set_ylabel("tip uy acceleration [m/s²]")
            ax[1].set_xlabel("t [s]")
            fig.savefig(args.plot)
    print(f"largest relative difference {worst:.2e} (bound 1e-8)")
    return 0 if worst <= 1e-8 and not problems else 1


if __name__ == "__main__":
    raise SystemExit(main())
