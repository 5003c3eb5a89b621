"""A mechanism in the file: the computing commands say so, as ``cmsgen check`` does.

A hub whose beam section is 1e-20 m⁴ (a numerical mechanism): the global and the low-order
solves run and name their surplus zero-frequency modes in a warning; a global solve that
fails on it is reported as the input's fault check finds (exit 2), not as cmsgen's (exit 1)."""

from __future__ import annotations

from pathlib import Path

import pytest

from cli.test_bad_input import hub_fe
from cmsgen.cli.main import main

TINY = '{ type = "general", A = 1e-3, Iy = 1e-20, Iz = 1e-20, J = 1e-20 }'


@pytest.fixture
def mechanism(tmp_path: Path, monkeypatch) -> Path:
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "s.toml"
    path.write_text(hub_fe(section=TINY)["s.toml"])
    return path


def test_the_global_solve_names_the_surplus_zero_frequency_modes(mechanism, capsys):
    # the dense solve takes pairs past the cluster of zeros (it stopped there, 'no spectral
    # gap', before): the spectrum, and the mechanism in a warning, as eig does
    assert main(["fe-eig", str(mechanism), "--modes", "4", "--json"]) == 0
    captured = capsys.readouterr()
    assert "global FE model: 4 zero-frequency modes, the supports and free joint axes " \
        "allow 1: a mechanism" in captured.err


def test_a_failed_global_solve_reports_what_check_finds(mechanism, capsys, monkeypatch):
    from cmsgen.errors import SolverError

    def fail(*args, **kwargs):
        raise SolverError("no spectral gap found after the requested modes")

    monkeypatch.setattr("cmsgen.api.fe.condensed_eigensolve", fail)
    assert main(["fe-eig", str(mechanism), "--modes", "4"]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err.startswith(f"cmsgen: error: {mechanism}: component 'hub': ")
    assert "zero-energy modes" in err and "found when the solve failed" in err
    assert "Traceback" not in err


def test_surplus_zero_frequency_modes_are_named_in_a_warning(mechanism, capsys):
    assert main(["eig", str(mechanism), "--modes", "4"]) == 0
    err = capsys.readouterr().err
    assert "low-order model: 7 zero-frequency modes, the supports and free joint axes allow 1" \
        in err


def test_a_sound_file_gets_no_such_warning(tmp_path: Path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "s.toml").write_text(hub_fe()["s.toml"])
    assert main(["eig", "s.toml", "--modes", "4"]) == 0
    assert "zero-frequency" not in capsys.readouterr().err
