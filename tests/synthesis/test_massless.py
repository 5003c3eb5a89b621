"""Massless directions of model D (:mod:`cmsgen.synthesis.massless`): named, refused by the
exports that integrate q̈ = M⁻¹ (…), condensed by the eigen-solutions of every method."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from cmsgen import api
from cmsgen.cli.main import main
from cmsgen.errors import ModelError, NumericalWarning
from cmsgen.synthesis.massless import massless_directions
from fe.test_condense import lumped_structure


@pytest.mark.parametrize(("mass", "expect"), [
    (np.eye(3), []),
    (np.diag([1.0, 0.0, 2.0]), ["b"]),
    (np.array([[0.5, 0.5, 0.0], [0.5, 0.5, 0.0], [0.0, 0.0, 1.0]]), ["a − b"]),
    # coordinates of different units (q_a = 1e3 q_b carries no mass): shares by mass, equal
    (np.array([[1.0, -1e3, 0.0], [-1e3, 1e6, 0.0], [0.0, 0.0, 1.0]]), ["a + b"]),
    (np.diag([0.0, 0.0, 1.0]), ["a", "b"]),
], ids=["regular", "row", "combination", "scaled-combination", "two-rows"])
def test_massless_directions_are_named(mass: np.ndarray, expect: list[str]) -> None:
    assert massless_directions(mass, ["a", "b", "c"]) == expect


@pytest.fixture(scope="module")
def lumped(tmp_path_factory) -> Path:
    return lumped_structure(tmp_path_factory.mktemp("lumped"), "constraint", "fixed")


@pytest.mark.parametrize("argv", [
    ("ss", "-o", "out.npz", "--input", "arm1:21:uz", "--output", "arm2:21:uy"),
    ("ss", "-o", "out.npz", "--input", "arm1:21:uz", "--output", "arm2:21:uy", "--form",
     "modal"),
    ("codegen", "-o", "out"),
    ("fmu", "-o", "out.fmu"),
], ids=["ss", "ss-modal", "codegen", "fmu"])
def test_exports_refuse_massless_directions(lumped: Path, argv, capsys, monkeypatch) -> None:
    # they failed with exit 1, "SolverError: … The leading minor of order 41 of B is not
    # positive definite" (LAPACK's words), or "a diagonal entry <= 0"
    monkeypatch.chdir(lumped.parent)
    assert main([argv[0], str(lumped), *argv[1:]]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"cmsgen: error: {lumped}: ")
    # the twist of the hub's joint constraint mode and its combination with a rigid rotation
    assert "2 direction(s) of its coordinates carry no mass: hub:eta40; hub:eta35 + hub:phi1" \
        in err[0]
    assert not (lumped.parent / argv[2]).exists()


def test_method_i_condenses_massless_directions(lumped: Path) -> None:
    # "linearised eigenproblem: the mass matrix has a diagonal entry <= 0", exit 1; at rest
    # method I is model D (III), here with its 2 massless directions condensed, and no
    # ill-conditioning warning for them (cond inf: condensed, not inverted)
    ref = api.eig(lumped, 30)
    with warnings.catch_warnings():
        warnings.simplefilter("error", NumericalWarning)
        rep = api.eig(lumped, 30, method="I")
    np.testing.assert_allclose(rep.cms_hz, ref.cms_hz, rtol=1e-9, atol=1e-9)
    assert np.count_nonzero(ref.cms_hz == 0.0) == 6


def test_method_ii_says_why_it_cannot(lumped: Path) -> None:
    with pytest.raises(ModelError, match="hub: the lumped mass has no inertia about an axis"):
        api.eig(lumped, 30, method="II")
