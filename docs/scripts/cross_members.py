"""Case study I's load-supporting cross-members: what their stiffness does to Tables VII-4 … 10.

Run: ``python docs/scripts/cross_members.py [FACTOR ...]`` (seconds per factor). The thesis
does not give the section of the cross-members that join the tip-face centre (node 86, the
payload) to the corners 81–84; ``cross_member_stiffness`` scales their E and G (batten
section). For each factor, two scores of the space-frame files of ``models/thesis``:

- *FE columns*: the global FE spectra of Tables VII-4, VII-8 and VII-10 (16 kg, 80 kg,
  16 kg + inertia; modes 1–30) against the thesis's — the data that calibrate the factor;
- *mode-set errors*: the largest method-I error of VII-4, VII-6, VII-8 and VII-10 and its
  ratio to the thesis's (issue 15's target: at most 2).

Results: ``models/thesis/README.md`` ("Cross-member stiffness").
"""

from __future__ import annotations

import sys
import tomllib
import warnings
from pathlib import Path

import numpy as np

from cmsgen.api.eig import eig
from cmsgen.api.fe import fe_eig
from cmsgen.model.loader import parse_structure

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))
from thesis_tables import load_table  # noqa: E402

THESIS = ROOT / "models" / "thesis"
#: table -> (file, the platform's mode set or None for the file's own)
TABLES = {"VII-4": ("case_study_1_spaceframe", None),
          "VII-6": ("case_study_1_spaceframe", "free:50"),
          "VII-8": ("case_study_1_spaceframe_80kg", None),
          "VII-10": ("case_study_1_spaceframe_inertia", None)}
FE_TABLES = ("VII-4", "VII-8", "VII-10")
FACTORS = (0.5, 0.7, 0.75, 0.8, 0.85, 0.86, 0.88, 0.9, 1.0)


def structure(name: str, factor: float):
    """The structure file ``name`` with the cross-members' E and G scaled by ``factor``."""
    path = THESIS / f"{name}.toml"
    data = tomllib.loads(path.read_text())
    data["component"]["platform"]["fe"]["cross_member_stiffness"] = factor
    return parse_structure(data, path.parent, path)


def fe_errors(factor: float) -> dict[str, np.ndarray]:
    """100 (f − f_thesis) / f_thesis of the FE modes 1–30 of each FE table."""
    out = {}
    for table in FE_TABLES:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            f = fe_eig(structure(TABLES[table][0], factor), 30).result.frequencies_hz[:30]
        ref = np.asarray(load_table(table)["fem_hz"], float)[:30]
        keep = np.isfinite(ref) & (ref > 1e-3)
        out[table] = 100 * (f[keep] - ref[keep]) / ref[keep]
    return out


def set_error(table: str, factor: float) -> float:
    """Largest |f_CMS − f_FE| / f_FE (%) of the table's mode set, modes 1–30 (rigid out)."""
    name, spec = TABLES[table]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rep = eig(structure(name, factor), 30, compare_fe=True,
                  mode_sets={"platform": spec} if spec else None)
    cms, fe = np.asarray(rep.cms_hz), np.asarray(rep.fe_hz)
    keep = fe > 1e-3
    return float(np.max(np.abs(100 * (cms[keep] - fe[keep]) / fe[keep])))


def main() -> None:
    factors = [float(a) for a in sys.argv[1:]] or FACTORS
    thesis = {t: float(np.nanmax(np.abs(load_table(t)["difference_pct"]))) for t in TABLES}
    print("| factor | FE rms % (VII-4, 8, 10) | VII-4 mode 5 | VII-8 mode 3 | VII-10 mode 3 | "
          + " | ".join(f"{t} error % (× thesis {thesis[t]:.2f})" for t in TABLES) + " |")
    print("|---" * (5 + len(TABLES)) + "|")
    for factor in factors:
        fe = fe_errors(factor)
        rms = float(np.sqrt(np.mean(np.concatenate(list(fe.values())) ** 2)))
        errs = [set_error(t, factor) for t in TABLES]
        cells = [f"{e:.2f} ({e / thesis[t]:.2f})" for e, t in zip(errs, TABLES, strict=True)]
        print(f"| {factor:g} | {rms:.2f} | {fe['VII-4'][4]:+.2f} | {fe['VII-8'][2]:+.2f} | "
              f"{fe['VII-10'][2]:+.2f} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
