"""Small 3D beam-frame FE models and mode sets for the symbolic tests (independent of cmsgen.fe).

Euler-Bernoulli 12-DOF elements with consistent mass, assembled from COO triplets; modes are
fixed-interface (node 0 clamped) normal modes, mass-normalised, zero at the joint node.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse as sp

from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.geometry.rotations import elementary
from cmsgen.symbolic import BodyData


def _local(L: np.ndarray, e: float, g: float, a: float, iy: float, iz: float, rho: float):
    ne = L.size
    k = np.zeros((ne, 12, 12))
    m = np.zeros((ne, 12, 12))
    ip = iy + iz
    for (i, j), ck, cm in (((0, 6), e * a / L, rho * a * L / 6), ((3, 9), g * ip / L,
                                                                   rho * ip * L / 6)):
        blk_k = np.array([[1, -1], [-1, 1]])
        blk_m = np.array([[2, 1], [1, 2]])
        idx = np.array([i, j])
        k[:, idx[:, None], idx[None, :]] += ck[:, None, None] * blk_k
        m[:, idx[:, None], idx[None, :]] += cm[:, None, None] * blk_m
    for idx, ii, sgn in (((1, 5, 7, 11), iz, 1.0), ((2, 4, 8, 10), iy, -1.0)):
        idx = np.array(idx)
        s = sgn * L
        kb = np.array([[12 + 0 * L, 6 * s, -12 + 0 * L, 6 * s],
                       [6 * s, 4 * L**2, -6 * s, 2 * L**2],
                       [-12 + 0 * L, -6 * s, 12 + 0 * L, -6 * s],
                       [6 * s, 2 * L**2, -6 * s, 4 * L**2]]).transpose(2, 0, 1)
        mb = np.array([[156 + 0 * L, 22 * s, 54 + 0 * L, -13 * s],
                       [22 * s, 4 * L**2, 13 * s, -3 * L**2],
                       [54 + 0 * L, 13 * s, 156 + 0 * L, -22 * s],
                       [-13 * s, -3 * L**2, -22 * s, 4 * L**2]]).transpose(2, 0, 1)
        k[:, idx[:, None], idx[None, :]] += (e * ii / L**3)[:, None, None] * kb
        m[:, idx[:, None], idx[None, :]] += (rho * a * L / 420)[:, None, None] * mb
    return k, m


def frame(coords, elements, e=7e9, g=2.7e9, a=1e-3, iy=2e-7, iz=1e-7, rho=2700.0):
    """K, M (6n, 6n) csr of a beam frame; node k owns rows 6k..6k+5."""
    xyz = np.asarray(coords, float)
    el = np.asarray(elements, int)
    d = xyz[el[:, 1]] - xyz[el[:, 0]]
    L = np.linalg.norm(d, axis=1)
    e1 = d / L[:, None]
    ref = np.where(np.abs(e1[:, 2:3]) < 0.9, [[0.0, 0.0, 1.0]], [[0.0, 1.0, 0.0]])
    e2 = np.cross(ref, e1)
    e2 /= np.linalg.norm(e2, axis=1)[:, None]
    e3 = np.cross(e1, e2)
    lam = np.stack([e1, e2, e3], axis=1)                 # rows: local axes
    t = np.zeros((el.shape[0], 12, 12))
    for b in range(4):
        t[:, 3 * b:3 * b + 3, 3 * b:3 * b + 3] = lam
    kl, ml = _local(L, e, g, a, iy, iz, rho)
    kg = np.einsum("eji,ejk,ekl->eil", t, kl, t)
    mg = np.einsum("eji,ejk,ekl->eil", t, ml, t)
    dofs = (6 * el[:, :, None] + np.arange(6)).reshape(-1, 12)
    rows = np.broadcast_to(dofs[:, :, None], kg.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], kg.shape).ravel()
    n = 6 * xyz.shape[0]
    K = sp.coo_matrix((kg.ravel(), (rows, cols)), shape=(n, n)).tocsr()
    M = sp.coo_matrix((mg.ravel(), (rows, cols)), shape=(n, n)).tocsr()
    return K, M, xyz


def line(length, n_el, direction=(1.0, 0.0, 0.0)):
    """Node coordinates and elements of a straight beam from the origin."""
    s = np.linspace(0.0, length, n_el + 1)[:, None]
    return s * np.asarray(direction, float), np.c_[np.arange(n_el), np.arange(1, n_el + 1)]


def clamped_modes(K, M, m, node=0):
    """First m fixed-interface normal modes (6n, m), clamped at ``node``, mass-normalised."""
    n = K.shape[0]
    if m == 0:
        return np.zeros((n, 0))
    keep = np.setdiff1d(np.arange(n), 6 * node + np.arange(6))
    _, v = sla.eigh(K[keep][:, keep].toarray(), M[keep][:, keep].toarray(),
                     subset_by_index=[0, m - 1])
    phi = np.zeros((n, m))
    phi[keep] = v
    return phi


def body(name, parent, K, M, coords, modes, *, joint=(0.0, 0.0, 0.0), parent_rows=None,
         orientation=None, axes=("locked",) * 3, damping=None, seq="xyz"):
    return BodyData(name, parent, np.asarray(joint, float), parent_rows,
                    np.eye(3) if orientation is None else orientation, axes, M, K, coords,
                    modes, damping, seq)


def platform_and_panel(m_root=3, m_panel=2, panel_axes=("free", "locked", "locked"),
                       orientation=None, root_axes=("free",) * 3, attach_node=4,
                       soft=1.0):
    """Free-floating L-shaped beam platform with a cantilever panel at ``attach_node``.

    ``soft`` scales both stiffness matrices (frequencies by √soft)."""
    pc = np.array([[0, 0, 0], [0.5, 0, 0], [1.0, 0, 0], [1.0, 0.5, 0], [1.0, 1.0, 0.0],
                   [1.0, 1.0, 0.5]])
    pe = np.c_[np.arange(5), np.arange(1, 6)]
    kp, mp, xp = frame(pc, pe, e=2e9, a=4e-3, iy=8e-7, iz=5e-7)
    phip = clamped_modes(kp, mp, m_root)
    xc, ce = line(1.5, 3, (0.0, 0.0, 1.0))
    kc, mc, xc = frame(xc, ce)
    phic = clamped_modes(kc, mc, m_panel)
    rows = phip[6 * attach_node:6 * attach_node + 6]
    root = body("platform", None, soft * kp, mp, xp, phip, axes=root_axes)
    panel = body("panel", 0, soft * kc, mc, xc, phic, joint=xp[attach_node], parent_rows=rows,
                 orientation=orientation, axes=panel_axes)
    return [root, panel]


def _blockdiag_rot(c: np.ndarray, n: int) -> sp.csr_matrix:
    return sp.block_diag([c] * (2 * n), format="csr")


def numpy_mass_matrix(bodies: list[BodyData], alpha: float) -> np.ndarray:
    """Φ_totalᵀ M Φ_total of platform + panel at η = 0, root at rest pose, panel turned α.

    Independent of the invariants and of CasADi: every column of Φ_total is the nodal
    motion (body-frame components) produced by a unit rate of one coordinate, in the order
    [root rigid (6), η_root (m0), panel's joint angle, η_panel (m1)].
    """
    root, panel = bodies
    m0, m1 = root.n_modes, panel.n_modes
    nq = 7 + m0 + m1
    eta0, rot, eta1 = slice(6, 6 + m0), 6 + m0, slice(7 + m0, nq)
    t0 = np.zeros((root.coords.shape[0] * 6, nq))
    t0[:, 0:6] = rigid_body_modes(root.coords)
    t0[:, eta0] = root.modes
    c = panel.orientation @ elementary("x", alpha)
    cx = panel.coords @ c.T                                   # C x_k (parent frame)
    t1 = np.zeros((panel.coords.shape[0] * 6, nq))
    t1[:, 0:6] = rigid_body_modes(panel.joint_position + cx)
    t1[:, rot] = rigid_body_modes(cx) @ np.r_[0.0, 0.0, 0.0, c[:, 0]]
    t1[:, eta0] = rigid_body_modes(cx) @ panel.parent_node_modes
    n1 = panel.coords.shape[0]
    t1[:, eta1] = _blockdiag_rot(c, n1) @ panel.modes
    t1 = _blockdiag_rot(c.T, n1) @ t1                         # to panel-frame components
    return t0.T @ (root.mass_matrix @ t0) + t1.T @ (panel.mass_matrix @ t1)


@pytest.fixture(scope="session")
def fe():
    return SimpleNamespace(frame=frame, line=line, clamped_modes=clamped_modes, body=body,
                           platform_and_panel=platform_and_panel,
                           numpy_mass_matrix=numpy_mass_matrix)
