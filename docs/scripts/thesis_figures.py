"""Figures VII-3 … VII-7 beside the thesis's, for ``docs/scripts/thesis_tables.py --plots``.

FRF magnitudes on a log frequency axis (Figures VII-3, 4, 5, 7: the direct FE response
against the synthesis with each mode set, or against modal FE with 10–30 modes) and, for
Figure VII-6, the natural frequencies of case study III's mode sets against the FE ones,
mode by mode, cmsgen's and the thesis's (Tables VII-25 … VII-30). PNG files in the ignored
``docs/generated/thesis-figures``.
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np

from cmsgen.api import frf
from cmsgen.model.loader import load_structure
from cmsgen.model.overrides import with_mode_sets

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
from thesis_tables import load_table  # noqa: E402

FIGURES = ROOT / "docs" / "generated" / "thesis-figures"
THESIS = "models/thesis"
SETS_3 = ["free:30", "fixed:30", "loaded:30", "redundant:24", "constraint:18"]
#: Figures VII-3, 4, 5, 7: (name, file, response, set overrides, modal counts)
FRF = [("VII-3 node 71, direct vs modal FE (10, 18, 24, 30 modes)",
        f"{THESIS}/case_study_3.toml", "platform:71:uz", [], [10, 18, 24, 30]),
       ("VII-4 node 71 (interface)", f"{THESIS}/case_study_3.toml", "platform:71:uz", SETS_3,
        []),
       ("VII-5 node 1 (away from the interface)", f"{THESIS}/case_study_3.toml",
        "platform:1:uz", SETS_3, []),
       ("VII-7 case study IV, node 71", f"{THESIS}/case_study_4.toml", "platform:71:uz",
        ["loaded:30", "loaded:18", "constraint:30", "constraint:18", "constraint:6"], [])]
FORCE = "platform:71:uz"    # the thesis does not say where it forces; the driving point
#: Figure VII-6: case study III's tables (mode set → table)
TABLES_3 = {"free:30": "VII-26", "fixed:30": "VII-27", "loaded:30": "VII-28",
            "redundant:24": "VII-29", "constraint:18": "VII-30"}


def _frf_figure(plt, title: str, file: str, resp: str, sets: list[str],
                modal: list[int]) -> Path:
    fig, ax = plt.subplots(figsize=(7, 4))
    fe = None
    curves = [(f"synthesis, {s}", {"platform": s}, None) for s in sets]
    curves += [(f"modal, {k} modes", {"platform": "loaded:30"}, k) for k in modal]
    for label, ms, k in curves:
        s = with_mode_sets(load_structure(ROOT / file), ms)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            rep = frf(s, [FORCE], [resp], 0.1, 20.0, 300, modal=k, compare_fe=fe is None)
        if fe is None:
            fe = rep.fe_values[0]
            ax.loglog(rep.freq_hz, np.abs(fe), "k", lw=2, label="direct FE")
        ax.loglog(rep.freq_hz, np.abs(rep.values[0]), lw=1, label=label)
    ax.set(xlabel="frequency (Hz)", ylabel=f"|{resp}| / |F| (m/N)", title="Figure " + title)
    ax.legend(fontsize=7)
    return _save(plt, fig, title)


def _frequency_figure(plt, results: dict[str, dict]) -> Path | None:
    """Figure VII-6: f of each mode set over the FE f, mode by mode (cmsgen solid, thesis
    dashed), from the recomputed Tables VII-26 … VII-30 (None if they were not run)."""
    if not all(t in results for t in TABLES_3.values()):
        return None
    title = "VII-6 case study III: natural frequencies of the mode sets"
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, (spec, table) in enumerate(TABLES_3.items()):
        r, t = results[table], load_table(table)
        colour = f"C{k}"
        # flexible modes only (7 on): the six rigid-body modes are 0 Hz in both
        ours = (np.asarray(r["cmsgen_method_hz"], float)[6:]
                / np.asarray(r["cmsgen_fe_hz"], float)[6:])
        theirs = np.asarray(t["method_hz"], float)[6:] / np.asarray(t["fem_hz"], float)[6:]
        ax.plot(np.arange(7, 7 + ours.size), ours, "-o", ms=3, color=colour,
                label=f"cmsgen {spec}")
        ax.plot(np.arange(7, 7 + theirs.size), theirs, "--", color=colour,
                label=f"thesis {table}")
    ax.axhline(1.0, color="k", lw=1)
    ax.set(xlabel="mode", ylabel="f (mode set) / f (FE)", yscale="log", title="Figure " + title)
    ax.legend(fontsize=6, ncol=2)
    return _save(plt, fig, title)


def _save(plt, fig, title: str) -> Path:
    path = FIGURES / f"figure_{title.split()[0]}.png"
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path.relative_to(ROOT)}", flush=True)
    return path


def plots(results: dict[str, dict]) -> list[Path]:
    """Write the figures; return their paths (VII-6 only if its tables are in ``results``)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    FIGURES.mkdir(parents=True, exist_ok=True)
    done = [_frf_figure(plt, *spec) for spec in FRF[:3]]
    six = _frequency_figure(plt, results)
    return done + ([six] if six else []) + [_frf_figure(plt, *FRF[3])]
