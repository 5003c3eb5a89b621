"""Fixtures of the importer tests: a small 3-D beam frame and its files."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.io import write_matrix_market, write_nodes
from cmsgen.fe.material import Material
from cmsgen.fe.model import FEModel
from cmsgen.fe.section import circular_tube


def box_frame(stations: int = 4) -> FEModel:
    """A square-section space frame: 4 longerons, rings and diagonals (4 × stations nodes)."""
    corners = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    x = np.repeat(np.linspace(0.0, 3.0, stations), 4)
    xyz = np.column_stack([x, np.tile(corners, (stations, 1))])
    k = np.arange(4 * stations).reshape(stations, 4)
    longerons = np.column_stack([k[:-1].ravel(), k[1:].ravel()])
    rings = np.column_stack([k.ravel(), np.roll(k, -1, axis=1).ravel()])
    diagonals = np.column_stack([k[:-1].ravel(), np.roll(k[1:], -1, axis=1).ravel()])
    elements = np.vstack([longerons, rings, diagonals])
    ids = 100 + 7 * np.arange(4 * stations)          # non-contiguous user ids
    return assemble_frame(xyz, ids, elements, Material(E=7e10, rho=2700.0),
                          circular_tube(0.05, 0.002), source="box")


@pytest.fixture(scope="module")
def frame() -> FEModel:
    """The 16-node (96-DOF) box frame."""
    return box_frame()


@pytest.fixture
def frame_files(tmp_path: Path, frame: FEModel) -> Path:
    """K.mtx, M.mtx (symmetric storage) and nodes.csv of the frame in ``tmp_path``."""
    write_matrix_market(tmp_path / "K.mtx", frame.stiffness)
    write_matrix_market(tmp_path / "M.mtx", frame.mass)
    write_nodes(tmp_path / "nodes.csv", frame.node_ids, frame.coords)
    return tmp_path
