"""``cmsgen sweep FILE --attach NAME --axis x|y|z --angles START:STOP:STEP [--modes N]
[--json]``: reorientation study, re-synthesising at each angle; only the mode sets that depend on
the attachment's orientation (a loaded parent or ancestor, a parent holding the locked rotations
of a joint with free axes) are recomputed there (:func:`cmsgen.api.sweep`)."""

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
from cmsgen.cli.sets import FLAGS as SET_FLAGS
from cmsgen.cli.sets import add_set_option, mode_sets

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.sweep` (keys of its input errors).
FLAGS = {"angles": "--angles", "attach": "--attach", "axis": "--axis", "n_modes": "--modes",
         **SET_FLAGS}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``sweep`` sub-command."""
    p = sub.add_parser("sweep", help="turn one attachment and re-synthesise at each angle")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--attach", required=True, help="attachment (instance) name")
    p.add_argument("--axis", required=True, choices=("x", "y", "z"), help="its own axis")
    p.add_argument("--angles", required=True, metavar="START:STOP:STEP",
                   help="angles in degrees, STOP included")
    p.add_argument("--modes", type=int, default=None,
                   help=f"number of modes (default {api.DEFAULT_MODES}, or all the model has "
                        "if fewer: a warning says so)")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    add_runtime_options(p)
    add_cluster_options(p)
    add_set_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Sweep and print one row of frequencies per angle (or the contract's JSON)."""
    with flag_keys({**FLAGS, **CLUSTER_FLAGS}):
        angles = api.parse_angles(args.angles)
        rep = api.sweep(args.file, args.attach, args.axis, angles, args.modes,
                        mode_sets=mode_sets(args), **cluster_arguments(args))
    if args.json:
        emit_json(rep.to_json())
        return 0
    print(f"sweep of {rep.attach} about its {rep.axis} axis: {rep.angles.size} angle(s), "
          f"{rep.cms_hz.shape[1]} modes")
    if rep.recomputed:
        print("mode sets recomputed where the orientation changes them: "
              + ", ".join(rep.recomputed))
    for a, row in zip(rep.angles, rep.cms_hz, strict=True):
        print(f"{a:>9.3f} deg: " + " ".join(f"{f:.5f}" for f in row))
    print("time: " + ", ".join(f"{k} {v:.3f} s" for k, v in rep.timing_s.items()))
    return 0
