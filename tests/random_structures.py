"""Shared pieces of the property tests that draw random structures (tests/synthesis/
test_random_trees.py, test_random_spider_trees.py): the Euler sequences, which mode sets are
complete with every normal mode kept, and the oracle — every mode kept is the global FE model.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from cmsgen import api
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.model.loader import load_structure

SEQUENCES = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz")
SETS = ("free", "fixed", "loaded", "redundant", "constraint")
#: relative agreement of the flexible frequencies: round-off of two eigen-solutions of
#: pencils with λ_max/λ_1 up to ~1e8 (short stiff beams), far below any modelling error
TOL = 1e-7
#: below this a frequency is a rigid-body or mechanism mode (the first flexible modes of the
#: structures drawn are above 1 Hz)
ZERO_HZ = 1e-3


def complete_sets(locked: list[int], clamped_root: bool, nodes_left: bool) -> list[str]:
    """The mode sets complete with ``normal = "all"`` for an instance whose interfaces, each a
    node of its own, hold 3 translations and ``locked[k]`` rotations (the clamp: 3):
    ``free`` and ``loaded`` always; ``constraint`` where an interface holds every rotation or
    a node is left for the imaginary constraints a mechanism needs; ``redundant`` where the
    held DOFs are statically indeterminate for certain — two interfaces or more, one with
    every rotation held (below that it is not defined, Table II-3); ``fixed`` where rigid-body
    motion spans the held DOFs — one interface, on an instance that is not a clamped root
    (elsewhere the set lacks the interfaces' static modes, the thesis's point about it, Table
    VII-27: a smaller model, not an error)."""
    ok = {"redundant": len(locked) >= 2 and 3 in locked,
          "fixed": len(locked) == 1 and not clamped_root,
          "constraint": 3 in locked or nodes_left}
    return [m for m in SETS if ok.get(m, True)]


def assert_every_mode_kept_is_fe(text: str, zero: int) -> None:
    """``eig`` with every mode = ``fe-eig`` of the structure file ``text`` to :data:`TOL` on
    the flexible modes, with ``zero`` zero-frequency modes on both sides."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "structure.toml"
        path.write_text(text)
        n = assemble_global(load_structure(path)).n_dof
        rep = api.eig(path, n, compare_fe=True)
    cms, fe = np.asarray(rep.cms_hz), np.asarray(rep.fe_hz)
    assert cms.size == fe.size == n, text
    assert int(np.sum(fe < ZERO_HZ)) == int(np.sum(cms < ZERO_HZ)) == zero, text
    flex = fe >= ZERO_HZ
    assert np.max(np.abs(cms[flex] - fe[flex]) / fe[flex]) < TOL, text
