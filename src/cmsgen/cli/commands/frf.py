"""``cmsgen frf FILE --force DOFADDR[:AMP[:PHASE]] … --response DOFADDR … --fmin F --fmax F
--points N [--modal K] [--quantity …] [--compare-fe] [--json] [--csv F] [--plot F]``."""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

import numpy as np

from cmsgen import api
from cmsgen.analysis.frf import QUANTITIES
from cmsgen.cli.common import (
    CLUSTER_FLAGS,
    add_cluster_options,
    add_runtime_options,
    cluster_arguments,
)
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import atomic_write, emit_json
from cmsgen.cli.paths import check_output_file, check_plot_format, structure_keep
from cmsgen.cli.sets import FLAGS as SET_FLAGS
from cmsgen.cli.sets import add_set_option, mode_sets

__all__ = ["FLAGS", "register", "run", "write_csv", "write_plot"]

#: The flag of each parameter of :func:`cmsgen.api.frf` (keys of its input errors).
FLAGS = {"forces": "--force", "responses": "--response", "fmin": "--fmin", "fmax": "--fmax",
         "points": "--points", "modal": "--modal", "quantity": "--quantity", **SET_FLAGS}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``frf`` sub-command."""
    p = sub.add_parser("frf", help="frequency response of the synthesised model")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--force", action="append", required=True, metavar="DOFADDR[:AMP[:PHASE]]",
                   help="harmonic force or torque at INSTANCE:NODE:DOF, amplitude AMP (N or "
                        "N·m, default 1) and phase PHASE (deg, default 0); repeatable: applied "
                        "together")
    p.add_argument("--response", action="append", required=True, metavar="DOFADDR",
                   help="response DOF INSTANCE:NODE:DOF; repeatable")
    p.add_argument("--fmin", type=float, required=True, metavar="HZ",
                   help="lowest frequency of the sweep (Hz, >= 0; above 0 with "
                        "rigid-body modes)")
    p.add_argument("--fmax", type=float, required=True, metavar="HZ",
                   help="highest frequency of the sweep (Hz, above --fmin)")
    p.add_argument("--points", type=int, required=True, metavar="N",
                   help="number of frequencies, evenly spaced from --fmin to --fmax inclusive "
                        "(1: --fmin alone)")
    p.add_argument("--modal", type=int, default=None, metavar="K",
                   help="modal response with K system modes (default: direct)")
    p.add_argument("--quantity", default="displacement", choices=QUANTITIES,
                   help="response quantity (default displacement)")
    p.add_argument("--compare-fe", action="store_true",
                   help="also the global FE direct response")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    add_set_option(p)
    p.add_argument("--csv", default=None, metavar="F", help="write the responses as CSV")
    p.add_argument("--plot", default=None, metavar="F", help="write a magnitude/phase plot")
    add_runtime_options(p)
    add_cluster_options(p)
    p.set_defaults(run=run)


def write_csv(rep: api.FrfReport, path: str | Path) -> Path:
    """One row per frequency: ``freq_hz`` then real/imag (and FE real/imag) per response."""
    head = ["freq_hz"]
    cols = [rep.freq_hz]
    for k, a in enumerate(rep.responses):
        head += [f"{a}:real", f"{a}:imag"]
        cols += [rep.values[k].real, rep.values[k].imag]
        if rep.fe_values is not None:
            head += [f"{a}:fe_real", f"{a}:fe_imag"]
            cols += [rep.fe_values[k].real, rep.fe_values[k].imag]
    table = np.column_stack(cols)

    def write(tmp: Path) -> None:
        with tmp.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow(head)
            w.writerows([[repr(float(v)) for v in row] for row in table])
    return atomic_write(path, write)


def write_plot(rep: api.FrfReport, path: str | Path) -> Path:
    """Magnitude (log scale) and phase against frequency, FE and CMS overlaid (Fig. VII-4)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax_m, ax_p) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    for k, a in enumerate(rep.responses):
        ax_m.semilogy(rep.freq_hz, np.abs(rep.values[k]), label=f"CMS {a}")
        ax_p.plot(rep.freq_hz, np.degrees(np.angle(rep.values[k])))
        if rep.fe_values is not None:
            ax_m.semilogy(rep.freq_hz, np.abs(rep.fe_values[k]), "--", label=f"FE {a}")
            ax_p.plot(rep.freq_hz, np.degrees(np.angle(rep.fe_values[k])), "--")
    units = {"displacement": "m or rad", "velocity": "m/s or rad/s",
             "acceleration": "m/s² or rad/s²"}[rep.quantity]
    ax_m.set_ylabel(f"|{rep.quantity}| ({units})")
    ax_p.set_ylabel("phase (deg)")
    kind = "direct" if rep.modal is None else f"modal, {rep.modal} modes"
    ax_m.set_title(f"{rep.quantity} response to the harmonic forces ({kind}"
                   f"{', FE overlaid' if rep.fe_values is not None else ''})", fontsize="medium")
    ax_m.grid(True, which="both", alpha=0.3)
    ax_p.grid(True, alpha=0.3)
    ax_p.set_xlabel("frequency (Hz)")
    ax_m.legend(fontsize="small")
    fmt = check_plot_format(path)
    try:
        return atomic_write(path, lambda tmp: fig.savefig(tmp, format=fmt))
    finally:
        plt.close(fig)


def run(args: argparse.Namespace) -> int:
    """Compute and print (or write) the responses."""
    read = structure_keep(args.file)
    keep = read.keep
    if args.csv is not None:
        check_output_file(args.csv, "--csv", keep)
    if args.plot is not None:
        check_output_file(args.plot, "--plot", {**keep, "the --csv file of this run": args.csv})
        check_plot_format(args.plot)
    with flag_keys({**FLAGS, **CLUSTER_FLAGS}):
        rep = api.frf(read.source(), args.force, args.response, args.fmin, args.fmax,
                      args.points, modal=args.modal, quantity=args.quantity,
                      compare_fe=args.compare_fe, mode_sets=mode_sets(args),
                      **cluster_arguments(args))
    if args.csv:
        write_csv(rep, args.csv)
    if args.plot:
        write_plot(rep, args.plot)
    if args.json:
        emit_json(rep.to_json())
        return 0
    kind = "direct" if rep.modal is None else f"modal ({rep.modal} modes)"
    print(f"{kind} {rep.quantity} response, {rep.freq_hz.size} frequencies")
    symbol = {"displacement": "x", "velocity": "v", "acceleration": "a"}[rep.quantity]
    for k, a in enumerate(rep.responses):
        peak = int(np.argmax(np.abs(rep.values[k])))
        line = (f"{a}: peak |{symbol}| {abs(rep.values[k][peak]):.6g} at "
                f"{rep.freq_hz[peak]:.4f} Hz")
        if rep.fe_values is not None:
            err = np.max(np.abs(rep.values[k] - rep.fe_values[k])) / max(
                np.max(np.abs(rep.fe_values[k])), 1e-300)
            line += f"; max difference from FE {100 * err:.4f} % of the FE peak"
        print(line)
    for name in (args.csv, args.plot):
        if name:
            print(f"wrote {name}")
    return 0
