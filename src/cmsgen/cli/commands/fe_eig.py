"""``cmsgen fe-eig FILE [--modes N] [--json]``: global FE eigen-analysis."""

from __future__ import annotations

import argparse

from cmsgen import api
from cmsgen.cli.common import add_runtime_options
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import emit_json

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.fe_eig` (keys of its input errors).
FLAGS = {"n_modes": "--modes", "rigid_hz": "--rigid-cutoff"}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``fe-eig`` sub-command."""
    p = sub.add_parser("fe-eig", help="eigen-analysis of the global finite-element model")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--modes", type=int, default=None,
                   help=f"number of modes (default {api.DEFAULT_MODES}, or all the model has "
                        "if fewer: a warning says so)")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    p.add_argument("--rigid-cutoff", type=float, default=api.RIGID_HZ, metavar="HZ",
                   help="frequency below which a mode is a rigid-body mode, reported at 0 Hz; "
                        "eigenvalues below -(2π HZ)² are an error (default "
                        f"{api.RIGID_HZ:g} Hz)")
    add_runtime_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Solve and print the frequencies (or the contract's JSON)."""
    with flag_keys(FLAGS):
        rep = api.fe_eig(args.file, args.modes, rigid_hz=args.rigid_cutoff)
    if args.json:
        emit_json(rep.to_json())
        return 0
    res, s = rep.result, rep.result.sturm
    print(f"{rep.structure.name}: global FE model, {rep.global_fe.n_dof} DOFs, "
          f"{res.n_rigid()} rigid-body mode(s) (|λ| <= {s.zero_bound:.2g} rad²/s², cut-off "
          f"{res.rigid_hz:g} Hz)")
    print(f"{'mode':>5} {'frequency (Hz)':>16}")
    for i, f in enumerate(res.frequencies_hz, 1):
        print(f"{i:>5} {f:>16.6f}")
    verdict = "no mode missed" if s.ok else "MODES MISSED"
    print(f"Sturm check ({s.method}): {s.count} eigenvalue(s) below {s.sigma_hz:.6g} Hz, "
          f"{s.expected} found: {verdict}")
    print(f"time: {rep.timing_s['total']:.3f} s")
    return 0 if s.ok else 1
