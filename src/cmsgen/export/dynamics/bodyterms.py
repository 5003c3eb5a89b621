"""Per-body MX terms of a symbolic model for compact code generation (method III, ch. IV).

Body i moves with ξ_i = [v_i; ω_i] = J_i(q) q̇ (6, k_i; J_i acts on the coordinates of its
ancestors and of its own free joint axes, ``idx``) and carries the body mass matrix
𝕄_i(η_i) = [[𝕄_rr, 𝕄_rf], [·, M_ff]] of its invariants (eqs. IV-20 … IV-29):

    𝕄_rr = M_rr + E Sᵀ + S Eᵀ + E N Eᵀ,   𝕄_rf = M_rf + E H,   E = [0; I₃]
    S = Σ_j η_j S_j (6, 3),   H = Σ_j η_j H_j (3, m),   N = Σ_{j≤l} η_j η_l (N_jl + N_lj)/(1+δ_jl)

Splitting the columns of J_i into those of the parent chain, J_i^P (6, p), and of its own
joint axes, J_i^E (6, a), its own coordinates o_i = (joint axes, η_i) couple to the parent
chain only through C_i = [𝕄_rr J_i^E, 𝕄_rf] (6, a + m). This module gathers these blocks
of every body (its mass functions: :mod:`cmsgen.export.dynamics.body_mass`);
:mod:`cmsgen.export.dynamics.structured` assembles M(q) and solves for q̈ from them.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.sparse as sp

from cmsgen.export.dynamics.body_mass import body_mass_kernel, shared_body_function
from cmsgen.symbolic.scalars import body_tag

__all__ = ["BodyTerms", "body_terms", "scatter"]


@dataclass(frozen=True, eq=False)
class BodyTerms:
    """MX blocks of one moving body (module docstring); index arrays are positions in q.

    ``parent`` (p,) the coordinates of the parent chain, ``joint`` (a,) its own free joint
    axes, ``modal`` (m,) its η; ``jp`` (6, p) and its transpose ``jpt``, ``je`` (6, a),
    ``mrr`` (6, 6), ``mrf`` (6, m), ``c`` (6, a + m).
    """

    name: str
    body: int
    parent: np.ndarray
    joint: np.ndarray
    modal: np.ndarray
    jp: ca.MX
    jpt: ca.MX
    je: ca.MX
    mrr: ca.MX
    mrf: ca.MX
    c: ca.MX

    @property
    def own(self) -> np.ndarray:
        """Its own coordinates: joint axes, then modal (a + m,)."""
        return np.concatenate([self.joint, self.modal])


def body_terms(model, q: ca.MX, jacobians: list, omega_cross: bool = True,
               q_mass: ca.MX | None = None,
               functions: dict | None = None) -> list[BodyTerms | None]:
    """:class:`BodyTerms` of every body (None for a body at rest, J = 0).

    ``jacobians[i]`` is the :class:`~cmsgen.symbolic.jacobians.BodyJacobian` of body i. The
    body masses 𝕄_i(η_i) take their η from ``q_mass`` (default ``q``): a second symbol
    there keeps them out of reverse-mode gradients in q (:func:`body_mass_gradient`).
    Instances with the same invariants share one mass function when ``functions`` is a dict
    (:func:`shared_body_function`).

    Examples
    --------
    >>> from cmsgen.symbolic import BodyData, build_model
    >>> from cmsgen.symbolic.jacobians import body_jacobians
    >>> from cmsgen.symbolic.recursion import junctions
    >>> b = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("free",) * 3,
    ...              sp.diags([2.0] * 3 + [1.0] * 3, format="csr"), sp.csr_matrix((6, 6)),
    ...              np.zeros((1, 3)), np.zeros((6, 0)))
    >>> model = build_model([b])
    >>> q = ca.MX.sym("q", 6)
    >>> jacs = body_jacobians(model.bodies, model.layout, junctions(model.bodies, model.layout, q))
    >>> t = body_terms(model, q, jacs)[0]
    >>> t.parent.tolist(), t.c.shape
    ([0, 1, 2, 3, 4, 5], (6, 0))
    """
    lay = model.layout
    qm = q if q_mass is None else q_mass
    out: list[BodyTerms | None] = []
    for i, (body, inv, jac) in enumerate(zip(model.bodies, model.invariants, jacobians,
                                             strict=True)):
        s0, s1 = lay.modal[i]
        if jac is None:
            out.append(None)
            continue
        jp, je = jac.jp, jac.je
        mass = shared_body_function(functions, f"mass{int(omega_cross)}", inv, body_tag(i),
                                    lambda v, nm: body_mass_kernel(v, nm, omega_cross))
        mrr, mrf = mass(qm[s0:s1] if s1 > s0 else ca.MX(0, 1))
        c = ca.horzcat(ca.mtimes(mrr, je), mrf)
        out.append(BodyTerms(body.name, i, jac.parent, jac.joint, np.arange(s0, s1), jp, jp.T,
                             je, mrr, mrf, c))
    return out


def scatter(n: int, parts: list[tuple[np.ndarray, ca.MX]]) -> ca.MX:
    """v (n,) = Σ_parts e[idx] · value: sums of vector pieces at index sets, by one sparse
    0/1 product.

    Examples
    --------
    >>> v = scatter(4, [(np.array([0, 2]), ca.MX(ca.DM([1.0, 2.0]))),
    ...                 (np.array([2]), ca.MX(ca.DM([5.0])))])
    >>> np.array(ca.evalf(v)).ravel().tolist()
    [1.0, 0.0, 7.0, 0.0]
    """
    parts = [(np.asarray(i, dtype=np.int64), v) for i, v in parts if np.size(i)]
    if not parts:
        return ca.MX(n, 1)
    rows = np.concatenate([i for i, _ in parts])
    e = sp.csc_matrix((np.ones(rows.size), (rows, np.arange(rows.size))), shape=(n, rows.size))
    return ca.mtimes(ca.DM(e), ca.vertcat(*[v for _, v in parts]))
