"""Expanded polynomials of CasADi graphs (``cmsgen.symbolic.polynomial``) against CasADi's
own evaluation, and the printed equations against the sympy-tree route they replace."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.symbolic import NodeLoad, build_model
from cmsgen.symbolic.latex import function_to_sympy, latex_equations
from cmsgen.symbolic.polynomial import (
    Generators,
    add,
    function_to_polynomials,
    multiply,
    pythagorean,
    to_sympy,
)
from profiles import examples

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


def _reduced(expr: sympy.Expr) -> sympy.Expr:
    """sympy's own division of the expanded ``expr`` by the ideal of sin²a + cos²a − 1, one
    for each argument a (:func:`sympy.reduced`, cosines first: the oracle of
    :func:`~cmsgen.symbolic.polynomial.pythagorean`)."""
    expr = sympy.expand(expr)
    args = sorted({f.args[0] for f in expr.atoms(sympy.sin, sympy.cos)}, key=sympy.default_sort_key)
    if not args:
        return expr
    c = sympy.symbols(f"C0:{len(args)}")
    s = sympy.symbols(f"S0:{len(args)}")
    back = {**dict(zip(c, map(sympy.cos, args), strict=True)),
            **dict(zip(s, map(sympy.sin, args), strict=True))}
    poly = sympy.expand(expr.xreplace({sympy.cos(a): ci for a, ci in zip(args, c, strict=True)})
                        .xreplace({sympy.sin(a): si for a, si in zip(args, s, strict=True)}))
    rest = sorted(poly.free_symbols - set(c) - set(s), key=sympy.default_sort_key)
    ideal = [ci**2 + si**2 - 1 for ci, si in zip(c, s, strict=True)]
    _, r = sympy.reduced(poly, ideal, *c, *s, *rest, domain="RR")
    return sympy.expand(r).xreplace(back)


def _old_clean(expr: sympy.Expr, digits: int, tol: float) -> sympy.Expr:
    """The replaced route: sympy.expand of the translated tree, reduced by sin² + cos² = 1
    (:func:`_reduced`), then the same rounding."""
    terms = sympy.Add.make_args(_reduced(expr))
    coeffs = [abs(float(t.as_coeff_Mul()[0])) for t in terms]
    big = max(coeffs, default=0.0)
    out = sympy.Add(*(t for t, c in zip(terms, coeffs, strict=True) if c > tol * big))
    return out.xreplace({f: sympy.Integer(int(f)) if float(f).is_integer()
                         else sympy.Float(f, digits) for f in out.atoms(sympy.Float)})


@pytest.mark.parametrize("axes", [("locked", "free", "locked"), ("free", "free", "locked")],
                         ids=["one-free-axis", "two-free-axes"])
def test_equations_equal_the_expanded_sympy_tree(fe, axes) -> None:
    """Panel on a hub, free about y, with its first bending mode and a torque input: every
    printed equation equals the one of the sympy-expand route (which took 116 s on a model
    of 6 coordinates), reduced by sympy's Gröbner division."""
    bodies = fe.platform_and_panel(m_root=0, m_panel=1, root_axes=("locked",) * 3,
                                   panel_axes=axes)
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
    if axes.count("free") > 1:      # two angles: sin² + cos² = 1 is used, no cos² is left
        assert not any(r"\cos^{2}" in e for e in (*out.equations, out.kinetic))


TRIG = [
    ("square-sum", lambda x: 47 * ca.sin(x[0]) ** 2 + 47 * ca.cos(x[0]) ** 2, "47"),
    ("nested-sum", lambda x: 3 * ca.sin(x[0]) ** 2 + 3 * ca.sin(x[1]) ** 2 * ca.cos(x[0]) ** 2
     + 3 * ca.cos(x[0]) ** 2 * ca.cos(x[1]) ** 2, "3"),
    ("odd-power", lambda x: ca.cos(x[0]) ** 3 + ca.sin(x[0]) ** 2 * ca.cos(x[0]),
     "cos(a)"),
    ("of-a-sum", lambda x: x[1] * (ca.sin(x[0] + x[1]) ** 2 + ca.cos(x[0] + x[1]) ** 2), "b"),
]


@pytest.mark.parametrize(("build", "expected"), [(e[1], e[2]) for e in TRIG],
                         ids=[e[0] for e in TRIG])
def test_pythagorean_reduces_to_the_closed_form(build, expected: str) -> None:
    x = ca.SX.sym("x", 2)
    a, b = sympy.symbols("a b")
    gens = Generators()
    (out,) = function_to_polynomials(ca.Function("f", [x], [build(x)]), [[a, b]], gens)
    reduced = pythagorean(out[0][0], gens)
    expr = to_sympy({m: c for m, c in reduced.items() if abs(c) > 1e-12}, gens)
    assert sympy.simplify(expr - sympy.sympify(expected, locals={"a": a, "b": b})) == 0


@settings(max_examples=examples(25))
@given(st.lists(st.tuples(st.floats(-3, 3), st.integers(0, 4), st.integers(0, 4),
                          st.integers(0, 2)), min_size=1, max_size=6),
       st.floats(-2, 2), st.floats(-2, 2))
def test_pythagorean_keeps_the_value_and_leaves_no_cosine_square(terms, u, v) -> None:
    """Σ c sinᵖ(a) cosʳ(a) bᵏ: the reduced polynomial has the same value everywhere, and no
    power of a cosine above 1."""
    a, b = sympy.symbols("a b")
    gens = Generators()
    s, c, bb = gens(sympy.sin(a)), gens(sympy.cos(a)), gens(b)
    p: dict = {}
    for coef, ps, pc, pb in terms:
        t = {(): coef}
        for base, n in ((s, ps), (c, pc), (bb, pb)):
            for _ in range(n):
                t = multiply(t, base)
        p = add(p, t)
    reduced = pythagorean(p, gens)
    at = {a: u, b: v}
    assert float(to_sympy(reduced, gens).subs(at) if reduced else 0.0) == pytest.approx(
        float(to_sympy(p, gens).subs(at) if p else 0.0), abs=1e-9)
    cosines = {g for g, e in enumerate(gens.exprs) if isinstance(e, sympy.cos)}
    assert all(e <= 1 for m in reduced for g, e in m if g in cosines)
