"""The body mass matrix of one flexible body as a CasADi function of its modal coordinates.

Body i carries 𝕄_i(η) = [[𝕄_rr, 𝕄_rf], [·, M_ff]] of its invariants (eqs. IV-20 … IV-29):

    𝕄_rr = M_rr + E Sᵀ + S Eᵀ + E N Eᵀ,   𝕄_rf = M_rf + E H,   E = [0; I₃]
    S = Σ_j η_j S_j (6, 3),   H = Σ_j η_j H_j (3, m),   N = Σ_{j≤l} η_j η_l (N_jl + N_lj)/(1+δ_jl)

:func:`body_mass_function` forms it from the stacked invariants, :func:`body_mass_gradient`
its explicit η-gradient, and :func:`body_mass_kernel` / :func:`body_gradient_kernel` the
same through the quadratic C kernel (:mod:`cmsgen.export.emit.quadratic_plan`); bodies of
equal invariants share one function (:func:`shared_body_function`), so that the generated C
holds its constant arrays once and its size does not grow with the FE mesh.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable

import casadi as ca
import numpy as np
import scipy.sparse as sp

from cmsgen.symbolic.invariants import Invariants

__all__ = ["body_gradient_kernel", "body_mass_function", "body_mass_gradient",
           "body_mass_kernel", "constant", "shared_body_function"]


def constant(a: np.ndarray) -> ca.DM:
    """DM of a numpy array: dense when at least a third of it is nonzero (dense product
    kernels), else sparse (structural zeros dropped).

    Examples
    --------
    >>> constant(np.eye(4)).is_dense(), constant(np.ones((2, 2))).is_dense()
    (False, True)
    """
    a = np.asarray(a, dtype=float)
    if a.size and np.count_nonzero(a) >= a.size / 3:
        return ca.DM(a)
    return ca.DM(sp.csc_matrix(a))


def _stacked(inv: Invariants) -> tuple[np.ndarray, np.ndarray]:
    """S̄ (18, m), row 6a + i = S_j[i, a] over j, and H̄ (3m, m), row 3l + a = H_j[a, l]:
    S(η) = reshape(S̄ η, 6, 3), H(η) = reshape(H̄ η, 3, m)."""
    m = inv.n_modes
    return (inv.s1.transpose(1, 0, 2).reshape(18, m),
            inv.h1.transpose(2, 0, 1).reshape(3 * m, m))


def _pair_coefficients(n2: np.ndarray, m: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(6, m(m+1)/2) coefficients of the symmetric N(η) on the products η_j η_l, j ≤ l, and
    the triangular index pairs; rows are the entries (a, b), a ≤ b, of N."""
    t = n2.reshape(m, 3, m, 3)                              # t[j, a, l, b]
    t = 0.5 * (t + t.transpose(0, 3, 2, 1))                 # symmetric in (a, b)
    f = t.transpose(1, 3, 0, 2)                             # f[a, b, j, l]
    f = f + f.transpose(0, 1, 3, 2)
    j, l = np.triu_indices(m)
    coef = f[:, :, j, l] * np.where(j == l, 0.5, 1.0)
    a, b = np.triu_indices(3)
    return coef[a, b], j, l


def body_mass_function(inv: Invariants, name: str, omega_cross: bool = True) -> ca.Function:
    """``mass_i(η) -> (𝕄_rr (6, 6), 𝕄_rf (6, m))`` of one body (MX, constant arrays).

    Formulas in the module docstring; N(η) costs m² + 6 m(m+1)/2 multiply-adds.

    Examples
    --------
    >>> from cmsgen.symbolic.invariants import compute_invariants
    >>> inv = compute_invariants(sp.identity(12, format="csr"), sp.csr_matrix((12, 12)),
    ...                          np.array([[0.0, 0, 0], [1.0, 0, 0]]), np.eye(12)[:, [1]])
    >>> mrr, mrf = body_mass_function(inv, "b")([0.0])
    >>> float(mrr[5, 5]), mrf.shape            # Σ m r² about z; one mode
    (3.0, (6, 1))
    """
    m = inv.n_modes
    eta = ca.MX.sym("eta", m)
    mrr = ca.MX(ca.DM(inv.mass_rr))
    mrf = ca.MX(ca.DM(inv.coupling))
    if m and omega_cross:
        s_r, h_r = _stacked(inv)
        s_eta = ca.reshape(ca.mtimes(constant(s_r), eta), 6, 3)
        h_eta = ca.reshape(ca.mtimes(constant(h_r), eta), 3, m)
        coef, j, l = _pair_coefficients(inv.n2, m)
        pairs = ca.vec(ca.mtimes(eta, eta.T))[(j + l * m).tolist()]
        n6 = ca.mtimes(ca.DM(coef), pairs)                      # N_aa, N_ab (a ≤ b)
        nq = ca.reshape(n6[[0, 1, 2, 1, 3, 4, 2, 4, 5]], 3, 3)
        e = ca.DM(np.vstack([np.zeros((3, 3)), np.eye(3)]))
        se = ca.mtimes(s_eta, e.T)
        mrr = mrr + se + se.T + ca.mtimes(e, ca.mtimes(nq, e.T))
        mrf = mrf + ca.mtimes(e, h_eta)
    return ca.Function(f"mass_{name}", [eta], [mrr, mrf], ["eta"], ["Mrr", "Mrf"])


