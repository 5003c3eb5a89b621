"""Expanded sparse polynomials of a CasADi SX graph, for printing equations (section V-2-2).

The equations of motion of the symbolic model are polynomials in the coordinates q, the rates
q̇ and the sines and cosines of the joint and attitude angles. Translating the SX graph into a
sympy tree and calling ``sympy.expand`` re-expands every shared sub-expression once per use
(116 s for 6 coordinates); here each instruction is evaluated once, on expanded polynomials

    p = Σ_m c_m Π_g x_g^(e_mg),   m ↦ c_m a dict from monomials to float coefficients,

whose generators ``x_g`` are the graph's inputs (sympy symbols) and, exactly, every value that
is not a polynomial of them: ``sin(e)``, ``cos(e)``, ``1/e``, ``sqrt(e)`` … of a polynomial
``e`` become generators of their own (its sympy expression; a constant factor sympy pulls out,
as in ``sin(−q) = −sin(q)``, goes to the coefficient). Monomials are tuples of
``(generator, power)`` pairs sorted by generator.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import casadi as ca
import numpy as np
import sympy

__all__ = ["Generators", "Polynomial", "add", "function_to_polynomials", "multiply",
           "pythagorean", "to_sympy"]

Monomial = tuple[tuple[int, int], ...]
Polynomial = dict[Monomial, float]

_FUNCTIONS: dict[int, Callable[[sympy.Expr], sympy.Expr]] = {
    ca.OP_SIN: sympy.sin, ca.OP_COS: sympy.cos, ca.OP_TAN: sympy.tan, ca.OP_SQRT: sympy.sqrt,
    ca.OP_EXP: sympy.exp, ca.OP_LOG: sympy.log, ca.OP_FABS: sympy.Abs,
}


_BINARY = {ca.OP_ADD, ca.OP_SUB, ca.OP_MUL, ca.OP_DIV, ca.OP_POW, ca.OP_CONSTPOW}


class Generators:
    """The generators x_g of a set of polynomials: sympy expressions, numbered in order."""

    def __init__(self) -> None:
        self.exprs: list[sympy.Expr] = []
        self._index: dict[sympy.Expr, int] = {}

    def __call__(self, expr: sympy.Expr) -> Polynomial:
        """The polynomial ``expr`` = c · x_g (x_g = ``expr`` / c, c its constant factor)."""
        c, rest = sympy.sympify(expr).as_coeff_Mul()
        if rest == 1:
            return _constant(float(c))
        g = self._index.setdefault(rest, len(self.exprs))
        if g == len(self.exprs):
            self.exprs.append(rest)
        return {((g, 1),): float(c)}


def _constant(c: float) -> Polynomial:
    return {(): c} if c != 0.0 else {}


def add(a: Polynomial, b: Polynomial, sign: float = 1.0) -> Polynomial:
    out = dict(a)
    for m, c in b.items():
        s = out.get(m, 0.0) + sign * c
        if s == 0.0:
            out.pop(m, None)
        else:
            out[m] = s
    return out


def _mono_mul(a: Monomial, b: Monomial) -> Monomial:
    powers = dict(a)
    for g, e in b:
        powers[g] = powers.get(g, 0) + e
    return tuple(sorted(powers.items()))


def multiply(a: Polynomial, b: Polynomial) -> Polynomial:
    if len(a) < len(b):
        a, b = b, a
    out: Polynomial = {}
    for mb, cb in b.items():
        for ma, ca_ in a.items():
            m = _mono_mul(ma, mb) if mb else ma
            out[m] = out.get(m, 0.0) + ca_ * cb
    return {m: c for m, c in out.items() if c != 0.0}


def _power(a: Polynomial, n: int) -> Polynomial:
    out = _constant(1.0)
    for _ in range(n):
        out = multiply(out, a)
    return out


def to_sympy(p: Polynomial, gens: Generators) -> sympy.Expr:
    """Σ_m c_m Π_g x_g^e as a sympy expression (whole coefficients as Integers, the others as
    full-precision Floats).

    Examples
    --------
    >>> g = Generators()
    >>> x = g(sympy.Symbol("x"))
    >>> to_sympy(add(multiply(x, x), _constant(2.0)), g)
    x**2 + 2
    """
    return sympy.Add(*(_number(c) * sympy.Mul(*(gens.exprs[g] ** e for g, e in m))
                       for m, c in p.items()))


def _number(c: float) -> sympy.Number:
    return sympy.Integer(int(c)) if c.is_integer() else sympy.Float(c)


def pythagorean(p: Polynomial, gens: Generators) -> Polynomial:
    """``p`` reduced by cos²a = 1 − sin²a: every power of a generator ``cos(a)`` above 1 is
    traded for powers of ``sin(a)`` (a generator of its own, added if it was not one). The
    identities sin²a + cos²a = 1 of distinct arguments a have coprime leading terms cos²a, so
    the reduced form is unique: ``p`` and ``q`` equal as functions reduce to the same
    polynomial (up to round-off), and 47 sin²a + 47 cos²a becomes 47.

    Examples
    --------
    >>> g = Generators()
    >>> a = sympy.Symbol("a")
    >>> s, c = g(sympy.sin(a)), g(sympy.cos(a))
    >>> to_sympy(pythagorean(add(multiply(s, s), multiply(c, multiply(c, c))), g), g)
    -sin(a)**2*cos(a) + sin(a)**2 + cos(a)
    >>> pythagorean(add(multiply(s, s), multiply(c, c)), g)
    {(): 1.0}
    """
    sine: dict[int, Polynomial] = {}
    for k, e in enumerate(list(gens.exprs)):
        if isinstance(e, sympy.cos):
            sine[k] = add(_constant(1.0), multiply(*(2 * [gens(sympy.sin(e.args[0]))])), -1.0)
    out: Polynomial = {}
    for m, c in p.items():
        if not any(g in sine and e > 1 for g, e in m):
            out = add(out, {m: c})
            continue
        term = _constant(c)
        for g, e in m:
            if g in sine and e > 1:
                term = multiply(term, _power(sine[g], e // 2))
                e %= 2
            if e:
                term = multiply(term, {((g, e),): 1.0})
        out = add(out, term)
    return out


def _nonpolynomial(op: int, args: Sequence[Polynomial], gens: Generators) -> Polynomial:
    """A generator for the value of ``op`` on arguments that are not constants."""
    e = [to_sympy(a, gens) for a in args]
    if op in _FUNCTIONS:
        return gens(_FUNCTIONS[op](e[0]))
    if op == ca.OP_INV:
        return gens(1 / e[0])
    if op == ca.OP_DIV:
        return multiply(args[0], gens(1 / e[1]))
    if op in (ca.OP_POW, ca.OP_CONSTPOW):
        return gens(e[0] ** e[1])
    raise NotImplementedError(f"CasADi operation {op} is not translated to a polynomial")


def _constant_value(p: Polynomial) -> float | None:
    return p.get((), 0.0) if all(not m for m in p) else None


def _binary(op: int, a: Polynomial, b: Polynomial, gens: Generators) -> Polynomial:
    if op == ca.OP_ADD:
        return add(a, b)
    if op == ca.OP_SUB:
        return add(a, b, -1.0)
    if op == ca.OP_MUL:
        return multiply(a, b)
    cb = _constant_value(b)
    if op == ca.OP_DIV and cb is not None and cb != 0.0:
        return {m: c / cb for m, c in a.items()}
    if op in (ca.OP_POW, ca.OP_CONSTPOW) and cb is not None and float(cb).is_integer() \
            and 0 <= cb <= 16:
        return _power(a, int(cb))
    return _nonpolynomial(op, (a, b), gens)


def _unary(op: int, a: Polynomial, gens: Generators) -> Polynomial:
    if op == ca.OP_NEG:
        return {m: -c for m, c in a.items()}
    if op == ca.OP_SQ:
        return multiply(a, a)
    if op == ca.OP_TWICE:
        return {m: 2.0 * c for m, c in a.items()}
    if op == ca.OP_ASSIGN:
        return a
    return _nonpolynomial(op, (a,), gens)     # of a constant: gens gives back a constant


def function_to_polynomials(f: ca.Function, inputs: Sequence[Sequence[sympy.Symbol]],
                            gens: Generators) -> list[list[list[Polynomial]]]:
    """Each output of the SX function ``f`` as a dense list of rows of expanded polynomials
    in ``inputs`` (one list of sympy symbols per input of ``f``), on the generators ``gens``.

    Examples
    --------
    >>> x = ca.SX.sym("x", 2)
    >>> f = ca.Function("f", [x], [(x[0] + x[1]) ** 2 * ca.sin(x[0])])
    >>> a, b = sympy.symbols("a b")
    >>> g = Generators()
    >>> (out,) = function_to_polynomials(f, [[a, b]], g)
    >>> sympy.expand(to_sympy(out[0][0], g) - (a + b) ** 2 * sympy.sin(a))
    0
    """
    g = f if f.is_a("SXFunction") else f.expand()
    res = [[[{} for _ in range(g.size2_out(k))] for _ in range(g.size1_out(k))]
           for k in range(g.n_out())]
    work: dict[int, Polynomial] = {}
    for k in range(g.n_instructions()):
        op = g.instruction_id(k)
        i, o = g.instruction_input(k), g.instruction_output(k)
        if op == ca.OP_CONST:
            work[o[0]] = _constant(float(g.instruction_constant(k)))
        elif op == ca.OP_INPUT:
            sp_i = g.sparsity_in(i[0])
            work[o[0]] = gens(inputs[i[0]][sp_i.row()[i[1]] + g.size1_in(i[0])
                                           * _column(sp_i, i[1])])
        elif op == ca.OP_OUTPUT:
            sp_o = g.sparsity_out(o[0])
            res[o[0]][sp_o.row()[o[1]]][_column(sp_o, o[1])] = work[i[0]]
        elif op in _BINARY:
            work[o[0]] = _binary(op, work[i[0]], work[i[1]], gens)
        else:
            work[o[0]] = _unary(op, work[i[0]], gens)
    return res


def _column(sp_: ca.Sparsity, nz: int) -> int:
    return int(np.searchsorted(np.array(sp_.colind()), nz, side="right") - 1)
