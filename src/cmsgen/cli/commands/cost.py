"""``cmsgen cost FILE [--modes N] [--measure] [--json]``: the chapter VI cost model
(predicted operation counts of the global FE solution and of the synthesis; measured times
beside them with ``--measure``)."""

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

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.cost` (keys of its input errors).
FLAGS = {"n_modes": "--modes", "columns": "--columns", **CLUSTER_FLAGS}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``cost`` sub-command."""
    p = sub.add_parser("cost", help="predicted (and measured) cost: global FE vs synthesis")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--modes", type=int, default=None,
                   help=f"eigenvalues extracted (default {api.DEFAULT_COST_MODES}, as in the "
                        "thesis's studies, or the order of the synthesised model if lower: a "
                        "warning says so)")
    p.add_argument("--columns", default="profile", choices=("profile", "factor"),
                   help="active columns C from the RCM matrix profile (banded solver, the "
                        "thesis's; default) or from the sparse factor (one factorisation each)")
    p.add_argument("--measure", action="store_true",
                   help="also run fe-eig and eig and time them")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    add_runtime_options(p)
    add_cluster_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    """Predict (and measure) and print the two sides of eq. VI-21."""
    with flag_keys(FLAGS):
        rep = api.cost(args.file, n_modes=args.modes, measure=args.measure,
                       columns=args.columns, **cluster_arguments(args))
    if args.json:
        emit_json(rep.to_json())
        return 0
    m = rep.model
    print(f"{rep.structure.name}: cost model of thesis section VI-2 (operation counts, "
          f"{m.e_fe} eigenvalues); columns: as the thesis writes it | mapped to cmsgen's "
          "solvers")
    print(f"global FE (VI-8): N = {m.n_fe}, C = {m.c_fe:.1f} active columns ({m.columns}): "
          f"{m.fe_ops():.4g} | {m.fe_ops('cmsgen'):.4g} operations")
    print(f"{'instance':>20} {'N_eig':>7} {'N':>7} {'C':>7} {'normal':>6} {'static':>6} "
          f"{'rigid':>5}  reduced")
    for c in m.components:
        print(f"{c.instance:>20} {c.n_eig:>7} {c.n_layout:>7} {c.c:>7.1f} {c.e_normal:>6} "
              f"{c.e_static:>6} {c.e_rigid:>5}  {'yes' if c.reduced else 'shared'}")
    stages, mapped = m.stage_ops(), m.stage_ops("cmsgen")
    print(f"synthesis, model D of order {m.n_reduced} (VI-9 … VI-19):")
    for k, v in stages.items():
        print(f"  {k:>16} {v:>12.4g} | {mapped[k]:>10.4g}")
    print(f"  {'total':>16} {m.cms_ops():>12.4g} | {m.cms_ops('cmsgen'):>10.4g}")
    print(f"predicted ratio s = T_FE / T_CMS (VI-21): {m.ratio():.3g} | "
          f"{m.ratio('cmsgen'):.3g}")
    if rep.measured_s is not None:
        t, c = rep.measured_s, rep.measured_cpu_s
        print(f"measured: fe-eig {t['fe']:.3f} s, eig {t['cms']:.3f} s, ratio "
              f"{rep.measured_ratio:.3g} (CPU time: {c['fe']:.3f} s, {c['cms']:.3f} s, ratio "
              f"{rep.measured_cpu_ratio:.3g})")
    return 0