def body_mass_gradient(inv: Invariants, name: str) -> ca.Function:
    """``mgrad_i(η, ξ, η̇) -> g (m,)``: the explicit η-gradient of the body's kinetic energy
    T_i = ½ ξᵀ 𝕄_rr(η) ξ + ξᵀ 𝕄_rf(η) η̇ at fixed ξ = [v; ω] (module docstring):

        g_j = ξᵀ S_j ω + ωᵀ H_j η̇ + ½ ωᵀ (∂N/∂η_j) ω,   ½ ωᵀ N ω = ½ Σ_{j≤l} c_jl η_j η_l,
        g = S̄ᵀ vec(ξ ωᵀ) + H̄ᵀ vec(ω η̇ᵀ) + ½ (C + Cᵀ) η

    (S̄ (18, m), H̄ (3m, m) the stacked S_j, H_j; c = coefᵀ w(ω) (m(m+1)/2,)). The constant
    arrays are stored in the orientation these products need: reverse-mode differentiation of
    :func:`body_mass_function` would transpose them at run time.

    Examples
    --------
    >>> from cmsgen.symbolic.invariants import compute_invariants
    >>> inv = compute_invariants(sp.identity(12, format="csr"), sp.csr_matrix((12, 12)),
    ...                          np.array([[0.0, 0, 0], [1.0, 0, 0]]), np.eye(12)[:, [7]])
    >>> eta, xi, etad = ca.MX.sym("e", 1), ca.MX.sym("x", 6), ca.MX.sym("d", 1)
    >>> mrr, mrf = body_mass_function(inv, "b")(eta)
    >>> t = 0.5 * ca.dot(xi, ca.mtimes(mrr, xi)) + ca.dot(xi, ca.mtimes(mrf, etad))
    >>> ad = ca.Function("ad", [eta, xi, etad], [ca.gradient(t, eta)])
    >>> args = (0.3, np.arange(1.0, 7.0), 0.7)
    >>> bool(np.isclose(float(body_mass_gradient(inv, "b")(*args)), float(ad(*args))))
    True
    """
    m = inv.n_modes
    eta, xi, eta_d = ca.MX.sym("eta", m), ca.MX.sym("xi", 6), ca.MX.sym("etad", m)
    if not m:
        return ca.Function(f"mgrad_{name}", [eta, xi, eta_d], [ca.MX(0, 1)])
    om = xi[3:]
    s_r, h_r = _stacked(inv)
    lin = ca.vertcat(ca.vec(ca.mtimes(xi, om.T)), ca.vec(ca.mtimes(om, eta_d.T)))
    g = ca.mtimes(constant(np.ascontiguousarray(np.vstack([s_r, h_r]).T)), lin)
    coef, j, l = _pair_coefficients(inv.n2, m)
    w = ca.vertcat(om[0] ** 2, 2 * om[0] * om[1], 2 * om[0] * om[2], om[1] ** 2,
                   2 * om[1] * om[2], om[2] ** 2)                # ωᵀ N ω = wᵀ n6
    c = ca.mtimes(constant(np.ascontiguousarray(coef.T)), w)      # (m(m+1)/2,)
    k = np.empty((m, m), dtype=np.int64)
    k[j, l] = np.arange(j.size)
    k[l, j] = np.arange(j.size)
    half = np.where(np.eye(m, dtype=bool), 1.0, 0.5)
    csym = ca.reshape(c[k.ravel(order="F").tolist()], m, m) * ca.DM(half)
    return ca.Function(f"mgrad_{name}", [eta, xi, eta_d], [g + ca.mtimes(csym, eta)],
                       ["eta", "xi", "etad"], ["g"])


