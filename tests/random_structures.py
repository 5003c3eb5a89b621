"""Shared pieces of the property tests that draw random structures (tests/synthesis/
test_random_trees.py, test_random_spider_trees.py): the Euler sequences, which mode sets are
complete with every normal mode kept, and the oracle — every mode kept is the global FE model.
"""

from __future__ import annotations

import dataclasses
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from hypothesis import strategies as st

from cmsgen import api
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.model.loader import load_structure

#: the material and tube section of the structures drawn
LIB = """[material.al]
E = 7.0e10
rho = 2700.0
nu = 0.3
[section.tube]
type = "circular_tube"
outer_diameter = 0.04
thickness = 0.003
"""
SEQUENCES = ("xyz", "xzy", "yxz", "yzx", "zxy", "zyx", "xyx", "xzx", "yxy", "yzy", "zxz", "zyz")
SETS = ("free", "fixed", "loaded", "redundant", "constraint")
#: relative agreement of the flexible frequencies: round-off of two eigen-solutions of
#: pencils with λ_max/λ_1 up to ~1e8 (short stiff beams), far below any modelling error
TOL = 1e-7
#: below this a frequency is a rigid-body or mechanism mode (the first flexible modes of the
#: structures drawn are above 1 Hz)
ZERO_HZ = 1e-3


@dataclass(frozen=True)
class Attach:
    """One ``[[attach]]`` of a drawn structure (its component is named as the instance)."""

    name: str
    parent: str
    parent_node: int | str          # a node id, or a spider table as TOML text
    node: int
    sequence: str
    angles: tuple[float, ...]
    axes: tuple[str, ...]

    def toml(self) -> str:
        """The ``[[attach]]`` table."""
        return (f'[[attach]]\nname = "{self.name}"\ncomponent = "{self.name}"\n'
                f'parent = "{self.parent}"\nparent_node = {self.parent_node}\n'
                f"node = {self.node}\norientation = {{ sequence = \"{self.sequence}\", "
                f"angles = [{', '.join(repr(a) for a in self.angles)}] }}\n"
                "free_axes = [" + ", ".join(f'"{a}"' for a in self.axes) + "]\n")


@dataclass(frozen=True)
class Drawn:
    """A drawn structure: ``head`` (everything but the attachments), its ``attach`` tables,
    the ``elements`` of each instance's beam (by instance) and its ``zero`` zero-frequency
    modes."""

    head: str
    attach: tuple[Attach, ...]
    zero: int
    elements: dict[str, int] = dataclasses.field(default_factory=dict)

    @property
    def text(self) -> str:
        """The structure file."""
        return self.head + "".join(a.toml() for a in self.attach)

    def with_attach(self, k: int, attach: Attach) -> Drawn:
        """The structure with attachment ``k`` replaced."""
        return dataclasses.replace(self, attach=(*self.attach[:k], attach,
                                                 *self.attach[k + 1:]))


def draw_joint(draw) -> tuple[str, tuple[int, ...]]:
    """An orientation: one of the 12 Euler sequences and three angles (degrees)."""
    return draw(st.sampled_from(SEQUENCES)), tuple(draw(st.integers(-180, 180))
                                                   for _ in range(3))


def draw_axes(draw) -> tuple[str, ...]:
    """A joint's free axes: any subset of x, y, z, in any order."""
    return tuple(draw(st.lists(st.sampled_from("xyz"), unique=True, max_size=3)))


@contextmanager
def structure_files(*texts: str) -> Iterator[list[Path]]:
    """The structure files ``texts``, written into a temporary folder for the block."""
    with tempfile.TemporaryDirectory() as tmp:
        paths = [Path(tmp) / f"structure{k}.toml" for k in range(len(texts))]
        for path, text in zip(paths, texts, strict=True):
            path.write_text(text)
        yield paths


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


def assert_every_mode_kept_is_fe(drawn: Drawn) -> None:
    """``eig`` with every mode = ``fe-eig`` of the structure drawn to :data:`TOL` on the
    flexible modes, with ``drawn.zero`` zero-frequency modes on both sides."""
    text, zero = drawn.text, drawn.zero
    with structure_files(text) as (path,):
        n = assemble_global(load_structure(path)).n_dof
        rep = api.eig(path, n, compare_fe=True)
    cms, fe = np.asarray(rep.cms_hz), np.asarray(rep.fe_hz)
    assert cms.size == fe.size == n, text
    assert int(np.sum(fe < ZERO_HZ)) == int(np.sum(cms < ZERO_HZ)) == zero, text
    flex = fe >= ZERO_HZ
    assert np.max(np.abs(cms[flex] - fe[flex]) / fe[flex]) < TOL, text
