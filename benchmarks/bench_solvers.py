"""Benchmark: the sparse solvers of :mod:`cmsgen.fe.solvers` on one free platform component.

For each size (platform bays) the platform's FE model is built once and its K and M saved;
for each solver a fresh process loads them, then times the factorisation of K − σM (σ: the
default shift of :func:`cmsgen.analysis.eigen.eigensolve`, below every eigenvalue, so K − σM
is positive definite), the shift-invert Lanczos for ``--modes`` eigenpairs with that
factorisation (ARPACK, as ``eigensolve`` calls it), and one Sturm count (the inertia of
K − σ₁M at σ₁ between eigenvalues ``modes`` and ``modes + 1``: MUMPS's pivoted LDLᵀ against
SuperLU without pivoting). Memory: the RSS the factorisation holds (RSS after it less RSS
before), and the process's peak RSS.
Best of ``--repeat`` runs (the machine is shared). Prints a markdown table; ratios are
against SuperLU.

Run: ``python benchmarks/bench_solvers.py [--bays 2 4 12 276] [--repeat 3]`` (276 bays:
200,670 DOFs)
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

RUN = r"""
import json, resource, sys, time
import numpy as np, scipy.sparse as sp, scipy.sparse.linalg as spla
from cmsgen.analysis import eigen
from cmsgen.fe import solvers
from cmsgen.modes.factor import factorise

path, solver, modes, what = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
k, m = sp.load_npz(path + ".k.npz").tocsc(), sp.load_npz(path + ".m.npz").tocsc()
def rss_mb():
    with open("/proc/self/status") as f:
        return next(int(x.split()[1]) for x in f if x.startswith("VmRSS")) / 1024
rss0 = rss_mb()
out = {"n": k.shape[0]}
if what == "shift-invert":
    sigma = eigen._default_shift(k, m)
    t0 = time.perf_counter()
    solve = factorise(k - sigma * m, "K - sigma M", solver=solver, definite=False)
    out["factor_s"] = time.perf_counter() - t0
    out["held_mb"] = rss_mb() - rss0
    op = spla.LinearOperator(k.shape, matvec=solve, dtype=float)
    v0 = np.random.default_rng(eigen._V0_SEED).uniform(0.5, 1.5, k.shape[0])
    t0 = time.perf_counter()
    lam = spla.eigsh(k, k=modes + 6, M=m, sigma=sigma, which="LM", OPinv=op, v0=v0,
                     ncv=min(k.shape[0] - 1, 2 * (modes + 6) + 1), tol=1e-13,
                     return_eigenvectors=False)
    out["eigsh_s"] = time.perf_counter() - t0
    out["lam"] = sorted(float(x) for x in lam)
else:                       # Sturm count at sigma between eigenvalues `modes` and `modes`+1
    sigma = float(sys.argv[5])
    a = (k - sigma * m).tocsc()
    t0 = time.perf_counter()
    if solver == "mumps":
        neg = solvers.ldlt_inertia(a)[0]
    else:
        lu = spla.splu(a, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                       options={"SymmetricMode": True})
        neg = int(np.sum(lu.U.diagonal() < 0))
    out["sturm_s"] = time.perf_counter() - t0
    out["negative"] = int(neg)
out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024 - rss0
out["rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
print(json.dumps(out))
"""


def _run(*args: str) -> dict:
    out = subprocess.run([sys.executable, "-c", RUN, *map(str, args)], capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _best(runs: list[dict]) -> dict:
    best = dict(runs[0])
    for key in ("factor_s", "eigsh_s", "sturm_s", "peak_mb", "held_mb", "rss_mb"):
        if key in best:
            best[key] = min(r[key] for r in runs)
    return best


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--bays", type=int, nargs="+", default=[2, 4, 12, 276])
    p.add_argument("--subdivisions", type=int, default=10)
    p.add_argument("--modes", type=int, default=30)
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args()
    sys.path.insert(0, str(HERE))
    import scipy.sparse as sp

    from cmsgen.model.components import build_components
    from cmsgen.model.loader import load_structure

    from _structures import platform_with_panels

    print(f"## Sparse solvers ({time.strftime('%Y-%m-%d')}, {platform.node()}, "
          f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"best of {a.repeat}, OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')})\n")
    print(f"| platform DOFs | solver | factorise K − σM (s) | eigsh, {a.modes} modes (s) | "
          "factor RSS (MB) | process peak RSS (MB) | factorise ratio | eigsh ratio | "
          "memory ratio (factor) |"
          )
    print("|---|---|---|---|---|---|---|---|---|")
    sturm_rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for bays in a.bays:
            toml = platform_with_panels(Path(tmp), bays=bays, subdivisions=a.subdivisions,
                                        panels=1, name=f"b{bays}")
            fe = build_components(load_structure(toml))["platform"]
            path = str(toml.with_suffix(""))
            sp.save_npz(path + ".k.npz", sp.csc_matrix(fe.stiffness))
            sp.save_npz(path + ".m.npz", sp.csc_matrix(fe.mass))
            del fe
            res = {s: _best([_run(path, s, a.modes, "shift-invert") for _ in range(a.repeat)])
                   for s in ("superlu", "cholmod")}
            base = res["superlu"]
            lam_s, lam_c = base["lam"], res["cholmod"]["lam"]
            diff = max(abs(x - y) / max(abs(y), 1e-300)
                       for x, y in zip(lam_c[6:], lam_s[6:], strict=True))
            for s, r in res.items():
                print(f"| {r['n']:,} | {s} | {r['factor_s']:.3f} | {r['eigsh_s']:.3f} | "
                      f"{r['held_mb']:.0f} | {r['rss_mb']:.0f} | "
                      f"{r['factor_s'] / base['factor_s']:.2f} | "
                      f"{r['eigsh_s'] / base['eigsh_s']:.2f} | "
                      + (f"{r['held_mb'] / base['held_mb']:.2f} |"
                         if base["held_mb"] >= 1 else "— |"))
            lam = base["lam"]
            sigma = 0.5 * (lam[a.modes - 1] + lam[a.modes])
            st = {s: _best([_run(path, s, a.modes, "sturm", sigma) for _ in range(a.repeat)])
                  for s in ("superlu", "mumps")}
            sturm_rows.append((base["n"], st, diff))
    print(f"\nSturm count at σ between eigenvalues {a.modes} and {a.modes + 1} "
          "(negative pivots of K − σM):\n")
    print("| platform DOFs | method | time (s) | process peak RSS (MB) | count | "
          "time ratio | max rel. diff. of flexible λ, CHOLMOD vs SuperLU |")
    print("|---|---|---|---|---|---|---|")
    for n, st, diff in sturm_rows:
        for s, name in (("superlu", "SuperLU without pivoting"), ("mumps", "MUMPS LDLᵀ")):
            r = st[s]
            print(f"| {n:,} | {name} | {r['sturm_s']:.3f} | {r['rss_mb']:.0f} | "
                  f"{r['negative']} | {r['sturm_s'] / st['superlu']['sturm_s']:.2f} | "
                  f"{diff:.1e} |")


if __name__ == "__main__":
    main()
