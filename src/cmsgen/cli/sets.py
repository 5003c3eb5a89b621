"""The ``--set COMPONENT=SET[:NORMAL]`` option shared by the commands that synthesise."""

from __future__ import annotations

import argparse
from pathlib import Path

from cmsgen.cli.flags import flag_keys
from cmsgen.model.loader import load_structure
from cmsgen.model.overrides import parse_set_options, with_mode_sets
from cmsgen.model.structure import Structure

__all__ = ["FLAGS", "add_set_option", "mode_sets", "structure_with_sets"]

#: The flag of the overrides' key (:mod:`cmsgen.model.overrides`).
FLAGS = {"mode_sets": "--set"}


def add_set_option(p: argparse.ArgumentParser) -> None:
    """Add the repeatable ``--set`` option to a sub-command's parser.

    Examples
    --------
    >>> p = argparse.ArgumentParser()
    >>> add_set_option(p)
    >>> p.parse_args(["--set", "panel=fixed:6", "--set", "platform=free"]).set
    ['panel=fixed:6', 'platform=free']
    """
    p.add_argument("--set", action="append", default=[], metavar="COMPONENT=SET[:NORMAL]",
                   help="override the mode set (and normal-mode count) of every instance of "
                        "a component for this run (repeatable)")


def mode_sets(args: argparse.Namespace) -> dict[str, str]:
    """``{COMPONENT: "SET[:NORMAL]"}`` from the parsed ``--set`` values.

    Examples
    --------
    >>> mode_sets(argparse.Namespace(set=["platform=constraint:18"]))
    {'platform': 'constraint:18'}
    """
    with flag_keys(FLAGS):
        return parse_set_options(getattr(args, "set", None) or [])


def structure_with_sets(args: argparse.Namespace,
                        source: Structure | str | Path | None = None) -> Structure:
    """The structure of ``args.file`` (``source`` when it is the structure already loaded,
    :meth:`cmsgen.cli.paths.StructureFile.source`) with the ``--set`` overrides applied.

    Examples
    --------
    >>> from pathlib import Path
    >>> f = Path(__file__).parents[3] / "models" / "platform_with_panels.toml"
    >>> s = structure_with_sets(argparse.Namespace(file=f, set=["panel=loaded"]))
    >>> s.components["panel"].modes.set
    'loaded'
    """
    structure = source if isinstance(source, Structure) else load_structure(args.file)
    with flag_keys(FLAGS):
        return with_mode_sets(structure, mode_sets(args))
