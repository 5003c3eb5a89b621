"""The rigid-body columns of model D (:mod:`cmsgen.synthesis.rigid_motion`): strain-free,
M-orthogonal, and as many as the coordinates say, for free, hinged and grounded roots."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen.analysis.zero_modes import classify_modes
from cmsgen.errors import IndefiniteError
from cmsgen.model.loader import load_structure
from cmsgen.synthesis.reduced import synthesise
from cmsgen.synthesis.rigid_motion import rigid_columns

from structures import MODELS

PANELS = MODELS / "platform_with_panels.toml"
NOMINAL = 'orientation = { sequence = "zyx", angles = [-90, 0, 0] }'


def _variant(tmp_path, kind: str):
    text = PANELS.read_text()
    if kind == "hinged":
        text = text.replace(NOMINAL, NOMINAL + '\nfree_axes = ["z"]', 1)
    elif kind == "clamped":
        text = text.replace('root = "platform"', 'root = "platform"\n\n[boundary]\nclamped = [1]')
    p = tmp_path / f"{kind}.toml"
    p.write_text(text)
    return synthesise(load_structure(p))


@pytest.mark.parametrize(("kind", "n_rigid", "first"),
                         [("free", 6, "rigid:tx"), ("hinged", 7, "rigid:tx"),
                          ("clamped", 0, None)], ids=["free", "hinged", "clamped"])
def test_rigid_columns_span_the_zero_frequency_modes(tmp_path, kind, n_rigid, first):
    model = _variant(tmp_path, kind) if kind != "free" else synthesise(load_structure(PANELS))
    r, names = rigid_columns(model)
    assert r.shape == (model.n_dof, n_rigid) and len(names) == n_rigid
    assert (names[0] if names else None) == first
    k, m = model.stiffness, model.mass
    if n_rigid:
        # strain-free against K, and M-orthogonal between the root's six and the joints
        assert np.abs(k @ r).max() <= 1e-8 * np.abs(k).max() * np.abs(r).max()
        if n_rigid > 6:
            assert np.abs(r[:, :6].T @ m @ r[:, 6:]).max() <= 1e-9 * np.abs(m).max()
    # oracle: the eigen-solution's own count of zero-frequency modes (as eig classifies them)
    lam, vec = sla.eigh(k, m)
    assert int(np.sum(classify_modes(lam, vec, k, m).hz == 0.0)) == n_rigid


def test_classify_modes_hands_the_lowest_vector_of_an_indefinite_pencil():
    k = np.diag([-4.0, 1.0, 9.0])
    lam, vec = np.linalg.eigh(k)
    with pytest.raises(IndefiniteError) as info:
        classify_modes(lam, vec, k, np.eye(3))
    np.testing.assert_array_equal(np.abs(info.value.vector), [1.0, 0.0, 0.0])
