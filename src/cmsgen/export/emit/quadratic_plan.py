"""The plan of cmsgen's quadratic C kernel (:mod:`cmsgen.export.emit.kernels`).

A function of the modal coordinates η (m,) whose outputs — the body masses 𝕄_rr (6, 6),
𝕄_rf (6, m) of :mod:`cmsgen.export.dynamics.bodyterms` — are quadratic in η is evaluated as

    y = c + A η + Q π(η),   π = [η_j η_l]_{j ≤ l},

with c, A, Q read off its value, Jacobian and Hessian at η = 0 (:func:`quadratic_terms`) and
checked at random points; the kernel and its forward and reverse derivatives multiply only
the rows with a linear (quadratic) term (:func:`quadratic_plan`).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from cmsgen.errors import ModelError
from cmsgen.export.emit.kernels import Plan, make_plan

__all__ = ["quadratic_plan", "quadratic_terms"]


def quadratic_terms(f: ca.Function) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(c, A, Q) of a function of one vector η (m,) whose outputs, stacked column-major into
    y (n_y,), are quadratic in it: y = c + A η + Q π(η), π = [η_j η_l]_{j ≤ l} (pairs in the
    order of ``np.triu_indices(m)``), read off its value, Jacobian and Hessian at η = 0.

    Raises :class:`~cmsgen.errors.ModelError` unless it reproduces the function at random
    points to 1e-12 (relative to its magnitude).

    Examples
    --------
    >>> e = ca.MX.sym("e", 2)
    >>> c, a, q = quadratic_terms(ca.Function("t", [e], [ca.vertcat(1 + 2 * e[1], e[0] * e[1])]))
    >>> c.tolist(), a.tolist(), q.tolist()
    ([1.0, 0.0], [[0.0, 2.0], [0.0, 0.0]], [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    """
    m = f.size1_in(0)
    x = ca.MX.sym("x", m)
    y = ca.vertcat(*[ca.vec(ca.densify(v)) for v in f.call([x])])
    jac = ca.jacobian(y, x)
    ev = ca.Function("terms", [x], [y, jac, ca.jacobian(ca.vec(jac), x)])
    c, a, h = (np.array(v, dtype=float) for v in ev(np.zeros(m)))
    c = c.ravel()
    j, l = np.triu_indices(m)
    h = h.reshape(m, c.size, m).transpose(1, 0, 2)          # h[r, a, b] = ∂²y_r/∂η_a∂η_b
    q = h[:, j, l] * np.where(j == l, 0.5, 1.0)
    rng = np.random.default_rng(0)
    for _ in range(3):
        e = rng.normal(size=m)
        got = np.array(ev(e)[0], dtype=float).ravel()
        want = c + a @ e + q @ (e[j] * e[l])
        if np.abs(got - want).max(initial=0.0) > 1e-12 * max(1.0, np.abs(want).max(initial=0)):
            raise ModelError(f"{f.name()} is not quadratic in its input: no quadratic kernel")
    return c, a, q


def quadratic_plan(f: ca.Function) -> Plan:
    """The plan of the quadratic kernel (and of its forward and reverse derivatives) for a
    function of one dense vector η (m,) with two dense outputs, quadratic in η
    (:func:`quadratic_terms`; the body masses 𝕄_rr (6, 6), 𝕄_rf (6, m)). Only the rows with
    a linear (quadratic) term enter the products with A (Q).

    Examples
    --------
    >>> from cmsgen.export.emit.kernels import external
    >>> e = ca.MX.sym("e", 2)
    >>> f = ca.Function("t", [e], [1 + 2 * e[1], ca.vertcat(e[0] * e[1], 3.0)])
    >>> g = external(quadratic_plan(f))
    >>> [np.array(v).ravel().tolist() for v in g([0.5, 2.0])]
    [[5.0], [1.0, 3.0]]
    >>> x = ca.MX.sym("x", 2)
    >>> float(ca.Function("d", [x], [ca.jtimes(g(x)[1][0], x, ca.DM([1.0, 0.0]))])([0.5, 2.0]))
    2.0
    >>> np.array(ca.Function("r", [x], [ca.gradient(g(x)[1][0], x)])([0.5, 2.0])).ravel().tolist()
    [2.0, 0.5]
    """
    c, a, q = quadratic_terms(f)
    m, ny, n0 = f.size1_in(0), c.size, f.numel_out(0)
    rl = np.flatnonzero(np.any(a != 0, axis=1))
    rq = np.flatnonzero(np.any(q != 0, axis=1))
    j, l = np.triu_indices(m)
    part = [m, ny, n0, rl.size, rq.size, j.size, *rl, *rq, *j, *l]
    data = np.concatenate([c, a[rl].ravel(order="F"), q[rq].ravel(order="C")])
    work = 2 * ny + j.size + 2 * max(rl.size, rq.size)
    ins = [ca.Sparsity.dense(m, 1)]
    outs = [ca.Sparsity.dense(*f.size_out(0)), ca.Sparsity.dense(*f.size_out(1))]
    return make_plan("quadratic", ins, outs, work, part, data, companions=[
        ("fwd1_", "quadratic_fwd", [*ins, *outs, *ins], outs, work),
        ("adj1_", "quadratic_adj", [*ins, *outs, *outs], ins, work)])
