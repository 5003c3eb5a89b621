"""Every bundled structure file in ``models/`` is checked and eigen-solved through the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cmsgen.cli.main import main

from structures import MODELS

FILES = sorted(MODELS.rglob("*.toml"))


def test_there_are_bundled_models():
    assert len(FILES) >= 4


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_check_then_fe_eig(capsys, path):
    assert main(["check", str(path), "--json", "--strict"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["ok"] is True and summary["dof"]["fe"] > 0
    assert main(["fe-eig", str(path), "--modes", "12", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    hz = np.array(data["fe_hz"])
    assert hz.size == 12 and np.all(np.diff(hz) >= 0) and data["sturm"]["ok"]
    free = not summary["clamped"]
    n_free_axes = sum(len(i.get("free_axes", [])) for i in summary["instances"])
    expected_rigid = (6 if free else 0) + n_free_axes
    assert int(np.sum(hz < 1e-3)) == expected_rigid
