"""``cmsgen ss FILE -o OUT.npz|OUT.mat --input ITEM … --output ITEM … [--at NAME:AXIS=DEG …]
[--modal-damping Z] [--no-structural] [--truncate K] [--form physical|modal] [--json]``: linear
state-space export."""

from __future__ import annotations

import argparse
from pathlib import Path

from cmsgen.cli.common import (
    CLUSTER_FLAGS,
    add_cluster_options,
    add_runtime_options,
    cluster_arguments,
)
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import emit_json
from cmsgen.cli.paths import check_output_file, structure_keep
from cmsgen.cli.sets import FLAGS as SET_FLAGS
from cmsgen.cli.sets import add_set_option, mode_sets
from cmsgen.errors import InputError

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.state_space` (keys of its input errors).
FLAGS = {"inputs": "--input", "outputs": "--output", "at": "--at", "form": "--form",
         "modal_damping": "--modal-damping", "truncate": "--truncate",
         **CLUSTER_FLAGS, **SET_FLAGS}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``ss`` sub-command."""
    p = sub.add_parser("ss", help="linear state-space export (A, B, C, D)")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("-o", "--out", required=True, metavar="OUT.npz|OUT.mat",
                   help="file for A, B, C, D and their names: NumPy .npz or MATLAB .mat")
    p.add_argument("--input", action="append", required=True,
                   metavar="DOFADDR|NAME:AXIS|NAME:AXIS:acc",
                   help="nodal force/torque INSTANCE:NODE:DOF, torque NAME:AXIS on a free "
                        "joint axis, or acceleration NAME:AXIS:acc of a driven axis")
    p.add_argument("--output", action="append", required=True,
                   metavar="DOFADDR[:QUANTITY]|NAME:AXIS[:angle|rate]",
                   help="nodal displacement (default), velocity or acceleration; joint angle "
                        "or rate")
    p.add_argument("--at", action="append", default=[], metavar="NAME:AXIS=DEG",
                   help="linearise about a turned free axis")
    p.add_argument("--modal-damping", type=float, default=None, metavar="ZETA",
                   help="modal viscous damping ratio added to every flexible mode (finite, "
                        ">= 0; >= 1 is overdamped)")
    p.add_argument("--no-structural", action="store_true",
                   help="leave out the structural damping (otherwise zeta = g/2 per mode)")
    p.add_argument("--truncate", type=int, default=None, metavar="K",
                   help="keep the K lowest modes only (physical form: the states become their "
                        "modal coordinates [eta; eta_dot], mode:k and mode:k_dot, JSON form "
                        "'truncated'; modal form: every rigid-body mode and the K - n_rigid "
                        "lowest flexible ones)")
    p.add_argument("--form", choices=("physical", "modal"), default="physical",
                   help="physical: x = [q; q_dot] (default); modal: rigid-body double "
                        "integrators exactly at 0 and one (omega, zeta) block per flexible mode")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    add_runtime_options(p)
    add_cluster_options(p)
    add_set_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Build the model, write A, B, C, D and report."""
    if Path(args.out).suffix.lower() not in (".npz", ".mat"):   # '.npz' alone has no suffix
        raise InputError(f"{args.out}: the output file must be NAME.npz or NAME.mat",
                         key="-o")
    read = structure_keep(args.file)
    check_output_file(args.out, "-o", read.keep)
    from cmsgen.api import state_space
    from cmsgen.export.statespace.first_order import write_ss

    with flag_keys(FLAGS):
        rep = state_space(read.source(), args.input, args.output, at=args.at,
                          modal_damping=args.modal_damping, structural=not args.no_structural,
                          truncate=args.truncate, form=args.form, mode_sets=mode_sets(args),
                          **cluster_arguments(args))
    with flag_keys({"path": "-o"}):             # write_ss's own parameter
        path = write_ss(args.out, rep.system)
    if args.json:
        emit_json(rep.to_json([str(path)]))
        return 0
    s = rep.system
    print(f"{s.nstates} states, {s.ninputs} inputs, {s.noutputs} outputs; wrote {path}")
    return 0
