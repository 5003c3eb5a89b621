"""The up-front mode-count check (:func:`cmsgen.synthesis.modesets.check_mode_counts`) on the
model of the eigenproblem, and the late refusals of a reduction named by file, key and
instance (:func:`cmsgen.synthesis.reductions.located`).

The component: a 2-element beam (3 nodes, 18 DOFs) imported with a lumped translational mass
(its rotations massless), clamped at node 1, with a payload of mass and inertia at node 2
appended in the synthesis only (``in_modes = false``). Oracle, by counting: the fixed-set
eigenproblem has the 12 DOFs of nodes 2 and 3, of which the 6 rotations are massless
(condensed statically, no mode): at most 6 normal modes. The payload's inertia gives the 3
rotations of node 2 mass in the synthesis model (9 DOFs with mass), not in the eigenproblem.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.api import check, eig
from cmsgen.errors import InputError
from cmsgen.fe.generators import build_generated
from cmsgen.fe.io import write_matrix_market, write_nodes
from cmsgen.model.loader import load_structure
from cmsgen.synthesis import stream
from cmsgen.synthesis.reduced import synthesise

CAPACITY = 6

TOML = """\
name = "lumped"
root = "frame"

[component.frame]
fe = {{ stiffness = "K.mtx", mass = "M.mtx", nodes = "n.csv" }}
modes = {{ set = "fixed", normal = {normal} }}

[boundary]
clamped = [1]

[[payload]]
instance = "frame"
node = 2
mass = 1.0
inertia = [1.0, 2.0, 3.0]
in_modes = false
"""


def _lumped(folder: Path, normal: int) -> Path:
    fe = build_generated({"generator": "beam", "length": 1.0, "elements": 2,
                          "material": {"E": 7e10, "rho": 2700.0},
                          "section": {"type": "circular_tube", "outer_diameter": 0.05,
                                      "thickness": 0.002}}, "fe")
    translational = np.tile([1.0, 1.0, 1.0, 0.0, 0.0, 0.0], fe.n_nodes)
    lumped = np.asarray(fe.mass.sum(axis=1)).ravel() * translational
    write_matrix_market(folder / "K.mtx", fe.stiffness)
    write_matrix_market(folder / "M.mtx", sp.diags(lumped).tocsr())
    write_nodes(folder / "n.csv", fe.node_ids, fe.coords)
    (folder / "s.toml").write_text(TOML.format(normal=normal))
    return folder / "s.toml"


#: The three places the check runs: ``cmsgen check``, the synthesis (component by component,
#: :mod:`cmsgen.synthesis.stream`) and the symbolic model (all sets at once,
#: :func:`~cmsgen.synthesis.modesets.instance_mode_sets`).
RUNS = {"check": check, "synthesis": lambda p: synthesise(load_structure(p)),
        "symbolic": lambda p: eig(p, 4, method="II")}


@pytest.mark.parametrize("run", list(RUNS), ids=list(RUNS))
def test_the_capacity_is_that_of_the_eigenproblem(tmp_path, run):
    RUNS[run](_lumped(tmp_path, CAPACITY))                # every mode it has: accepted
    with pytest.raises(InputError) as err:
        RUNS[run](_lumped(tmp_path, CAPACITY + 1))
    assert str(err.value).startswith(f"{tmp_path / 's.toml'}: component.frame.modes.normal: "
                                     f"{CAPACITY + 1} normal modes asked")
    assert f"has at most {CAPACITY} " in str(err.value)


def test_a_late_refusal_names_the_file_key_and_instance(tmp_path, monkeypatch):
    """Past the up-front check (switched off here), the reduction's own refusal is located."""
    monkeypatch.setattr(stream, "check_mode_count", lambda *a, **k: None)
    with pytest.raises(InputError) as err:
        synthesise(load_structure(_lumped(tmp_path, CAPACITY + 1)))
    assert err.value.file == str(tmp_path / "s.toml")
    assert err.value.key == "component.frame.modes.normal"
    assert err.value.message.startswith("instance 'frame': ")
    assert f"{CAPACITY + 1} normal modes asked of an eigenproblem with {CAPACITY}" in str(
        err.value)
