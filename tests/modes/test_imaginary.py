"""Imaginary constraints of the constraint set (section II-3-2) and the component that has no
node left for them: a one-element strut between two joints."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cmsgen import api
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.errors import InputError
from cmsgen.model.loader import load_structure

from structures import strut_toml


@pytest.mark.parametrize(("clamped", "inner", "outer", "zero"), [
    (True, "[]", "[]", 0),
    (False, "[]", "[]", 6),
    (True, '["z"]', "[]", 1),
    (False, '["y"]', '["x"]', 8),
], ids=["clamped-locked", "free-locked", "clamped-one-free-axis", "free-two-free-axes"])
def test_a_strut_of_interface_nodes_only_takes_the_constraint_set(
        tmp_path: Path, clamped: bool, inner: str, outer: str, zero: int) -> None:
    """Both nodes of the link are joints, so no node is left for imaginary constraints; the
    joints hold its six rigid-body motions (one of them every rotation), so the constraint
    set is formed without them. It was refused: 'no node left for imaginary constraints'.
    With every mode kept the synthesis is the global FE model."""
    path = tmp_path / "strut.toml"
    path.write_text(strut_toml(clamped=clamped, link_axes=inner, arm_axes=outer))
    n = assemble_global(load_structure(path)).n_dof
    with pytest.warns(UserWarning, match="removed from the constraint set"):
        rep = api.eig(path, n, compare_fe=True)
    cms, fe = np.asarray(rep.cms_hz), np.asarray(rep.fe_hz)
    assert cms.size == fe.size == n
    assert int(np.sum(fe < 1e-3)) == int(np.sum(cms < 1e-3)) == zero
    flex = fe >= 1e-3
    assert np.max(np.abs(cms[flex] - fe[flex]) / fe[flex]) < 1e-7


def test_a_strut_that_its_joints_leave_a_mechanism_is_refused(tmp_path: Path) -> None:
    """Both joints free about the strut's own axis x: the joints leave its spin free and no
    node is left to hold it, so the constraint set cannot be formed (K_ii singular); the
    message says why and what to do."""
    path = tmp_path / "strut.toml"
    path.write_text(strut_toml(clamped=True, link_axes='["x"]', arm_axes='["x"]',
                               arm_turned=False))
    with pytest.raises(InputError, match=r"component\.link\.modes: .*statically "
                                         r"underdeterminate.*imaginary constraints"):
        api.eig(path, 10)


@pytest.mark.parametrize(("outer", "orientation"), [
    ('["x"]', False),      # both joints free about the link's axis x
    ('["y"]', True),       # the tip turned 90° about z: its y is the link's axis
], ids=["x-x", "x-turned-y"])
def test_the_strut_mechanism_advice_can_be_followed(tmp_path: Path, outer: str,
                                                   orientation: bool) -> None:
    """Every node of the link is a joint: the advice was 'use imaginary constraints', which
    the link cannot take (imaginary nodes on its joints are refused, 'overlap boundary or
    interface nodes'). It names what can be done: a node between the joints (two elements:
    eig = fe-eig to 2e-11, 2 zero modes each) or one axis locked."""
    path = tmp_path / "strut.toml"
    path.write_text(strut_toml(clamped=True, link_axes='["x"]', arm_axes=outer,
                               arm_turned=orientation))
    with pytest.raises(InputError, match=r"statically underdeterminate.*every node is a joint"
                                         r".*a node between its joints"):
        api.eig(path, 10)
