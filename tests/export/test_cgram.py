"""Gram function of the rank updates: its direct C body (SIMD and portable) == CasADi."""

from __future__ import annotations

import tempfile
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from cmsgen.export.cgram import gram_body, gram_function
from cmsgen.export.codegen import generate_library, load_function
from export.cflags import FLAGS

SIZES = [(1, 1), (3, 2), (7, 3), (46, 8)]


def _outer(p: int, g: int) -> ca.Function:
    """The Gram of products (so that its inputs lie in the work vector), body i coupled to
    i own coordinates, next to a dense product (so that the file has the tuned kernels)."""
    js = [ca.MX.sym(f"j{i}", 6, p) for i in range(g)]
    ws = [ca.MX.sym(f"w{i}", 6, 6) for i in range(g)]
    cs = [ca.MX.sym(f"c{i}", 6, i) for i in range(g)]
    res = gram_function(p, tuple(range(g)))(*[1.5 * j for j in js],
                                             *[ca.mtimes(w, w.T) for w in ws], *cs)
    return ca.Function("outer", js + ws + cs, [*res, ca.mtimes(js[0].T, js[0])])


@pytest.mark.parametrize("flags", sorted(FLAGS), ids=sorted(FLAGS))
@pytest.mark.parametrize("p,g", SIZES, ids=[f"p{p}-g{g}" for p, g in SIZES])
def test_c_body_equals_casadi(tmp_path, p, g, flags):
    f = _outer(p, g)
    out = Path(tempfile.mkdtemp(dir=tmp_path))
    lib = generate_library({"outer": f}, "gram", out / "lib", cflags=FLAGS[flags])
    assert "cmsgen: Gram of" in lib.sources[0].read_text()
    rng = np.random.default_rng(p * 10 + g)
    js = [rng.normal(size=(6, p)) for _ in range(g)]
    ws = [rng.normal(size=(6, 6)) for _ in range(g)]
    cs = [rng.normal(size=(6, i)) for i in range(g)]
    got = [np.array(v) for v in load_function(lib, "outer")(*js, *ws, *cs)]
    ref = [np.array(v) for v in f(*js, *ws, *cs)]
    direct = [sum(2.25 * j.T @ (w @ w.T) @ j for j, w in zip(js, ws, strict=True))]
    direct += [1.5 * j.T @ c for j, c in zip(js, cs, strict=True)]
    for k, want in enumerate(direct):
        scale = max(np.abs(want).max(initial=0.0), 1e-300)
        assert np.abs(ref[k] - want).max(initial=0.0) <= 1e-13 * scale    # VM == numpy
        assert np.abs(got[k] - ref[k]).max(initial=0.0) <= 1e-13 * scale  # C == VM
    assert np.array_equal(got[0], got[0].T)                               # mirrored


@pytest.mark.parametrize("name", ["gram_x", "gram_3", "scatter_3_2"], ids=str)
def test_body_refuses_other_functions(name):
    a = ca.MX.sym("a", 6, 3)
    with pytest.raises(ValueError):
        gram_body(ca.Function(name, [a], [a.T @ a]), "int f(void) {")
