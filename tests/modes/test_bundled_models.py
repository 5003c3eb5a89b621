"""Every mode set on every instance of every bundled model, and on imported matrices."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from cmsgen.assembly.placement import place_instances
from cmsgen.errors import ModeSetError, NumericalWarning
from cmsgen.model.component_def import MODE_SETS
from cmsgen.model.components import build_components, instance_fe
from cmsgen.model.loader import load_structure
from cmsgen.modes import compute_mode_set
from cmsgen.synthesis.modesets import instance_interfaces

from structures import MODELS

CASES = [(path, inst) for path in sorted(MODELS.rglob("*.toml"))
         for inst in load_structure(path).instances]


@pytest.mark.parametrize(("path", "instance"), CASES,
                         ids=[f"{p.stem}-{i}" for p, i in CASES])
@pytest.mark.parametrize("mode_set", MODE_SETS)
def test_mode_set_on_bundled_instance(path, instance, mode_set):
    s = load_structure(path)
    fes = build_components(s)
    models = {i: instance_fe(s, fes, i) for i in s.instances}
    joints, boundary = instance_interfaces(s, models, place_instances(s, fes), instance)
    fe = models[instance]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", NumericalWarning)
            ms = compute_mode_set(fe, joints, boundary, mode_set, 6)
    except ModeSetError as exc:
        # only the redundant set may be refused, and only for (under)determinate components
        assert mode_set == "redundant" and "determinate" in str(exc)
        return
    phi = ms.vectors
    assert phi.shape[0] == fe.n_dof and np.all(np.isfinite(phi))
    assert np.linalg.matrix_rank(phi, tol=1e-9 * np.abs(phi).max()) == phi.shape[1]
    normal = [k == "normal" for k in ms.kinds]
    assert sum(normal) == 6
    kn = phi[:, normal].T @ (fe.stiffness @ phi[:, normal])
    lam = (2 * np.pi * np.asarray(ms.frequencies_hz)) ** 2
    np.testing.assert_allclose(np.diag(kn), lam, rtol=1e-8, atol=1e-8 * lam.max())


def test_free_modes_of_imported_ansys_matrices():
    """The ANSYS example (grounded: its constrained DOFs are absent) reduced by cmsgen equals
    a direct shift-invert solve of the same active matrices."""
    pytest.importorskip("ansys.mapdl.reader")
    from ansys.mapdl.reader import examples

    from cmsgen.fe.io import load_imported

    fe = load_imported({"format": "ansys", "file": examples.fullfile,
                        "result": examples.rstfile}, MODELS, "component.x.fe")
    ms = compute_mode_set(fe, [], [], "free", 8)
    a = fe.active_dofs
    k, m = fe.stiffness[a][:, a].tocsc(), fe.mass[a][:, a].tocsc()
    lam = np.sort(spla.eigsh(k, k=8, M=m, sigma=0.0, which="LM")[0])
    np.testing.assert_allclose((2 * np.pi * np.asarray(ms.frequencies_hz)) ** 2, lam,
                               rtol=1e-9)
    assert ms.n_rigid == 0 or ms.n_rigid == 6
    kn = ms.vectors[a][:, -8:]
    assert sla.norm(kn.T @ (m @ kn) - np.eye(8)) < 1e-8
