"""Same input, same output: ``eig`` and ``fe-eig`` JSON whatever the BLAS thread count."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from structures import MODELS

PLATFORM = str(MODELS / "platform_with_panels.toml")
COMMANDS = [("eig", ["eig", PLATFORM, "--modes", "14", "--compare-fe", "--json"]),
            ("fe-eig", ["fe-eig", PLATFORM, "--modes", "14", "--json"])]


def _run(argv: list[str], threads: int) -> dict:
    env = {**os.environ, "OPENBLAS_NUM_THREADS": str(threads), "OMP_NUM_THREADS": str(threads),
           "MKL_NUM_THREADS": str(threads)}
    proc = subprocess.run([sys.executable, "-m", "cmsgen.cli.main", *argv], env=env,
                          capture_output=True, text=True, check=False)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    out.pop("timing_s")
    return out


def _compare(a, b, cutoff: float, where: str = "") -> None:
    """Equal to 1e-10 relative; frequencies under the rigid-body cut-off to 1e-6 Hz."""
    if isinstance(a, dict):
        assert set(a) == set(b), where
        for k in a:
            _compare(a[k], b[k], cutoff, f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _compare(x, y, cutoff, f"{where}[{i}]")
    elif isinstance(a, float) and isinstance(b, float):
        if where.endswith("]") and "_hz" in where and max(abs(a), abs(b)) < cutoff:
            assert abs(a - b) <= 1e-6, where
        elif where.startswith(".difference_pct"):
            # 100 (cms - fe) / fe cancels: the frequencies' 1e-10 relative becomes 1e-8 %
            assert abs(a - b) <= 100 * 1e-10, where
        elif where.startswith(".cond_mass"):
            # a condition number is itself ill-conditioned: a round-off perturbation of M
            # (relative ε, threads reorder BLAS sums) moves σ_min by ε σ_max, so cond by a
            # relative ε·cond (measured 4e-8 for 7.5e11, 2e-6 for the scaled 2.8e10)
            assert a == pytest.approx(b, rel=max(1e-10, 10 * np.finfo(float).eps * a)), where
        else:
            assert a == pytest.approx(b, rel=1e-10, abs=0.0), where
    else:
        assert a == b, where


@pytest.mark.parametrize("argv", [c[1] for c in COMMANDS], ids=[c[0] for c in COMMANDS])
def test_json_does_not_depend_on_the_thread_count(argv):
    with ThreadPoolExecutor(2) as pool:          # two independent processes, run together
        one, two = pool.map(_run, [argv, argv], [1, 2])
    _compare(one, two, one["rigid_cutoff_hz"])
    assert np.all(np.diff(one["fe_hz"]) >= 0)
