"""Benchmark: ``cmsgen fmu`` (one C compilation) against ``cmsgen fe-eig`` of the same model.

For each model, in one run and in turn (``--rounds`` rounds, the order rotated from round to
round, the best of each kept, so a busy spell of this shared machine slows every variant):

* ``fe-eig``: the global FE eigen-analysis of the whole structure with SciPy, 30 modes
  (:func:`cmsgen.api.fe_eig`): the baseline of the ratios;
* ``codegen (C only)``: :func:`cmsgen.api.codegen` with ``compiled=False`` — the reductions,
  the symbolic model and the C sources, not compiled;
* ``codegen``: the same, compiled into ``lib<name>.so``;
* ``fmu``: :func:`cmsgen.api.fmu`, which generates the C as ``codegen (C only)`` does and
  compiles it once with the FMI wrapper.

``fmu − codegen (C only)`` is the FMU's compilation and packing; ``codegen − codegen (C only)``
is one compilation of the library; the FMU before it compiled once (2026-12-25) cost
``fmu + (codegen − codegen (C only))``, which is printed as "fmu, compiled twice".
Every call reduces its components afresh (no mode-set cache across calls).

    python benchmarks/bench_fmu.py [--rounds 3] [MODEL.toml ...]

Generated files go to a temporary folder.
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time
import warnings
from pathlib import Path

from cmsgen import api

MODELS = Path(__file__).resolve().parents[1] / "models"
DEFAULT = (MODELS / "imported_frame" / "imported_frame.toml", MODELS / "platform_with_panels.toml",
           MODELS / "timoshenko_beam.toml")


def _variants(path: Path, tmp: Path) -> dict:
    return {
        "fe-eig": lambda: api.fe_eig(path, 30),
        "codegen (C only)": lambda: api.codegen(path, tmp / "c_only", compiled=False),
        "codegen": lambda: api.codegen(path, tmp / "lib"),
        "fmu": lambda: api.fmu(path, tmp / f"{path.stem}.fmu"),
    }


def _best(variants: dict, rounds: int) -> dict[str, float]:
    best = dict.fromkeys(variants, float("inf"))
    keys = list(variants)
    for r in range(rounds):
        for k in keys[r % len(keys):] + keys[:r % len(keys)]:
            t0 = time.perf_counter()
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                variants[k]()
            best[k] = min(best[k], time.perf_counter() - t0)
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("models", nargs="*", type=Path, default=list(DEFAULT))
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    print(f"{platform.node()}, {os.cpu_count()} cores, {platform.python_version()}, "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}; best of {args.rounds}")
    print("| model | fe-eig s | codegen (C only) | codegen | fmu | fmu, compiled twice |")
    print("|---|---|---|---|---|---|")
    for path in args.models:
        with tempfile.TemporaryDirectory(prefix="bench_fmu_") as tmp:
            t = _best(_variants(path, Path(tmp)), args.rounds)
        base = t["fe-eig"]
        twice = t["fmu"] + t["codegen"] - t["codegen (C only)"]
        cells = [f"{t[k]:.2f} s ({t[k] / base:.2f} ×)" for k in ("codegen (C only)", "codegen",
                                                                 "fmu")]
        print(f"| {path.stem} | {base:.2f} | {' | '.join(cells)} | {twice:.2f} s "
              f"({twice / base:.2f} ×) |")


if __name__ == "__main__":
    main()