def body_gradient_kernel(inv: Invariants, name: str) -> ca.Function:
    """:func:`body_mass_gradient` as cmsgen's gradient C kernel (an external function,
    ``CMSGEN_GRADIENT`` in ``c/kernels/cmsgen_kernels_impl.h``): the products with S̄ᵀ, H̄ᵀ and
    the pair coefficients of N in C, not as CasADi's dense products. No derivatives (the
    gradient enters h, which is not differentiated). A body without modes keeps the MX
    function.

    Examples
    --------
    >>> from cmsgen.symbolic.invariants import compute_invariants
    >>> inv = compute_invariants(sp.identity(12, format="csr"), sp.csr_matrix((12, 12)),
    ...                          np.array([[0.0, 0, 0], [1.0, 0, 0]]), np.eye(12)[:, [7]])
    >>> args = (0.3, np.arange(1.0, 7.0), 0.7)
    >>> k, f = body_gradient_kernel(inv, "b"), body_mass_gradient(inv, "b")
    >>> bool(np.allclose(np.array(k(*args)), np.array(f(*args)), rtol=1e-14, atol=0))
    True
    """
    from cmsgen.export.emit.kernels import external, make_plan

    m = inv.n_modes
    if not m:
        return body_mass_gradient(inv, name)
    s_r, h_r = _stacked(inv)
    g = np.ascontiguousarray(np.vstack([s_r, h_r]).T)          # (m, 18 + 3m)
    coef, j, l = _pair_coefficients(inv.n2, m)                  # (6, m(m+1)/2)
    vec = ca.Sparsity.dense
    plan = make_plan("gradient", [vec(m, 1), vec(6, 1), vec(m, 1)], [vec(m, 1)],
                     g.shape[1] + j.size, [m, j.size, g.shape[1], *j, *l],
                     np.concatenate([g.ravel(), coef.ravel()]))
    return external(plan)


def body_mass_kernel(inv: Invariants, name: str, omega_cross: bool = True) -> ca.Function:
    """:func:`body_mass_function` as cmsgen's quadratic C kernel (an external function with
    its forward and reverse derivatives, :func:`~cmsgen.export.emit.quadratic_plan.quadratic_plan`):
    the products with the invariants' constant arrays in C, not as CasADi's dense products.
    A body without modes keeps the MX function (constants only).

    Examples
    --------
    >>> from cmsgen.symbolic.invariants import compute_invariants
    >>> inv = compute_invariants(sp.identity(12, format="csr"), sp.csr_matrix((12, 12)),
    ...                          np.array([[0.0, 0, 0], [1.0, 0, 0]]), np.eye(12)[:, [7]])
    >>> k, f = body_mass_kernel(inv, "b"), body_mass_function(inv, "b")
    >>> bool(np.allclose(np.array(k(0.3)[1]), np.array(f(0.3)[1]), rtol=1e-14, atol=0))
    True
    """
    from cmsgen.export.emit.kernels import external
    from cmsgen.export.emit.quadratic_plan import quadratic_plan

    f = body_mass_function(inv, name, omega_cross)
    return external(quadratic_plan(f)) if inv.n_modes else f


def shared_body_function(cache: dict | None, kind: str, inv: Invariants, name: str,
                         build: Callable[[Invariants, str], ca.Function]) -> ca.Function:
    """``build(inv, name)``, once per distinct set of invariants: instances of one component
    (same mass, coupling and inertia invariants) share one function, named after the first
    of them, so the generated C holds its constant arrays once. ``cache`` (a dict owned by
    the caller, or None for no sharing) maps (kind, content digest) to the function.

    Examples
    --------
    >>> from cmsgen.symbolic.invariants import compute_invariants
    >>> inv = compute_invariants(sp.identity(12, format="csr"), sp.csr_matrix((12, 12)),
    ...                          np.array([[0.0, 0, 0], [1.0, 0, 0]]), np.eye(12)[:, [7]])
    >>> cache = {}
    >>> f = shared_body_function(cache, "mass", inv, "a", body_mass_function)
    >>> g = shared_body_function(cache, "mass", inv, "b", body_mass_function)
    >>> f is g, f.name()
    (True, 'mass_a')
    """
    if cache is None:
        return build(inv, name)
    h = hashlib.sha1(kind.encode())
    for a in (inv.mass_rr, inv.coupling, inv.s1, inv.h1, inv.n2):
        h.update(repr(a.shape).encode())
        h.update(np.ascontiguousarray(a, dtype=float).tobytes())
    key = (kind, h.hexdigest())
    if key not in cache:
        cache[key] = build(inv, name)
    return cache[key]
