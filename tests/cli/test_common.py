"""The options every computing command shares (cmsgen.cli.common)."""

from __future__ import annotations

import argparse

import pytest

from cmsgen.cli.common import add_runtime_options, apply_runtime_options
from cmsgen.errors import InputError
from cmsgen.runtime import progress, threads

from structures import MODELS


@pytest.mark.parametrize("command", ["check", "fe-eig", "eig", "frf", "sweep", "criterion",
                                     "ss", "codegen", "equations"])
def test_every_command_takes_the_runtime_options(command):
    from cmsgen.cli.main import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    opts = {o for a in sub.choices[command]._actions for o in a.option_strings}
    assert {"--threads", "--quiet"} <= opts


@pytest.mark.parametrize("argv, count", [(["--threads", "3"], 3), (["--threads", "1"], 1)],
                         ids=["three", "one"])
def test_apply_sets_count_and_quiet(argv, count):
    p = argparse.ArgumentParser()
    add_runtime_options(p)
    try:
        apply_runtime_options(p.parse_args([*argv, "--quiet"]))
        assert threads.count() == count and not progress.enabled()
    finally:
        threads.configure(None)


def test_apply_rejects_a_bad_count():
    p = argparse.ArgumentParser()
    add_runtime_options(p)
    with pytest.raises(InputError, match=r"^--threads: must be an integer >= 1, got '-1'"):
        apply_runtime_options(p.parse_args(["--threads=-1"]))


PLATFORM = str(MODELS / "platform_with_panels.toml")
#: Every sub-command that reduces components, with the rest of a valid command line (outputs
#: named in the working directory, a fresh folder).
REDUCING = {
    "eig": [PLATFORM],
    "sweep": [PLATFORM, "--attach", "panel_left", "--axis", "x", "--angles", "0:90:90"],
    "frf": [PLATFORM, "--force", "panel_left:25:uz", "--response", "panel_left:25:uz",
            "--fmin", "0.1", "--fmax", "1", "--points", "3"],
    "modes": [PLATFORM, "--component", "platform"],
    "ss": [PLATFORM, "-o", "out.npz", "--input", "panel_left:25:uz", "--output",
           "panel_left:25:uz"],
    "export-component": [PLATFORM, "--component", "panel", "-o", "panel.op4"],
    "codegen": [PLATFORM, "-o", "gen"],
    "fmu": [PLATFORM, "-o", "platform.fmu"],
    "cost": [PLATFORM],
    "equations": [PLATFORM, "--latex"],
    "criterion": [PLATFORM],
}


def _options(command: str) -> set[str]:
    from cmsgen.cli.main import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return {o for a in sub.choices[command]._actions for o in a.option_strings}


def test_the_commands_that_reduce_components_are_those_with_cluster_options():
    from cmsgen.cli.main import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert {c for c in sub.choices if "--workers" in _options(c)} == set(REDUCING)


@pytest.mark.parametrize("command", list(REDUCING), ids=list(REDUCING))
def test_every_reducing_command_parses_the_cluster_options(command):
    from cmsgen.cli.main import build_parser

    args = build_parser().parse_args([command, *REDUCING[command], "--workers", "2",
                                      "--scheduler", "tcp://127.0.0.1:8786"])
    assert (args.workers, args.scheduler) == ("2", "tcp://127.0.0.1:8786")


@pytest.mark.parametrize("command", list(REDUCING), ids=list(REDUCING))
def test_zero_workers_is_exit_2_naming_the_option(command, tmp_path, monkeypatch, capsys):
    from cmsgen.cli.main import main

    monkeypatch.chdir(tmp_path)
    assert main([command, *REDUCING[command], "--workers", "0"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("cmsgen: error: --workers: must be an integer >= 1")
    assert err.count("\n") == 1 and not list(tmp_path.iterdir())
