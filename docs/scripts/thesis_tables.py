"""Regenerate docs/thesis-tables.md: chapter VII's tables, the thesis's figures beside cmsgen's.

Run: ``python docs/scripts/thesis_tables.py [--json FILE] [--plots] [--only VII-3,VII-25]``
(a few minutes). Every table VII-1 … VII-38 is recomputed on the structure files of
``models/thesis`` (and the bundled ``spaceframe_cantilever.toml`` / ``timoshenko_beam.toml``
for the unloaded Tables VII-1 and VII-2) through :mod:`cmsgen.api`, with the ``cmsgen``
command that gives the same numbers; the thesis's values come from ``tests/data/thesis``
(:mod:`thesis_tables`). ``--plots`` also writes Figures VII-3 … VII-7 (FRF magnitudes on a
log frequency axis; VII-6, the natural frequencies of each mode set) as PNG into the ignored
``docs/generated/thesis-figures`` (:mod:`thesis_figures`);
the md links them only when they were generated. What the models are and what they miss:
``models/thesis/README.md``.
"""

from __future__ import annotations

import argparse
import json
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cmsgen.api import component_modes, criterion, eig, fe_eig

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
from thesis_tables import load_table  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from thesis_figures import plots  # noqa: E402

THESIS = "models/thesis"
RIGID_HZ = 1e-3


@dataclass(frozen=True)
class Spec:
    """How one table is recomputed: ``kind`` fe (a global FE spectrum), eig (a mode set
    against the global FE model), modes (a component's own spectrum) or criterion."""

    table: str
    kind: str
    file: str
    sets: tuple[str, ...] = ()
    n: int = 30
    component: str = ""
    mode_set: str = ""

    def command(self) -> str:
        if self.kind == "fe":
            return f"cmsgen fe-eig {self.file} --modes {self.n} --json"
        if self.kind == "eig":
            sets = "".join(f" --set {s}" for s in self.sets)
            return f"cmsgen eig {self.file}{sets} --modes {self.n} --compare-fe --json"
        if self.kind == "modes":
            return (f"cmsgen modes {self.file} --component {self.component} "
                    f"--set {self.mode_set} --json")
        return f"cmsgen criterion {self.file} --json"


def _t(name: str) -> str:
    return f"{THESIS}/{name}.toml"


CS2 = ["case_study_2", "case_study_2_panel_E9", "case_study_2_panel_E8",
       "case_study_2_platform_E11", "case_study_2_panel_rho2700"]
SPECS = [
    Spec("VII-1", "fe", "models/spaceframe_cantilever.toml", n=50),
    Spec("VII-2", "fe", "models/timoshenko_beam.toml", n=50),
    Spec("VII-3", "eig", _t("case_study_1_beam")),
    Spec("VII-4", "eig", _t("case_study_1_spaceframe")),
    Spec("VII-5", "eig", _t("case_study_1_beam"), ("beam=free:50",)),
    Spec("VII-6", "eig", _t("case_study_1_spaceframe"), ("platform=free:50",)),
    Spec("VII-7", "eig", _t("case_study_1_beam_80kg")),
    Spec("VII-8", "eig", _t("case_study_1_spaceframe_80kg")),
    Spec("VII-9", "eig", _t("case_study_1_beam_inertia")),
    Spec("VII-10", "eig", _t("case_study_1_spaceframe_inertia")),
    Spec("VII-11", "fe", _t("case_study_1_spaceframe_rigid_unloaded"), n=50),
    Spec("VII-12", "eig", _t("case_study_1_spaceframe_rigid")),
    *[Spec(f"VII-{13 + k}", "eig", _t(f)) for k, f in enumerate(CS2)],
    Spec("VII-18", "criterion", ""),
    Spec("VII-19", "modes", _t("case_study_2"), component="panel", mode_set="fixed", n=15),
    Spec("VII-20", "modes", _t("case_study_2_panel_E9"), component="panel", mode_set="fixed", n=15),
    Spec("VII-21", "modes", _t("case_study_2_panel_E8"), component="panel", mode_set="fixed", n=15),
    Spec("VII-22", "modes", _t("case_study_2"), component="platform", mode_set="loaded", n=24),
    Spec("VII-23", "modes", _t("case_study_2_platform_E11"), component="platform",
         mode_set="loaded", n=24),
    Spec("VII-24", "modes", _t("case_study_2_panel_rho2700"), component="platform",
         mode_set="loaded", n=24),
    Spec("VII-25", "fe", _t("case_study_3"), n=40),
    *[Spec(f"VII-{26 + k}", "eig", _t("case_study_3"), (f"platform={s}",))
      for k, s in enumerate(["free:30", "fixed:30", "loaded:30", "redundant:24", "constraint:18"])],
    *[Spec(f"VII-{31 + k}", "eig", _t("case_study_4"), (f"platform={s}",))
      for k, s in enumerate(["loaded:30", "loaded:18", "constraint:30", "constraint:18",
                             "constraint:6"])],
    *[Spec(f"VII-{36 + k}", "eig", _t("case_study_5"), (f"platform={s}",))
      for k, s in enumerate(["free:30", "redundant:24", "constraint:18"])],
]
#: tables compared within one case study for the ranking of the mode sets
CASE_STUDIES = {"I (beam)": ["VII-3", "VII-5", "VII-7", "VII-9"],
                "I (space frame)": ["VII-4", "VII-6", "VII-8", "VII-10", "VII-12"],
                "II": ["VII-13", "VII-14", "VII-15", "VII-16", "VII-17"],
                "III": ["VII-26", "VII-27", "VII-28", "VII-29", "VII-30"],
                "IV": ["VII-31", "VII-32", "VII-33", "VII-34", "VII-35"],
                "V": ["VII-36", "VII-37", "VII-38"]}


