"""Thread limits: really applied to the BLAS pools; --threads / CMSGEN_THREADS parsing."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from types import MappingProxyType

import numpy as np
import pytest
from threadpoolctl import threadpool_info

from cmsgen.errors import InputError
from cmsgen.runtime import threads

MODEL = Path(__file__).parents[2] / "models" / "platform_with_panels.toml"


def _blas_threads() -> set[int]:
    return {p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"}


def test_blas_pools_are_found():
    # numpy's and SciPy's OpenBLAS: without them the other tests here would prove nothing
    assert _blas_threads()


@pytest.mark.parametrize("n", [1, 2, 3], ids=["one", "two", "three"])
def test_limits_apply_inside_and_restore_after(n):
    before = [p["num_threads"] for p in threadpool_info()]
    with threads.limits(n):
        assert _blas_threads() == {n}
    assert [p["num_threads"] for p in threadpool_info()] == before


def test_small_dense_as_context_and_decorator():
    with threads.limits(2):
        with threads.small_dense():
            assert _blas_threads() == {1}
        assert _blas_threads() == {2}

        @threads.small_dense()
        def inner() -> set[int]:
            return _blas_threads()

        assert inner() == {1} and inner() == {1}
        assert _blas_threads() == {2}


def test_reduced_eigen_runs_on_one_thread(monkeypatch):
    # the hot small-dense path is decorated: LAPACK's eigh sees one thread
    import scipy.linalg as sla

    from cmsgen.synthesis import solve

    seen, real = [], sla.eigh

    def spy(*a, **k):
        seen.append(_blas_threads())
        return real(*a, **k)

    monkeypatch.setattr(solve.sla, "eigh", spy)

    class Model:                    # a low-order model of no component (no blocks)
        stiffness, mass = np.diag([1.0, 4.0]), np.eye(2)
        blocks = expansion = MappingProxyType({})

    with threads.limits(2):
        lam = solve.reduced_eigen(Model()).eigenvalues
    assert seen == [{1}] and lam.tolist() == [1.0, 4.0]


@pytest.mark.parametrize("order, expected", [(10, 1), (threads.LARGE_DENSE, 3)],
                         ids=["small", "large"])
def test_for_size_follows_the_configured_count(monkeypatch, order, expected):
    monkeypatch.setattr(threads, "_configured", 3)
    with threads.for_size(order):
        assert _blas_threads() == {expected}


@pytest.mark.parametrize("option, env, expected", [
    ("3", {}, 3),
    ("3", {"CMSGEN_THREADS": "2"}, 3),          # the option beats the variable
    (None, {"CMSGEN_THREADS": "2"}, 2),
    (None, {"CMSGEN_THREADS": " 4 "}, 4),
    (None, {"CMSGEN_THREADS": ""}, threads.cores()),
    (None, {}, threads.cores()),
], ids=["option", "option-beats-env", "env", "env-spaces", "env-empty", "default"])
def test_resolve(option, env, expected):
    assert threads.resolve(option, env) == expected


@pytest.mark.parametrize("option, env, where", [
    ("0", {}, "threads"), ("-2", {}, "threads"), ("two", {}, "threads"),
    ("1.5", {}, "threads"), (None, {"CMSGEN_THREADS": "0"}, "CMSGEN_THREADS"),
    (None, {"CMSGEN_THREADS": "many"}, "CMSGEN_THREADS"),
    ("x", {"CMSGEN_THREADS": "2"}, "threads"),
], ids=["zero", "negative", "word", "fraction", "env-zero", "env-word", "bad-option-good-env"])
def test_invalid_counts_name_their_source(option, env, where):
    with pytest.raises(InputError, match=f"^{where}: must be an integer >= 1"):
        threads.resolve(option, env)


def _cmsgen(args, env_extra) -> subprocess.CompletedProcess:
    import os

    env = {k: v for k, v in os.environ.items() if k != "CMSGEN_THREADS"} | env_extra
    return subprocess.run([sys.executable, "-m", "cmsgen.cli.main", *args],
                          capture_output=True, text=True, env=env)


@pytest.mark.parametrize("args, env, where", [
    (["--threads", "0"], {}, "--threads"),
    ([], {"CMSGEN_THREADS": "zero"}, "CMSGEN_THREADS"),
], ids=["option", "variable"])
def test_cli_invalid_count_exits_2_in_one_line(args, env, where):
    r = _cmsgen(["check", str(MODEL), *args], env)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and r.stderr.startswith(f"cmsgen: error: {where}: ")


def test_cli_configures_the_pools():
    # in a fresh process: after main() applied --threads 2 the pools default to one thread
    # (small dense work) and count() is 2
    code = ("import sys; from threadpoolctl import threadpool_info as i\n"
            "from cmsgen.cli.main import main\nfrom cmsgen.runtime import threads\n"
            f"main(['check', {str(MODEL)!r}, '--threads', '2'])\n"
            "print(threads.count(), sorted({p['num_threads'] for p in i() "
            "if p['user_api'] == 'blas'}), file=sys.stderr)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       env={"OPENBLAS_NUM_THREADS": "2", "PATH": ""})
    assert r.returncode == 0, r.stderr
    assert r.stderr.strip().splitlines()[-1] == "2 [1]"
