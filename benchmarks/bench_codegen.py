"""Benchmark: generated C code of a platform with 8 panels (n_q = 150 generalised coordinates).

Measures, for the compact functions of :mod:`cmsgen.export.dynamics.structured`:

* compile time (``-O2 -fPIC``; also ``-O3 -march=native``) and C source size, for 1, 2, 4
  and 8 panels (growth with the number of instances);
* time per call of ``mass_matrix`` and ``dynamics`` in the C driver (``codegen/driver.c``,
  no Python in the loop, best of 25 rounds that run every variant in turn), CasADi's
  generated code as written calling cmsgen's C kernels (:mod:`cmsgen.export.emit.kernels`) with
  their AVX2/FMA build where the processor has it, and with their portable C
  (``CMSGEN_KERNELS=portable`` in the environment), against the same CasADi functions in
  CasADi's virtual machine (the baseline of the ratios; they call the same kernels), the
  symbolic model's own expanded functions in the virtual machine, and numpy (model D:
  constant M, Cholesky factor reused, ẍ = M⁻¹(Bu − Cq̇ − Kq));
* the panels' stand-in modes are mass-normalised (Φᵀ M Φ = I, as cmsgen's fixed-interface
  normal modes: diagonal 12 × 12 blocks in M); for comparison, the same model with modes
  only orthonormal (dense modal mass, 1,056 more nonzeros);
* 8 identical panels (instances of one component, sharing their body-mass functions);
* the output floor of ``mass_matrix``: a generated function with the same output pattern
  that only writes q₀ times a constant into it (one pass over the nonzeros and CasADi's copy
  of the result), the least any generated ``mass_matrix`` of this model can cost.

    python benchmarks/bench_codegen.py [--quick]

Generated files go to a temporary folder.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np
import scipy.linalg as sla

sys.path.insert(0, str(Path(__file__).parent))
from symbolic_build import make_bodies

from cmsgen.export.dynamics.structured import structured_functions
from cmsgen.export.emit.codegen import generate_library
from cmsgen.symbolic import build_model

DRIVER = Path(__file__).parents[1] / "codegen" / "driver.c"


def _per_call(f, repeat: int, runs: int = 5) -> float:
    """Time per call in Python: the best of ``runs`` runs of ``repeat`` calls each."""
    f()
    best = np.inf
    for _ in range(runs):
        t0 = time.perf_counter()
        for _ in range(repeat):
            f()
        best = min(best, (time.perf_counter() - t0) / repeat)
    return best


def _driver(exe: Path, jobs: dict[str, tuple[Path, str, list[np.ndarray], int, dict]],
            rounds: int = 25) -> dict[str, float]:
    """Time per call in the C driver of every job (library, symbol, inputs, calls per run,
    environment):
    ``rounds`` rounds, each running every job once in turn (the order rotated by one from
    round to round), the best run of each job kept. Interleaving puts every variant under
    the same conditions of this shared machine (a busy spell slows all of them, not the one
    measured then)."""
    texts = {k: "\n".join(" ".join(repr(float(v)) for v in a) for a in inputs)
             for k, (_, _, inputs, _, _) in jobs.items()}
    best = dict.fromkeys(jobs, np.inf)
    keys = list(jobs)
    for r in range(rounds):
        for k in keys[r % len(keys):] + keys[:r % len(keys)]:
            lib, symbol, _, repeat, env = jobs[k]
            out = subprocess.run([str(exe), str(lib), symbol, str(repeat)], input=texts[k],
                                 capture_output=True, text=True, check=True,
                                 env={**os.environ, **env})
            t = float(re.search(r"([0-9.]+) us/call", out.stderr).group(1))
            best[k] = min(best[k], t * 1e-6)
    return best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="8 panels only, fewer repeats")
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench_codegen_"))
    exe = tmp / "driver"
    subprocess.run(["cc", "-O2", "-o", str(exe), str(DRIVER), "-ldl"], check=True)
    print(f"{'panels':>6} {'n_q':>5} {'build s':>8} {'compile s':>10} {'source MB':>10}")
    libs = {}
    for n_panels in ((8,) if args.quick else (1, 2, 4, 8)):
        bodies = make_bodies(100, 40, m_platform=40, n_panels=n_panels, mass_normalised=True)
        t0 = time.perf_counter()
        model = build_model(bodies)
        funcs = structured_functions(model)
        t1 = time.perf_counter()
        lib = generate_library(funcs, f"p{n_panels}", tmp / f"p{n_panels}")
        t2 = time.perf_counter()
        print(f"{n_panels:>6} {model.n_q:>5} {t1 - t0:>8.2f} {t2 - t1:>10.2f} "
              f"{lib.source_bytes / 1e6:>10.2f}")
        libs[n_panels] = (model, funcs, lib)
    model, funcs, lib = libs[8]
    t0 = time.perf_counter()
    lib_o3 = generate_library(funcs, "p8", tmp / "p8_o3",
                              cflags=("-O3", "-march=native", "-fPIC"))
    print(f"8 panels at -O3 -march=native: compile {time.perf_counter() - t0:.2f} s")
    dense = structured_functions(build_model(make_bodies(100, 40, m_platform=40, n_panels=8)))
    lib_dense = generate_library(dense, "p8d", tmp / "p8d")
    n = model.n_q
    sym = ca.MX.sym("q", n)
    pattern = funcs["mass_matrix"].sparsity_out(0)
    floor_f = ca.Function("mass_matrix", [sym], [ca.MX(pattern, sym[0] * ca.DM(
        np.linspace(1.0, 2.0, pattern.nnz())))], ["q"], ["M"])
    lib_floor = generate_library({"mass_matrix": floor_f}, "p8f", tmp / "p8f")
    rng = np.random.default_rng(0)
    q, qd = 0.05 * rng.normal(size=n), 0.1 * rng.normal(size=n)
    x, u = np.r_[q, qd], np.zeros(0)
    rep_m, rep_d = (2000, 500) if args.quick else (5000, 1000)
    vm_m = _per_call(lambda: funcs["mass_matrix"](q), 200)
    vm_d = _per_call(lambda: funcs["dynamics"](x, u), 200)
    ex_m = _per_call(lambda: model.mass_matrix(q), 50)
    ex_d = _per_call(lambda: model.dynamics(x, u), 50)
    same = build_model(make_bodies(100, 40, m_platform=40, n_panels=8, identical=True,
                                   mass_normalised=True))
    t0 = time.perf_counter()
    lib_same = generate_library(structured_functions(same), "p8s", tmp / "p8s")
    t_same = time.perf_counter() - t0
    q_s = 0.05 * rng.normal(size=n)
    jobs = {}
    portable = {"CMSGEN_KERNELS": "portable"}
    for key, lb, sym_, inp, env in (("c", lib, "p8", (q, x), {}),
                                    ("port", lib, "p8", (q, x), portable),
                                    ("dn", lib_dense, "p8d", (q, x), {}),
                                    ("c3", lib_o3, "p8", (q, x), {}),
                                    ("s", lib_same, "p8s", (q_s, np.r_[q_s, qd]), {})):
        jobs[key + "_m"] = (lb.library, f"{sym_}_mass_matrix", [inp[0]], rep_m, env)
        jobs[key + "_d"] = (lb.library, f"{sym_}_dynamics", [inp[1]], rep_d, env)
    jobs["fl_m"] = (lib_floor.library, "p8f_mass_matrix", [q], rep_m, {})
    t = _driver(exe, jobs)
    c_m, c_d, port_m, port_d = t["c_m"], t["c_d"], t["port_m"], t["port_d"]
    dn_m, dn_d, c3_m, c3_d = t["dn_m"], t["dn_d"], t["c3_m"], t["c3_d"]
    s_m, s_d, fl_m = t["s_m"], t["s_d"], t["fl_m"]
    m0 = np.array(model.mass_matrix(np.zeros(n)))
    k, c = model.stiffness, model.damping
    fac = sla.cho_factor(m0)
    np_m = _per_call(lambda: m0.copy(), 2000)
    np_d = _per_call(lambda: np.r_[qd, sla.cho_solve(fac, -(k @ q) - c @ qd)], 2000)
    print(f"\ntime per call, n_q = {n} (ratio: against the compact functions in the CasADi VM)")
    rows = [("C driver -O2", c_m, c_d), ("C driver -O2, portable kernels", port_m, port_d),
            (f"C driver -O2, dense modal mass ({dense['mass_matrix'].sparsity_out(0).nnz()} nz)",
             dn_m, dn_d),
            ("C driver -O3 -march=native", c3_m, c3_d),
            ("CasADi VM, compact functions (baseline)", vm_m, vm_d),
            ("CasADi VM, expanded symbolic model", ex_m, ex_d),
            ("numpy model D (constant M, Cholesky reused)", np_m, np_d)]
    print(f"{'':44} {'mass_matrix':>14} {'ratio':>7} {'dynamics':>14} {'ratio':>7}")
    for name, tm, td in rows:
        print(f"{name:44} {1e6 * tm:>11.1f} us {tm / vm_m:>7.3f} {1e6 * td:>11.1f} us "
              f"{td / vm_d:>7.3f}")
    print(f"{'C driver -O2, 8 identical panels':44} {1e6 * s_m:>11.1f} us {s_m / vm_m:>7.3f} "
          f"{1e6 * s_d:>11.1f} us {s_d / vm_d:>7.3f}   (build + compile {t_same:.2f} s, "
          f"source {lib_same.source_bytes / 1e6:.2f} MB)")
    print(f"{'C driver -O2, output floor of mass_matrix':44} {1e6 * fl_m:>11.1f} us "
          f"{fl_m / vm_m:>7.3f}   ({pattern.nnz()} nonzeros; mass_matrix = "
          f"{c_m / fl_m:.2f} x floor)")
    print(f"\ngenerated files in {tmp}")


if __name__ == "__main__":
    main()