def pct(a: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """100 (a − ref) / ref, NaN where ref is a rigid-body 0."""
    a, ref = np.asarray(a, float), np.asarray(ref, float)
    ok = ref > RIGID_HZ * 10
    return np.where(ok, 100 * (a - ref) / np.where(ok, ref, 1.0), np.nan)


def _max(x: np.ndarray) -> float:
    x = np.abs(np.asarray(x, float))
    return float(np.nanmax(x)) if np.isfinite(x).any() else float("nan")


def run(spec: Spec) -> dict:
    """Recompute one table; a dict of columns (lists) and summary numbers."""
    t = load_table(spec.table)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if spec.kind == "fe":
            ours = fe_eig(ROOT / spec.file, spec.n).result.frequencies_hz
            ref = t["freq_hz"][: spec.n]
            d = pct(ours, ref)
            return {"mode": t["mode"][: spec.n].tolist(), "thesis_hz": ref.tolist(),
                    "cmsgen_hz": ours.tolist(), "difference_pct": d.tolist(),
                    "max_abs_pct": _max(d), "max_abs_pct_1_30": _max(d[:30]),
                    "max_abs_pct_7_30": _max(d[6:30])}
        if spec.kind == "eig":
            rep = eig(ROOT / spec.file, spec.n, compare_fe=True,
                      mode_sets=dict(s.split("=") for s in spec.sets))
            cms, fe = np.asarray(rep.cms_hz), np.asarray(rep.fe_hz)
            ours, theirs = pct(cms, fe), t["difference_pct"]
            fe_err = pct(fe, t["fem_hz"])
            return {"mode": t["mode"].tolist(), "thesis_fem_hz": t["fem_hz"].tolist(),
                    "cmsgen_fe_hz": fe.tolist(), "fe_difference_pct": fe_err.tolist(),
                    "thesis_method_hz": t["method_hz"].tolist(), "cmsgen_method_hz": cms.tolist(),
                    "thesis_error_pct": theirs.tolist(), "cmsgen_error_pct": ours.tolist(),
                    "max_abs_thesis_error_pct": _max(theirs),
                    "max_abs_cmsgen_error_pct": _max(ours),
                    "max_abs_cmsgen_error_pct_7_30": _max(ours[6:30]),
                    "max_abs_fe_pct": _max(fe_err)}
        if spec.kind == "modes":
            rep = component_modes(ROOT / spec.file, spec.component, spec.mode_set, spec.n)
            ours = np.asarray(rep.sets[spec.mode_set])
            ref = np.asarray(t["freq_hz"], float)
            ref = ref[ref > 1e-3][: ours.size]           # the tables list the rigid zeros
            d = pct(ours[: ref.size], ref)
            return {"mode": list(range(1, ref.size + 1)), "thesis_hz": ref.tolist(),
                    "cmsgen_hz": ours[: ref.size].tolist(), "difference_pct": d.tolist(),
                    "max_abs_pct": _max(d)}
        rows = []
        for k, name in enumerate(CS2):
            c = criterion(ROOT / _t(name))[0]
            rows.append({"table": 13 + k, "file": _t(name), "thesis": t[
                "degree_of_local_deformation"][k], "cmsgen": c.level.capitalize(),
                "loaded_hz": c.loaded_hz, "appendage_hz": min(c.appendage_hz.values()),
                "ratio": c.ratio})
        return {"rows": rows, "agree": sum(r["thesis"] == r["cmsgen"] for r in rows)}


def _fmt(x: float, nd: int = 4) -> str:
    """``x`` to ``nd`` decimals; a value that rounds to zero prints unsigned (round-off of
    either sign is one number, not a sign flip between runs)."""
    if x is None or not np.isfinite(x):
        return "–"
    return f"{x:.{nd}f}" if round(x, nd) != 0 else f"{0.0:.{nd}f}"


def targets(results: dict[str, dict]) -> list[tuple[str, float, bool]]:
    """(target, measured value, met) for each target of the reproduction that was run."""
    out = []
    for tab, key, lim, what in [
            ("VII-1", "max_abs_pct_1_30", 2.0, "Table VII-1 FE, modes 1–30, max abs % ≤ 2"),
            ("VII-2", "max_abs_pct_1_30", 2.0, "Table VII-2 FE, modes 1–30, max abs % ≤ 2"),
            ("VII-25", "max_abs_pct_7_30", 5.0, "Table VII-25 FE, modes 7–30, max abs % ≤ 5"),
            ("VII-31", "max_abs_fe_pct", 5.0, "Table VII-31 FE column, max abs % ≤ 5"),
            ("VII-29", "max_abs_cmsgen_error_pct_7_30", 0.5,
             "case_study_3 redundant:24, modes 7–30, max abs error % ≤ 0.5"),
            ("VII-30", "max_abs_cmsgen_error_pct_7_30", 0.5,
             "case_study_3 constraint:18, modes 7–30, max abs error % ≤ 0.5")]:
        if tab in results:
            v = results[tab][key]
            out.append((what, v, v <= lim))
    for spec in SPECS:
        r = results.get(spec.table)
        if spec.kind == "eig" and r is not None:
            ratio = r["max_abs_cmsgen_error_pct"] / r["max_abs_thesis_error_pct"]
            out.append((f"Table {spec.table}: max error / thesis's ≤ 2", ratio, ratio <= 2))
    if "VII-18" in results:
        out.append(("Table VII-18 classes agreeing (of 5)", results["VII-18"]["agree"],
                    results["VII-18"]["agree"] == 5))
    for cs, tabs in CASE_STUDIES.items():
        have = [x for x in tabs if x in results]
        if len(have) >= 2:
            th = sorted(have, key=lambda x: results[x]["max_abs_thesis_error_pct"])
            ou = sorted(have, key=lambda x: results[x]["max_abs_cmsgen_error_pct"])
            out.append((f"case study {cs}: sets rank as the thesis's", float(th == ou), th == ou))
    return out


def markdown(results: dict[str, dict], figures: list[Path]) -> str:
    out = ["# Chapter VII reproduced: the thesis's tables beside cmsgen's", "",
           "Generated by `docs/scripts/thesis_tables.py` (do not edit). Models: "
           "`models/thesis/` (choices and evidence: `models/thesis/README.md`). Differences "
           "in percent; for mode-set tables the *error* is 100 (method − FE) / FE, the "
           "thesis's against its ANSYS model, cmsgen's against its own global FE model.", "",
           "## Summary", "",
           "| table | command | FE vs thesis, max abs % | method error max abs %: thesis "
           "| cmsgen | ratio |",
           "|---|---|---|---|---|---|"]
    for spec in SPECS:
        r = results.get(spec.table)
        if r is None:
            continue
        if spec.kind == "eig":
            th, ou = r["max_abs_thesis_error_pct"], r["max_abs_cmsgen_error_pct"]
            out.append(f"| {spec.table} | `{spec.command()}` | {_fmt(r['max_abs_fe_pct'], 1)} | "
                       f"{_fmt(th, 3)} | {_fmt(ou, 3)} | {_fmt(ou / th, 2)} |")
        elif spec.kind == "criterion":
            out.append(f"| {spec.table} | `cmsgen criterion FILE` (5 files) | classes agree: "
                       f"{r['agree']}/5 | | | |")
        else:
            extra = (f" (1–30: {_fmt(r['max_abs_pct_1_30'], 1)}, 7–30: "
                     f"{_fmt(r['max_abs_pct_7_30'], 1)})" if "max_abs_pct_1_30" in r else "")
            out.append(f"| {spec.table} | `{spec.command()}` | {_fmt(r['max_abs_pct'], 1)}{extra}"
                       " | | | |")
    out += ["", "## Targets (issue 15)", "", "| target | measured | met |", "|---|---|---|"]
    out += [f"| {name} | {_fmt(val, 3)} | {'yes' if ok else 'no'} |"
            for name, val, ok in targets(results)]
    out += ["", "## Ranking of the mode sets within each case study", "",
            "Tables ordered by their maximum error; the thesis's order and cmsgen's.", "",
            "| case study | thesis | cmsgen |", "|---|---|---|"]
    for cs, tabs in CASE_STUDIES.items():
        have = [x for x in tabs if x in results]
        if len(have) < 2:
            continue
        th = sorted(have, key=lambda x: results[x]["max_abs_thesis_error_pct"])
        ou = sorted(have, key=lambda x: results[x]["max_abs_cmsgen_error_pct"])
        out.append(f"| {cs} | {' < '.join(th)} | {' < '.join(ou)} |")
    if figures:
        out += ["", "## Figures", ""] + [f"![{p.stem}](generated/thesis-figures/{p.name})"
                                         for p in figures]
    for spec in SPECS:
        r = results.get(spec.table)
        if r is None:
            continue
        out += ["", f"## Table {spec.table}", "", f"`{spec.command()}`", ""]
        if spec.kind == "eig":
            out += ["| mode | FEM thesis | FE cmsgen | Δ % | method thesis | method cmsgen | "
                    "error thesis % | error cmsgen % |", "|---|---|---|---|---|---|---|---|"]
            for k, m in enumerate(r["mode"]):
                out.append(
                    f"| {m} | {_fmt(r['thesis_fem_hz'][k], 5)} | {_fmt(r['cmsgen_fe_hz'][k], 5)} "
                    f"| {_fmt(r['fe_difference_pct'][k], 2)} | {_fmt(r['thesis_method_hz'][k], 5)} "
                    f"| {_fmt(r['cmsgen_method_hz'][k], 5)} | {_fmt(r['thesis_error_pct'][k], 4)} "
                    f"| {_fmt(r['cmsgen_error_pct'][k], 4)} |")
        elif spec.kind == "criterion":
            out += ["| table | file | thesis | cmsgen | loaded platform Hz | appendage Hz | "
                    "eigenvalue ratio |", "|---|---|---|---|---|---|---|"]
            out += [f"| VII-{x['table']} | `{x['file']}` | {x['thesis']} | {x['cmsgen']} | "
                    f"{x['loaded_hz']:.4f} | {x['appendage_hz']:.4f} | {x['ratio']:.3f} |"
                    for x in r["rows"]]
        else:
            out += ["| mode | thesis Hz | cmsgen Hz | Δ % |", "|---|---|---|---|"]
            out += [f"| {m} | {_fmt(r['thesis_hz'][k], 5)} | {_fmt(r['cmsgen_hz'][k], 5)} | "
                    f"{_fmt(r['difference_pct'][k], 2)} |" for k, m in enumerate(r["mode"])]
    return "\n".join(out) + "\n"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", type=Path, help="also write the numbers as JSON")
    ap.add_argument("--plots", action="store_true", help="write the FRF figures (slower)")
    ap.add_argument("--only", help="comma-separated tables, e.g. VII-3,VII-25 (no md)")
    ap.add_argument("-o", type=Path, default=ROOT / "docs" / "thesis-tables.md")
    a = ap.parse_args(argv)
    only = set(a.only.split(",")) if a.only else None
    results = {}
    for spec in SPECS:
        if only and spec.table not in only:
            continue
        results[spec.table] = run(spec)
        r = results[spec.table]
        key = next(k for k in ("max_abs_cmsgen_error_pct", "max_abs_pct", "agree") if k in r)
        print(f"{spec.table}: {key} = {r[key]}", flush=True)
    figures = plots(results) if a.plots else []
    if a.json:
        a.json.write_text(json.dumps(results, indent=1))
    if not only:
        a.o.write_text(markdown(results, figures))
        print(f"wrote {a.o}")


if __name__ == "__main__":
    main()
