"""Tuned dense kernels: bit-identical to CasADi's own generated C, and equal to numpy."""

from __future__ import annotations

import os

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.export.ckernels import tune_source
from cmsgen.export.codegen import compile_sources, generate_library, load_function

SHAPES = [(2, 1, 3), (3, 2, 5), (4, 4, 4), (6, 6, 47), (47, 6, 47), (7, 13, 3), (9, 5, 1)]


def _function(n: int, k: int, m: int) -> ca.Function:
    """z + x y, xᵀ w and x c (c a sparse constant) of dense symbolic x (n, k), y (k, m)."""
    x, y, z = ca.MX.sym("x", n, k), ca.MX.sym("y", k, m), ca.MX.sym("z", n, m)
    w = ca.MX.sym("w", n, m)
    rng = np.random.default_rng(n * 100 + k * 10 + m)
    c = sp.random(k, m, density=0.5, random_state=rng) + sp.eye(k, m)
    return ca.Function("f", [x, y, z, w], [z + ca.mtimes(x, y), ca.mtimes(x.T, w),
                                           ca.mtimes(x, ca.DM(sp.csc_matrix(c)))])


def _untuned(f: ca.Function, folder) -> ca.Function:
    cg = ca.CodeGenerator("raw_f.c")
    cg.add(ca.Function("raw_f", f.mx_in(), f.call(f.mx_in())))
    cg.generate(str(folder) + os.sep)
    lib = compile_sources([folder / "raw_f.c"], folder / "libraw.so")
    return ca.external("raw_f", str(lib))


@pytest.mark.parametrize("shape", SHAPES, ids=[f"{a}x{b}x{c}" for a, b, c in SHAPES])
def test_bit_identical_to_casadi_and_equal_to_numpy(shape, tmp_path):
    n, k, m = shape
    f = _function(n, k, m)
    tuned = load_function(generate_library({"f": f}, "t", tmp_path / "t"), "f")
    raw = _untuned(f, tmp_path)
    text = (tmp_path / "t" / "t_f.c").read_text()
    assert "loops swapped" in text                      # the tuned kernel is in the source
    rng = np.random.default_rng(sum(shape))
    args = [rng.normal(size=s) for s in ((n, k), (k, m), (n, m), (n, m))]
    got, ref = tuned(*args), raw(*args)
    for g, r in zip(got, ref, strict=True):
        assert np.array_equal(np.array(g), np.array(r))  # same sums in the same order
    x, y, z, w = args
    c = np.array(f(*args)[2])                           # the VM's x c
    for g, oracle in zip(got, (z + x @ y, x.T @ w, c), strict=True):
        assert np.allclose(np.array(g), oracle, rtol=1e-13, atol=1e-13)


def test_dense_sparse_kernel_is_tuned(tmp_path):
    generate_library({"f": _function(6, 4, 5)}, "d", tmp_path / "d")
    text = (tmp_path / "d" / "d_f.c").read_text()
    assert "CMSGEN_AXPY(nrow_x, yk, x_col, zj)" in text


@pytest.mark.parametrize("text", ["", "int f(void) { return 0; }\n"], ids=["empty", "plain"])
def test_source_without_the_kernel_is_unchanged(text):
    assert tune_source(text) == text
