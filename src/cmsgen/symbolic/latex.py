"""LaTeX rendering of the equations of motion of a small model (thesis section V-2-2).

The CasADi SX graphs of ``M(q)``, ``h(q, q̇)``, ``Q(q)`` and ``T``, ``V`` are translated
instruction by instruction into sympy, then printed as

    Σ_j M_kj(q) q̈_j + h_k(q, q̇) + Σ_j B_kj q̇_j + Σ_j K_kj q_j = Σ_l Q_kl(q) u_l

with numbers rounded to ``digits`` significant digits and negligible terms dropped (below
``tol`` of the largest coefficient of their group — inertial and gyroscopic, damping,
stiffness, input — in their equation: round-off of the translation).  Meant
for insight into the terms of models with a handful of coordinates (the expressions grow
quickly with the model).
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import sympy

from cmsgen.symbolic.lagrange import SymbolicModel
from cmsgen.symbolic.polynomial import (
    Generators,
    Polynomial,
    add,
    function_to_polynomials,
    multiply,
    pythagorean,
    to_sympy,
)

__all__ = ["LatexEquations", "function_to_sympy", "latex_equations"]

_UNARY = {
    ca.OP_NEG: lambda a: -a, ca.OP_SIN: sympy.sin, ca.OP_COS: sympy.cos,
    ca.OP_TAN: sympy.tan, ca.OP_SQ: lambda a: a**2, ca.OP_SQRT: sympy.sqrt,
    ca.OP_EXP: sympy.exp, ca.OP_LOG: sympy.log, ca.OP_INV: lambda a: 1 / a,
    ca.OP_TWICE: lambda a: 2 * a, ca.OP_ASSIGN: lambda a: a, ca.OP_FABS: sympy.Abs,
}
_BINARY = {
    ca.OP_ADD: lambda a, b: a + b, ca.OP_SUB: lambda a, b: a - b,
    ca.OP_MUL: lambda a, b: a * b, ca.OP_DIV: lambda a, b: a / b,
    ca.OP_POW: lambda a, b: a**b, ca.OP_CONSTPOW: lambda a, b: a**b,
}


def function_to_sympy(f: ca.Function, inputs: list[list[sympy.Symbol]]) -> list[sympy.Matrix]:
    """Translate an SX ``ca.Function`` into sympy matrices (one per output, dense).

    Examples
    --------
    >>> x = ca.SX.sym("x", 2)
    >>> f = ca.Function("f", [x], [ca.sin(x[0]) * x[1] + 2])
    >>> a, b = sympy.symbols("a b")
    >>> function_to_sympy(f, [[a, b]])[0][0]
    b*sin(a) + 2
    """
    g = f if f.is_a("SXFunction") else f.expand()
    res = [sympy.zeros(*g.size_out(k)) for k in range(g.n_out())]
    sparsity = [g.sparsity_out(k) for k in range(g.n_out())]
    work: dict[int, sympy.Expr] = {}
    for k in range(g.n_instructions()):
        op = g.instruction_id(k)
        i, o = g.instruction_input(k), g.instruction_output(k)
        if op == ca.OP_CONST:
            c = float(g.instruction_constant(k))
            work[o[0]] = sympy.Integer(int(c)) if c.is_integer() else sympy.Float(c)
        elif op == ca.OP_INPUT:
            work[o[0]] = inputs[i[0]][g.sparsity_in(i[0]).row()[i[1]]
                                      + g.size1_in(i[0]) * _col(g.sparsity_in(i[0]), i[1])]
        elif op == ca.OP_OUTPUT:
            sp_o = sparsity[o[0]]
            res[o[0]][sp_o.row()[o[1]], _col(sp_o, o[1])] = work[i[0]]
        elif op in _UNARY:
            work[o[0]] = _UNARY[op](work[i[0]])
        elif op in _BINARY:
            work[o[0]] = _BINARY[op](work[i[0]], work[i[1]])
        else:
            raise NotImplementedError(f"CasADi operation {op} is not translated to sympy")
    return res


def _col(sp_: ca.Sparsity, nz: int) -> int:
    return int(np.searchsorted(np.array(sp_.colind()), nz, side="right") - 1)


@dataclass(frozen=True)
class LatexEquations:
    """LaTeX strings: one equation of motion per coordinate, T and V, and the symbol legend."""

    equations: tuple[str, ...]
    kinetic: str
    potential: str
    legend: dict[str, str]


def _clean(p: Polynomial, gens: Generators, digits: int, tol: float) -> sympy.Expr:
    """The polynomial ``p`` without its terms below ``tol`` of its largest coefficient,
    numbers rounded to ``digits`` significant digits."""
    big = max((abs(c) for c in p.values()), default=0.0)
    out = to_sympy({m: c for m, c in p.items() if abs(c) > tol * big}, gens)
    return out.xreplace({f: sympy.Integer(int(f)) if float(f).is_integer()
                         else sympy.Float(f, digits) for f in out.atoms(sympy.Float)})


def _sum(terms: list[Polynomial]) -> Polynomial:
    out: Polynomial = {}
    for t in terms:
        out = add(out, t)
    return out


def _linear(matrix: np.ndarray, x: list[Polynomial]) -> list[Polynomial]:
    """``matrix @ x`` for a numeric matrix and generators ``x``."""
    return [_sum([{m: a * c for m, c in xj.items()} for a, xj in zip(row, x, strict=True)
                  if a != 0.0]) for row in np.asarray(matrix, dtype=float)]


def latex_equations(model: SymbolicModel, digits: int = 4, tol: float = 1e-9) -> LatexEquations:
    """LaTeX of the equations of motion, T and V of a small model (module docstring).

    Coordinates print as ``q_k`` (legend: ``q_k`` → coordinate name), inputs as ``u_l``.

    Examples
    --------
    >>> import scipy.sparse as sp
    >>> from cmsgen.symbolic import BodyData, build_model
    >>> b = BodyData("a", None, np.zeros(3), None, np.eye(3), ("locked",) * 3,
    ...              2 * sp.identity(6, format="csr"), 8 * sp.identity(6, format="csr"),
    ...              np.zeros((1, 3)), np.eye(6)[:, :1])
    >>> latex_equations(build_model([b])).equations[0]
    '2 \\\\ddot{q}_{1} + 8 q_{1} = 0'
    """
    if model.layout.n_driven:
        raise NotImplementedError("LaTeX rendering of driven (rheonomic) axes is not provided")
    n = model.n_q
    q = [sympy.Symbol(f"q_{{{k + 1}}}") for k in range(n)]
    qd = [sympy.Symbol(rf"\dot{{q}}_{{{k + 1}}}") for k in range(n)]
    qdd = [sympy.Symbol(rf"\ddot{{q}}_{{{k + 1}}}") for k in range(n)]
    nu = model.input_matrix.size2_out(0)
    u = [sympy.Symbol(f"u_{{{k + 1}}}") for k in range(nu)]
    gens = Generators()
    (mass,) = function_to_polynomials(model.mass_matrix, [q], gens)
    (bias,) = function_to_polynomials(model.bias, [q, qd], gens)
    (qmat,) = function_to_polynomials(model.input_matrix, [q], gens)
    (tv,) = function_to_polynomials(model.energy, [q + qd], gens)
    qdd_p, qd_p, q_p, u_p = ([gens(s) for s in v] for v in (qdd, qd, q, u))
    # inertial (M q̈ + h), damping and stiffness terms are disjoint monomials of very
    # different sizes: each group drops its own round-off (a stiffness of 1.6e5 beside
    # inertia coefficients of order 1 dropped thousands of inertial terms: 3.4e-3 of them)
    inertial = [pythagorean(_sum([*(multiply(mass[k][j], qdd_p[j]) for j in range(n)),
                                  bias[k][0]]), gens) for k in range(n)]
    parts = (inertial, _linear(model.damping, qd_p), _linear(model.stiffness, q_p))
    rhs = [pythagorean(_sum([multiply(qmat[k][j], u_p[j]) for j in range(nu)]), gens)
           for k in range(n)]
    eqs = tuple(sympy.latex(sympy.Eq(sympy.Add(*(_clean(p[k], gens, digits, tol)
                                                 for p in parts)),
                                     _clean(rhs[k], gens, digits, tol)))
                for k in range(n))
    legend = {f"q_{{{k + 1}}}": name for k, name in enumerate(model.names)}
    legend.update({f"u_{{{k + 1}}}": name for k, name in enumerate(model.input_names)})
    kinetic, potential = (sympy.latex(_clean(pythagorean(e[0], gens), gens, digits, tol))
                          for e in tv)
    return LatexEquations(eqs, kinetic, potential, legend)
