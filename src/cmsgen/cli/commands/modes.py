"""``cmsgen modes FILE --component NAME [--set SET] [--modes N] [--json]``: one component's
own spectrum (free-, fixed- and loaded-interface normal modes, Tables VII-19…24).

The table lists the normal modes each eigenproblem keeps, its rigid-body modes left out; a
zero-frequency mode that remains (a mechanism, a part connected to nothing:
:mod:`cmsgen.api.modes`) is listed as ``0 (zero-energy)``, and a warning says so. The JSON
gives it as 0.0 and counts it in ``zero_modes``.
"""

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
                   help="normal modes per set (default: the component's modes.normal, or "
                        "20 when that is 0; at most what each set has)")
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
          f"{rep.n_dof} DOFs" + (f" ({rep.independent} independent after its spiders)"
                                 if rep.independent != rep.n_dof else "")
          + "; normal modes, each set's rigid-body modes left out")
    names = list(rep.sets)
    print(f"{'mode':>5}" + "".join(f" {n + ' (Hz)':>16}" for n in names))
    for k in range(max((len(v) for v in rep.sets.values()), default=0)):
        print(f"{k + 1:>5} " + " ".join(_cell(rep.sets[n], k, rep.zero.get(n, 0))
                                         for n in names))
    if any(rep.zero.values()):
        print("zero-energy: a zero-frequency mode the set's held nodes do not explain (a "
              "mechanism or a part connected to nothing: cmsgen check names a component's "
              "disconnected parts and where its mechanisms are)")
    return 0


def _cell(hz, k: int, n_zero: int) -> str:
    """Mode ``k`` of a set's frequencies ``hz``, 16 wide: ``-`` past its end, ``0
    (zero-energy)`` for one of its ``n_zero`` leading zero-frequency modes."""
    if k >= len(hz):
        return f"{'-':>16}"
    if k < n_zero:
        return f"{'0 (zero-energy)':>16}"
    return f"{hz[k]:>16.6f}"
