"""``cmsgen eig FILE [--modes N] [--method III|II|I] [--at NAME:AXIS=DEG …] [--compare-fe]
[--json]``: eigen-analysis of the synthesised low-order model."""

from __future__ import annotations

import argparse

import numpy as np

from cmsgen import api
from cmsgen.cli.common import (
    CLUSTER_FLAGS,
    add_cluster_options,
    add_runtime_options,
    cluster_arguments,
)
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import emit_json
from cmsgen.cli.paths import check_output_dir, structure_keep
from cmsgen.cli.sets import FLAGS as SET_FLAGS
from cmsgen.cli.sets import add_set_option, mode_sets

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.eig` (keys of its input errors).
FLAGS = {"n_modes": "--modes", "method": "--method", "at": "--at", "rigid_hz": "--rigid-cutoff",
         "cache_dir": "--cache", **SET_FLAGS, **CLUSTER_FLAGS}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``eig`` sub-command."""
    p = sub.add_parser("eig", help="eigen-analysis of the synthesised low-order model")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--modes", type=int, default=None,
                   help=f"number of modes (default {api.DEFAULT_MODES}, or all the model has "
                        "if fewer: a warning says so)")
    p.add_argument("--method", default="III", choices=("III", "II", "I"),
                   help="synthesis method (default III)")
    p.add_argument("--at", action="append", default=[], metavar="NAME:AXIS=DEG",
                   help="linearise about a turned free axis (symbolic methods)")
    p.add_argument("--compare-fe", action="store_true",
                   help="also solve the global FE model and compare")
    p.add_argument("--cache", default=None, metavar="DIR",
                   help="keep component mode sets in DIR so a second run skips the reductions")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    p.add_argument("--rigid-cutoff", type=float, default=api.RIGID_HZ, metavar="HZ",
                   help="frequency below which a mode is a rigid-body mode, reported at 0 Hz; "
                        "eigenvalues below -(2π HZ)² are an error (default "
                        f"{api.RIGID_HZ:g} Hz)")
    add_runtime_options(p)
    add_cluster_options(p)
    add_set_option(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Synthesise, solve and print the frequencies (or the contract's JSON)."""
    read = None
    if args.cache is not None:            # entries written over a file the structure reads
        from cmsgen.modes.cache import is_entry

        read = structure_keep(args.file)
        check_output_dir(args.cache, "--cache", read.keep, is_entry)
    with flag_keys(FLAGS):
        rep = api.eig(args.file if read is None else read.source(), args.modes,
                      method=args.method, compare_fe=args.compare_fe, at=args.at,
                      cache_dir=args.cache, rigid_hz=args.rigid_cutoff,
                      mode_sets=mode_sets(args), **cluster_arguments(args))
    if args.json:
        emit_json(rep.to_json())
        return 0
    print(f"{rep.structure.name}: synthesised model (method {rep.method}), {rep.n_dof} "
          f"generalised coordinates, {rep.n_rigid} rigid-body")
    if rep.cond_mass is not None:
        print(f"cond(M) {rep.cond_mass:.3g} as assembled, {rep.cond_mass_scaled:.3g} as solved "
              "(Jacobi-scaled)")
    if rep.fe_hz is None:
        print(f"{'mode':>5} {'frequency (Hz)':>16}")
        for i, f in enumerate(rep.cms_hz, 1):
            print(f"{i:>5} {f:>16.6f}")
    else:
        print(f"global FE model: {rep.fe_dof} DOFs")
        mac_head = (f"   {'MAC pair':>8} {'FE (Hz)':>12} {'diff (%)':>10} {'MAC':>6}"
                    if rep.mac_pair is not None else "")
        print(f"{'mode':>5} {'FE (Hz)':>12} {'CMS (Hz)':>12} {'diff (%)':>10}{mac_head}")
        flagged = 0
        for i, (fe, cm, d) in enumerate(zip(rep.fe_hz, rep.cms_hz, rep.difference_pct,
                                             strict=True)):
            ds = "-" if np.isnan(d) else f"{d:.5f}"
            if rep.mac_pair is None:          # symbolic methods: no physical shapes here
                print(f"{i + 1:>5} {fe:>12.5f} {cm:>12.5f} {ds:>10}")
                continue
            j, v = int(rep.mac_pair[i]), float(rep.mac_value[i])
            if j < 0:
                print(f"{i + 1:>5} {fe:>12.5f} {cm:>12.5f} {ds:>10}   {'-':>8}")
                continue
            dj = 100.0 * (cm - rep.fe_hz[j]) / rep.fe_hz[j]
            flag = "  MAC < 0.9" if v < api.MAC_FLAG else ""
            flagged += bool(flag)
            print(f"{i + 1:>5} {fe:>12.5f} {cm:>12.5f} {ds:>10}   {j + 1:>8} "
                  f"{rep.fe_hz[j]:>12.5f} {dj:>10.5f} {v:>6.3f}{flag}")
        if rep.mac_pair is not None:
            print(f"{flagged} pair(s) with MAC below {api.MAC_FLAG}")
    if rep.reductions is not None:
        print(f"component reductions: {rep.reductions['done']} done, "
              f"{rep.reductions['reused']} reused")
    print("time: " + ", ".join(f"{k} {v:.3f} s" for k, v in rep.timing_s.items()))
    return 0
