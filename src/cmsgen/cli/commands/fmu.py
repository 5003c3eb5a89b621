"""``cmsgen fmu FILE -o NAME.fmu [--input ITEM …] [--output ITEM …] [--start NAME=VALUE …]
[--nominal NAME=VALUE …] [--fmi 2|3] [--cc CC] [--json]``: an FMI 2.0 (default) or 3.0 Model
Exchange FMU of the nonlinear dynamics."""

from __future__ import annotations

import argparse
import shutil
import tempfile
from pathlib import Path

from cmsgen.cli.common import (
    CLUSTER_FLAGS,
    add_cluster_options,
    add_runtime_options,
    cluster_arguments,
)
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import atomic_write, emit_json
from cmsgen.cli.paths import check_output_file, structure_keep
from cmsgen.errors import InputError

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.fmu.fmu` (keys of its input errors).
FLAGS = {"inputs": "--input", "outputs": "--output", "start": "--start", "nominal": "--nominal",
         "version": "--fmi", "cc": "--cc", **CLUSTER_FLAGS}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``fmu`` sub-command."""
    p = sub.add_parser("fmu", help="FMI 2.0 Model Exchange FMU of the nonlinear dynamics")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("-o", "--out", required=True, metavar="NAME.fmu",
                   help="the FMU archive to write (NAME.fmu; FMI version: --fmi)")
    p.add_argument("--input", action="append", default=None, metavar="DOFADDR|NAME:AXIS",
                   help="inputs u (default: the file's loads and a torque on every free axis)")
    p.add_argument("--output", action="append", default=None,
                   metavar="DOFADDR[:QUANTITY]|NAME:AXIS[:angle|rate]",
                   help="outputs y (default: the file's outputs)")
    p.add_argument("--start", action="append", default=[], metavar="NAME=VALUE",
                   help="start value of a state (the initial state) or an input")
    p.add_argument("--nominal", action="append", default=[], metavar="NAME=VALUE",
                   help="nominal magnitude of a state (default 1)")
    p.add_argument("--fmi", choices=("2", "3"), default="2",
                   help="FMI version of the FMU: 2.0 (default) or 3.0")
    p.add_argument("--cc", default="cc", help="C compiler (default cc)")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    add_runtime_options(p)
    add_cluster_options(p)
    p.set_defaults(run=run)


def _pairs(items: list[str], flag: str) -> dict[str, float]:
    """``{NAME: VALUE}`` of ``NAME=VALUE`` items: VALUE a number, each NAME once (its range
    is :func:`cmsgen.api.fmu.check_values`').

    Examples
    --------
    >>> _pairs(["mast:eta1=0.5", "a=b=2"], "--start")
    {'mast:eta1': 0.5, 'a=b': 2.0}
    >>> _pairs(["x=1", "x=2"], "--start")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --start: 'x' is given twice ('x=1' and 'x=2')
    """
    out: dict[str, float] = {}
    given: dict[str, str] = {}
    for item in items:
        name, sep, value = item.rpartition("=")
        try:
            number = float(value)
        except ValueError:
            sep = ""
        if not sep or not name:
            raise InputError(f"{item!r} is not NAME=VALUE with a number VALUE", key=flag)
        if name in out:
            raise InputError(f"{name!r} is given twice ({given[name]!r} and {item!r})",
                             key=flag)
        out[name], given[name] = number, item
    return out


def run(args: argparse.Namespace) -> int:
    """Check the output path, build the FMU, write it atomically and report."""
    from cmsgen.api.fmu import check_fmu_path, fmu

    try:
        check_fmu_path(args.out)
    except InputError as exc:
        raise exc.at(key="-o") from None
    read = structure_keep(args.file)
    check_output_file(args.out, "-o", read.keep)
    start = _pairs(args.start, "--start")
    nominal = _pairs(args.nominal, "--nominal")
    with tempfile.TemporaryDirectory(prefix="cmsgen-fmu-") as tmp:
        built = Path(tmp) / Path(args.out).name       # built aside: a failure writes nothing
        with flag_keys(FLAGS):
            rep = fmu(read.source(), built, inputs=args.input, outputs=args.output, start=start,
                      nominal=nominal, version=f"{args.fmi}.0", cc=args.cc,
                      **cluster_arguments(args))
        path = atomic_write(args.out, lambda t: shutil.copyfile(built, t))
    if args.json:
        emit_json({**rep.to_json(), "files": [str(path)]})
        return 0
    v = rep.variables
    print(f"FMI {rep.version} Model Exchange FMU {path}: {len(v.states)} states, "
          f"{len(v.inputs) + len(v.driven)} inputs, {len(v.outputs)} outputs")
    return 0
