"""Benchmark: interleaved A/B of generated libraries of the 8-panel platform (n_q = 150).

Libraries of different versions of cmsgen cannot be generated in one process, so this runs
in two steps:

    PYTHONPATH=<checkout>/src python benchmarks/bench_codegen_ab.py build DIR
    python benchmarks/bench_codegen_ab.py time [--rounds N] NAME=DIR [NAME=DIR[@portable] ...]

``build`` generates the library of :mod:`benchmarks.bench_codegen`'s 8-panel model (default
build, ``-O2 -fPIC``) with the cmsgen on the path into DIR (the model's arrays depend only on
its random seeds, so every version builds the same model). ``time`` runs ``p8_mass_matrix``
and ``p8_dynamics`` of every library in the C driver (``codegen/driver.c``), ``N`` rounds
each running every job once in turn (the order rotated), keeps the best of each and prints
them with their ratio to the first library (the baseline). ``@portable`` runs that library
with ``CMSGEN_KERNELS=portable``. Interleaving is what makes the ratios comparable on a
shared machine: a busy spell slows every variant, not the one measured then.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from bench_codegen import DRIVER, _driver


def _inputs(n: int) -> tuple[np.ndarray, np.ndarray]:
    """q and x = [q, q̇] of the benchmark (bench_codegen's seed and scales)."""
    rng = np.random.default_rng(0)
    q, qd = 0.05 * rng.normal(size=n), 0.1 * rng.normal(size=n)
    return q, np.r_[q, qd]


def _build(out: Path) -> None:
    from symbolic_build import make_bodies

    from cmsgen.export.dynamics.structured import structured_functions
    from cmsgen.export.emit.codegen import generate_library
    from cmsgen.symbolic import build_model

    model = build_model(make_bodies(100, 40, m_platform=40, n_panels=8, mass_normalised=True))
    lib = generate_library(structured_functions(model), "p8", out)
    print(f"{lib.library} (n_q = {model.n_q}, source {lib.source_bytes / 1e6:.2f} MB)")


def _time(specs: list[str], rounds: int) -> None:
    exe = Path(tempfile.mkdtemp(prefix="bench_ab_")) / "driver"
    subprocess.run(["cc", "-O2", "-o", str(exe), str(DRIVER), "-ldl"], check=True)
    jobs, names = {}, []
    for spec in specs:
        name, _, where = spec.partition("=")
        where, _, mode = where.partition("@")
        env = {"CMSGEN_KERNELS": "portable"} if mode == "portable" else {}
        lib = Path(where) / "libp8.so"
        q, x = _inputs(150)
        jobs[f"{name}:m"] = (lib, "p8_mass_matrix", [q], 2000, env)
        jobs[f"{name}:d"] = (lib, "p8_dynamics", [x], 500, env)
        names.append(name)
    load0 = os.getloadavg()[0]
    t = _driver(exe, jobs, rounds)
    load1 = os.getloadavg()[0]
    print(f"best of {rounds} interleaved rounds, load average {load0:.1f} -> {load1:.1f}")
    print(f"{'library':24} {'mass_matrix':>12} {'ratio':>7} {'dynamics':>12} {'ratio':>7}")
    base = names[0]
    for name in names:
        tm, td = t[f"{name}:m"], t[f"{name}:d"]
        print(f"{name:24} {1e6 * tm:>9.2f} us {tm / t[f'{base}:m']:>7.3f} "
              f"{1e6 * td:>9.2f} us {td / t[f'{base}:d']:>7.3f}")


def main() -> None:
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("build", help="generate the 8-panel library into DIR")
    b.add_argument("dir", type=Path)
    tm = sub.add_parser("time", help="interleaved timing of libraries (the first: baseline)")
    tm.add_argument("libs", nargs="+", metavar="NAME=DIR[@portable]")
    tm.add_argument("--rounds", type=int, default=25)
    args = ap.parse_args()
    if args.cmd == "build":
        _build(args.dir)
    else:
        _time(args.libs, args.rounds)


if __name__ == "__main__":
    main()
