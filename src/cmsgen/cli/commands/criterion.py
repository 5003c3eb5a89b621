"""``cmsgen criterion FILE [--modes N] [--json] [--workers N | --scheduler ADDRESS]``:
local-deformation prediction (section VII-3-4) with the mode-set recommendation of section
VII-7, and the comparison of Tables VII-19…24 behind it: the loaded component's flexible
frequencies against its critical appendage's fixed-interface ones, mode by mode."""

from __future__ import annotations

import argparse

from cmsgen import api
from cmsgen.cli.common import (
    CLUSTER_FLAGS,
    add_cluster_options,
    add_runtime_options,
    cluster_arguments,
)
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import emit_json
from cmsgen.synthesis.deformation import deformation_class

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.criterion` (keys of its input errors).
FLAGS = {"n_modes": "--modes", **CLUSTER_FLAGS}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``criterion`` sub-command."""
    p = sub.add_parser("criterion", help="predict local deformation at the interfaces")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--modes", type=int, default=12,
                   help="flexible modes compared per spectrum (default 12)")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    add_runtime_options(p)
    add_cluster_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Evaluate and print the criterion for every inboard component."""
    with flag_keys(FLAGS):
        out = api.criterion(args.file, args.modes, **cluster_arguments(args))
    if args.json:
        emit_json({"components": [c.to_json() for c in out]})
        return 0
    if not out:
        print("no component carries appendages: nothing to predict")
    for c in out:
        apps = ", ".join(f"{k} {v:.4f} Hz" for k, v in c.appendage_hz.items())
        print(f"{c.instance}: loaded fundamental {c.loaded_hz:.4f} Hz; appendages: {apps}")
        print(f"  eigenvalue ratio {c.ratio:.3f} -> {c.level} local deformation")
        print(f"  recommendation: {c.recommended_set} set, {c.recommended_normal} normal modes; "
              f"{c.advice}")
        print(f"  {'mode':>4} {c.instance + ' loaded (Hz)':>24} "
              f"{c.critical_appendage + ' fixed (Hz)':>24} {'eigenvalue ratio':>17} class")
        for r in c.comparison():
            print(f"  {r['mode']:>4} {r['loaded_hz']:>24.5f} {r['appendage_hz']:>24.5f} "
                  f"{r['eigenvalue_ratio']:>17.4f} {deformation_class(r['eigenvalue_ratio'])}")
    return 0
