"""``mode_sets`` (``--set``) taken by every API function that synthesises, as by ``eig``."""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen import api
from cmsgen.model.loader import load_structure
from cmsgen.model.overrides import with_mode_sets

from structures import two_beam_toml

SETS = {"b": "free:2"}
IO = ["b1:5:uz"]

# (id, call(structure or file, **kw), its result as an array)
CALLS = [
    ("frf", lambda s, **kw: api.frf(s, IO, IO, 1.0, 2.0, 3, **kw).values),
    ("state_space", lambda s, **kw: api.state_space(s, IO, IO, **kw).system.A),
    ("sweep", lambda s, **kw: api.sweep(s, "b1", "x", [0.0, 30.0], 4, **kw).cms_hz),
    ("eig", lambda s, **kw: api.eig(s, 6, **kw).cms_hz),
]


@pytest.mark.parametrize("call", [c for _, c in CALLS], ids=[i for i, _ in CALLS])
def test_mode_sets_equal_the_overridden_structure(tmp_path, call):
    f = tmp_path / "s.toml"
    f.write_text(two_beam_toml(free_axes='["x"]'))
    given = call(f, mode_sets=SETS)
    assert np.array_equal(given, call(with_mode_sets(load_structure(f), SETS)))
    assert given.shape != call(f).shape or not np.array_equal(given, call(f))
