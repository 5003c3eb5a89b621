"""Body mass functions as quadratics: terms read off the function; C body (SIMD, portable)
== CasADi's evaluation; functions that are not quadratic keep CasADi's body."""

from __future__ import annotations

import tempfile
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from cmsgen.export.bodyterms import body_mass_function
from cmsgen.export.codegen import generate_library, load_function
from cmsgen.export.cquadratic import quadratic_body, quadratic_terms
from cmsgen.symbolic import build_model
from export.bodies import random_body
from export.cflags import FLAGS

MODES = {"1 mode": (3, 1), "4 modes": (4, 4), "12 modes": (8, 12), "40 modes": (16, 40)}


def _mass(n_nodes: int, m: int, seed: int) -> ca.Function:
    body = random_body("b", None, n_nodes, m, np.random.default_rng(seed))
    return body_mass_function(build_model([body]).invariants[0], "b")


def test_terms_of_a_known_quadratic():
    e = ca.MX.sym("e", 3)
    f = ca.Function("mass_t", [e], [ca.vertcat(2.0, e[2] - e[0], e[0] * e[2] + 3 * e[1] ** 2),
                                    ca.vertcat(e[1])])
    (c0, a0, q0), (c1, a1, q1) = quadratic_terms(f)
    # pairs (j ≤ l): (0,0) (0,1) (0,2) (1,1) (1,2) (2,2)
    assert c0.tolist() == [2.0, 0.0, 0.0] and c1.tolist() == [0.0]
    assert a0.tolist() == [[0, 0, 0], [-1, 0, 1], [0, 0, 0]] and a1.tolist() == [[0, 1, 0]]
    assert q0[2].tolist() == [0, 0, 1, 3, 0, 0] and not q0[:2].any() and not q1.any()


@pytest.mark.parametrize("expr", ["cubic", "sine"], ids=str)
def test_functions_that_are_not_quadratic_are_refused(expr):
    e = ca.MX.sym("e", 2)
    y = e[0] ** 3 if expr == "cubic" else ca.sin(e[1])
    with pytest.raises(ValueError, match="not quadratic"):
        quadratic_body(ca.Function("mass_t", [e], [y]), "int f(void) {")


@pytest.mark.parametrize("flags", sorted(FLAGS), ids=sorted(FLAGS))
@pytest.mark.parametrize("case", sorted(MODES), ids=sorted(MODES))
def test_c_body_equals_casadi(tmp_path, case, flags):
    mass = _mass(*MODES[case], seed=len(case))
    m = mass.size1_in(0)
    eta, y = ca.MX.sym("eta", m), ca.MX.sym("y", 3, 3)
    outer = ca.Function("outer", [eta, y], [*mass(2 * eta), ca.mtimes(y, y)])
    lib = generate_library({"outer": outer}, "quad", Path(tempfile.mkdtemp(dir=tmp_path)) / "l",
                           cflags=FLAGS[flags])
    assert "cmsgen: quadratic in" in lib.sources[0].read_text()
    args = (np.random.default_rng(m).normal(size=m), np.eye(3))
    got = load_function(lib, "outer")(*args)
    ref = outer(*args)
    for k in range(2):                              # 𝕄_rr (6, 6), 𝕄_rf (6, m)
        g, r = np.array(got[k]), np.array(ref[k])
        assert np.abs(g - r).max() <= 1e-13 * np.abs(r).max()
    mrr0 = np.array(mass(np.zeros(m))[0])
    assert np.abs(np.array(ref[0]) - mrr0).max() > 1e-3 * np.abs(mrr0).max()   # η matters
