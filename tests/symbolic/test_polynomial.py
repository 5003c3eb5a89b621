"""Expanded polynomials of CasADi graphs (``cmsgen.symbolic.polynomial``) against CasADi's
own evaluation, and the printed equations against the sympy-tree route they replace."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import sympy

from cmsgen.symbolic import NodeLoad, build_model
from cmsgen.symbolic.latex import function_to_sympy, latex_equations
from cmsgen.symbolic.polynomial import Generators, function_to_polynomials, to_sympy

EXPRESSIONS = [
    ("polynomial", lambda x: (x[0] + 2 * x[1]) ** 3 - x[0] * x[1] / 4),
    ("trig-of-inputs", lambda x: ca.sin(x[0]) * ca.cos(x[1]) ** 2 + x[1] * ca.sin(x[0]) ** 2),
    ("trig-of-a-sum", lambda x: ca.sin(x[0] + 0.5 * x[1]) * x[0] - ca.cos(-x[1])),
    ("negated-sine", lambda x: ca.sin(-x[0]) * x[1] + ca.sin(x[0]) * x[1]),
    ("division", lambda x: (x[0] + 1) / (x[1] ** 2 + 3) + x[0] / 8),
    ("sqrt-tan-exp", lambda x: ca.sqrt(x[0] ** 2 + 1) + ca.tan(x[1]) * ca.exp(x[0])),
    ("powers", lambda x: x[0] ** 4 * x[1] ** 0 + (x[0] + x[1]) ** 2.5),
    ("constant-functions", lambda x: ca.sin(ca.SX(0.3)) * x[0] + ca.sqrt(ca.SX(2.0))),
]


@pytest.mark.parametrize("build", [e[1] for e in EXPRESSIONS], ids=[e[0] for e in EXPRESSIONS])
def test_polynomial_evaluates_like_casadi(build) -> None:
    x = ca.SX.sym("x", 2)
    f = ca.Function("f", [x], [build(x)])
    a, b = sympy.symbols("a b")
    gens = Generators()
    (out,) = function_to_polynomials(f, [[a, b]], gens)
    expr = to_sympy(out[0][0], gens)
    for point in np.random.default_rng(3).uniform(0.2, 1.2, (4, 2)):
        ref = float(f(point))
        value = float(expr.subs({a: point[0], b: point[1]}))
        assert value == pytest.approx(ref, rel=1e-13, abs=1e-14)


def test_negated_sine_terms_cancel() -> None:
    # sin(−q) = −sin(q): the constant factor goes to the coefficient, one generator remains
    x = ca.SX.sym("x", 2)
    f = ca.Function("f", [x], [ca.sin(-x[0]) * x[1] + ca.sin(x[0]) * x[1]])
    gens = Generators()
    (out,) = function_to_polynomials(f, [list(sympy.symbols("a b"))], gens)
    assert out[0][0] == {}


def _old_clean(expr: sympy.Expr, digits: int, tol: float) -> sympy.Expr:
    """The replaced route: sympy.expand of the translated tree, then the same rounding."""
    terms = sympy.Add.make_args(sympy.expand(expr))
    coeffs = [abs(float(t.as_coeff_Mul()[0])) for t in terms]
    big = max(coeffs, default=0.0)
    out = sympy.Add(*(t for t, c in zip(terms, coeffs, strict=True) if c > tol * big))
    return out.xreplace({f: sympy.Integer(int(f)) if float(f).is_integer()
                         else sympy.Float(f, digits) for f in out.atoms(sympy.Float)})


def test_equations_equal_the_expanded_sympy_tree(fe) -> None:
    """Panel on a hub, free about y, with its first bending mode and a torque input: every
    printed equation equals the one of the sympy-expand route (which took 116 s on a model
    of 6 coordinates)."""
    bodies = fe.platform_and_panel(m_root=0, m_panel=1, root_axes=("locked",) * 3,
                                   panel_axes=("locked", "free", "locked"))
    model = build_model(bodies, [NodeLoad(1, 3, (4,))])
    out = latex_equations(model, digits=4)
    n = model.n_q
    q = [sympy.Symbol(f"q_{{{k + 1}}}") for k in range(n)]
    qd = [sympy.Symbol(rf"\dot{{q}}_{{{k + 1}}}") for k in range(n)]
    qdd = sympy.Matrix([sympy.Symbol(rf"\ddot{{q}}_{{{k + 1}}}") for k in range(n)])
    u = sympy.Matrix([sympy.Symbol(f"u_{{{k + 1}}}")
                      for k in range(model.input_matrix.size2_out(0))])
    (m,) = function_to_sympy(model.mass_matrix, [q])
    (h,) = function_to_sympy(model.bias, [q, qd])
    (g,) = function_to_sympy(model.input_matrix, [q])
    parts = (m * qdd + h, sympy.Matrix(model.damping) * sympy.Matrix(qd),
             sympy.Matrix(model.stiffness) * sympy.Matrix(q))
    rhs = g * u
    assert n >= 2 and len(out.equations) == n
    for k in range(n):
        ref = sympy.latex(sympy.Eq(sympy.Add(*(_old_clean(p[k], 4, 1e-9) for p in parts)),
                                   _old_clean(rhs[k], 4, 1e-9)))
        assert out.equations[k] == ref
