"""Fixtures for the mode-set tests: small aluminium beam frames (cmsgen.fe.frame)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from cmsgen.fe.frame import assemble_frame
from cmsgen.fe.material import Material
from cmsgen.fe.model import FEModel
from cmsgen.fe.section import circular_tube

ALU = Material(E=7.0e10, rho=2700.0)
TUBE = circular_tube(0.05, 0.004)


def frame(coords: np.ndarray, elements: list[list[int]], ids: np.ndarray | None = None,
          reference: np.ndarray | None = None) -> FEModel:
    """Beam frame with node ids 1..n (or ``ids``) from node coordinates and index pairs."""
    xyz = np.asarray(coords, dtype=float)
    nid = np.arange(1, xyz.shape[0] + 1) if ids is None else np.asarray(ids)
    return assemble_frame(xyz, nid, np.asarray(elements), ALU, TUBE, reference=reference)


def ladder(n: int = 6, length: float = 2.0, width: float = 0.5) -> FEModel:
    """Two rails along x (nodes 1..n at y=0, n+1..2n at y=width) with rungs and a mast.

    Node 2n+1 sits above node 1 (z = width) so the frame is three-dimensional.
    """
    x = np.linspace(0.0, length, n)
    rail = np.c_[x, np.zeros(n), np.zeros(n)]
    coords = np.vstack([rail, rail + np.array([0.0, width, 0.0]), [[0.0, 0.0, width]]])
    el = ([[i, i + 1] for i in range(n - 1)] + [[n + i, n + i + 1] for i in range(n - 1)]
          + [[i, n + i] for i in range(n)] + [[0, 2 * n], [n, 2 * n]])
    return frame(coords, el, reference=np.array([0.3, 0.2, 1.0]))


@pytest.fixture(scope="session")
def make_ladder() -> Callable[..., FEModel]:
    return ladder


@pytest.fixture(scope="session")
def make_frame() -> Callable[..., FEModel]:
    return frame
