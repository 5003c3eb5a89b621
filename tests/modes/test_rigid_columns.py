"""The rigid-body columns of a mode set (:mod:`cmsgen.modes.rigid_columns`): a child keeps the
rotations about its joint's free axes, about the joint node; a root the rigid motions its DOFs
and stiffness leave free."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.fe.hexa import solid_block
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.geometry.rotations import dcm
from cmsgen.modes.dofsets import build_dof_sets
from cmsgen.modes.interface import Interface
from cmsgen.modes.rigid_columns import null_basis, rigid_columns, shift_origin, strain_free


def _block():
    return solid_block((2.0, 1.0, 1.0), (2, 1, 1), 1e6, 0.3, 1.0)


def _columns(fe, interfaces):
    dof, _ = build_dof_sets(fe, interfaces, [])
    phi = dof.transform.T @ rigid_body_modes(fe.coords)
    phi[fe.absent] = 0.0
    return dof.transform @ rigid_columns(fe, interfaces, phi, dof)


@pytest.mark.parametrize("locked", [(False, False, False), (True, False, False),
                                    (True, True, False), (True, True, True)],
                         ids=["spherical", "universal", "revolute", "clamped"])
def test_child_keeps_rotations_about_its_free_axes_at_the_joint(make_ladder, locked):
    fe = make_ladder()
    node = 4
    frame = dcm("zyx", (20.0, -35.0, 50.0))                 # a turned joint frame
    cols = _columns(fe, [Interface(node, frame, locked, inboard=True)])
    free = np.flatnonzero(~np.asarray(locked))
    assert cols.shape[1] == free.size
    # the joint node does not translate, and the span is that of the free rotations about it
    assert np.abs(cols[fe.node_dofs(node)[:3]]).max(initial=0.0) < 1e-12
    about = rigid_body_modes(fe.coords) @ shift_origin(fe.coords[fe.node_index(node)])
    ref = about[:, 3:] @ frame[:, free]
    if free.size == 0:
        return
    residual = ref - cols @ np.linalg.lstsq(cols, ref, rcond=None)[0]
    assert np.abs(residual).max() < 1e-10 * np.abs(ref).max()


def test_root_keeps_six_and_a_grounded_root_fewer():
    fe = _block()
    assert _columns(fe, []).shape[1] == 6
    k = rigid_body_modes(fe.coords)[:, :1]            # a spring on the x translation only
    grounded = sp.csr_matrix(k @ k.T)
    assert strain_free(grounded, rigid_body_modes(fe.coords)).shape[1] == 5


def test_null_basis_is_orthonormal_and_annihilated():
    rows = np.random.default_rng(3).standard_normal((2, 5))
    n = null_basis(rows)
    assert n.shape == (5, 3)
    np.testing.assert_allclose(n.T @ n, np.eye(3), atol=1e-12)
    assert np.abs(rows @ n).max() < 1e-12
