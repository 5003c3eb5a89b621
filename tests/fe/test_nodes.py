"""The node table the synthesis keeps: the node look-ups of the FE model, and no matrices."""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen.fe.hexa import solid_block
from cmsgen.fe.nodes import node_table

MODELS = {"solid": solid_block((1.0, 2.0, 0.5), (2, 3, 1), 1e6, 0.3, 1.0, first_node=11)}


@pytest.mark.parametrize("fe", list(MODELS.values()), ids=list(MODELS))
def test_lookups_are_the_fe_models(fe) -> None:
    t = node_table(fe)
    assert (t.n_nodes, t.n_dof) == (fe.n_nodes, fe.n_dof)
    for node in fe.node_ids.tolist():
        assert t.has_node(node) and t.node_index(node) == fe.node_index(node)
        np.testing.assert_array_equal(t.node_dofs(node), fe.node_dofs(node))
        for dof in ("ux", "rz", 2):
            assert t.dof_index(node, dof) == fe.dof_index(node, dof)
    np.testing.assert_array_equal(t.absent, fe.absent)
    assert not t.has_node(int(fe.node_ids.max()) + 1)
    with pytest.raises(KeyError, match="not in"):
        t.node_index(10**6)


def test_holds_no_matrix() -> None:
    t = node_table(MODELS["solid"])
    for name in ("stiffness", "mass"):
        with pytest.raises(AttributeError):
            getattr(t, name)
