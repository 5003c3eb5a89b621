"""What the eigen-solver's new safeguards cost (2026-12-25), each against the same solve
without it, in the same run (best of ``--repeat``):

- the positive-definiteness check of M before shift-invert Lanczos (one CHOLMOD Cholesky of
  M from 5,000 DOFs, an LDLᵀ below): ``fe-eig`` of the free spaceframe platform with panels
  (``benchmarks/_structures.py``) at two sizes;
- the shift-inverted second dense solve of an ill-conditioned pencil (λ_max/λ_1 > 1e6):
  a clamped 160-element Euler–Bernoulli boom, 960 DOFs, asked for 30, 60 and 300 modes (the
  last two reach above √(λ_max λ_1), where only the pairs below it are solved again).

    python benchmarks/bench_eigen_checks.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from unittest import mock

import numpy as np

import cmsgen.analysis.eigen as eigen
from cmsgen.analysis.eigen import eigensolve
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.material import Material
from cmsgen.fe.section import circular_tube
from cmsgen.model.loader import load_structure

from _structures import platform_with_panels


def _best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    """Print one row per case: time with the safeguard, without, and their ratio."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    print("| case | N | with (s) | without, baseline (s) | ratio |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for bays, sub, panels in ((40, 4, 4), (80, 4, 8)):
            path = platform_with_panels(Path(tmp), bays=bays, subdivisions=sub, panels=panels,
                                        name=f"b{bays}")
            g = assemble_global(load_structure(path))
            k, m = g.stiffness.tocsc(), g.mass.tocsc()

            def solve(k=k, m=m) -> None:
                eigensolve(k, m, 30)

            with_check = _best(solve, args.repeat)
            with mock.patch.object(eigen, "refuse_indefinite_mass", lambda *a, **k: None):
                without = _best(solve, args.repeat)
            print(f"| fe-eig solve, M check | {k.shape[0]:,} | {with_check:.3f} | "
                  f"{without:.3f} | {with_check / without:.2f} |", flush=True)
    n = 161
    xyz = np.column_stack([np.linspace(0.0, 6.0, n), np.zeros(n), np.zeros(n)])
    fe = assemble_frame(xyz, np.arange(1, n + 1),
                        np.column_stack([np.arange(n - 1), np.arange(1, n)]),
                        Material(E=7.2e10, rho=2700.0, nu=0.3), circular_tube(0.05, 0.002),
                        theory="euler-bernoulli")
    kb, mb = fe.stiffness[6:, 6:].tocsc(), fe.mass[6:, 6:].tocsc()

    for n_modes in (30, 60, 300):
        def boom(n_modes=n_modes) -> None:
            eigensolve(kb, mb, n_modes)

        with_check = _best(boom, args.repeat)
        with mock.patch.object(eigen, "shift_inverted", lambda *a: (a[2], None)):
            without = _best(boom, args.repeat)
        print(f"| dense solve ({n_modes} modes), shift-inverted second pass | {kb.shape[0]} | "
              f"{with_check:.3f} | {without:.3f} | {with_check / without:.2f} |", flush=True)


if __name__ == "__main__":
    main()
