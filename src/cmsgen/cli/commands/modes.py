"""``cmsgen modes FILE --component NAME [--set SET] [--modes N] [--json]``: one component's
own spectrum (free-, fixed- and loaded-interface normal modes, Tables VII-19…24)."""

from __future__ import annotations

import argparse

from cmsgen import api
from cmsgen.api.modes import SPECTRUM_SETS
from cmsgen.cli.common import (
    CLUSTER_FLAGS,
    add_cluster_options,
    add_runtime_options,
    cluster_arguments,
)
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import emit_json

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.component_modes` (keys of its input errors).
FLAGS = {"component": "--component", "mode_set": "--set", "n_modes": "--modes"}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``modes`` sub-command."""
    p = sub.add_parser("modes", help="one component's own spectrum (free, fixed, loaded)")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--component", required=True, help="component name ([component.NAME])")
    p.add_argument("--set", default=None, choices=SPECTRUM_SETS,
                   help="one eigenproblem only (default: all three)")
    p.add_argument("--modes", type=int, default=None,
                   help="normal modes per set (default: the component's modes.normal)")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    add_runtime_options(p)
    add_cluster_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Solve the component eigenproblems and print one column per set."""
    with flag_keys({**FLAGS, **CLUSTER_FLAGS}):
        rep = api.component_modes(args.file, args.component, args.set, args.modes,
                                  **cluster_arguments(args))
    if args.json:
        emit_json(rep.to_json())
        return 0
    print(f"{rep.structure.name}: component {rep.component!r} (instance {rep.instance!r}), "
          f"{rep.n_dof} DOFs; normal modes, zero-frequency modes left out")
    names = list(rep.sets)
    print(f"{'mode':>5}" + "".join(f" {n + ' (Hz)':>16}" for n in names))
    for k in range(max(len(v) for v in rep.sets.values())):
        cells = [f"{rep.sets[n][k]:>16.6f}" if k < len(rep.sets[n]) else f"{'-':>16}"
                 for n in names]
        print(f"{k + 1:>5} " + " ".join(cells))
    return 0
