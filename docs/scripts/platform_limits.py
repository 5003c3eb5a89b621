"""What no reading of the uniform platform can reach: tests that need no fit.

Run: ``python docs/scripts/platform_limits.py [--consistency] [--root] [--sets]`` (each
section seconds to a minute; all three without flags). Results: ``models/thesis/README.md``
("What no reading of the uniform platform can reach").

- *consistency*: for a uniform beam-like structure the free-free first bending and the
  cantilever second bending have nearly the same wavelength, f_free,1 / f_cant,2 =
  (4.7300 / 4.6941)² = 1.015 (Euler–Bernoulli), so the ratio of Table VII-24's (or
  VII-22's) first bending to Table VII-1's second, beside cmsgen's, shows whether any
  uniform reading can meet both;
- *root*: point masses on the root corners 1–4, which the cantilever of Table VII-1 clamps
  and so cannot see, scored on the four spectra of :mod:`readings` and on VII-22 (the
  loaded platform with the light panels of case study II, modes 7–30), with case study
  III's mode-set errors;
- *sets*: case study III's mode-set errors on the bundled frame and on the one-element frame
  that fits Table VII-1 best.
"""

from __future__ import annotations

import copy
import sys
import tomllib
import warnings
from pathlib import Path

import numpy as np
import scipy.optimize as so

from cmsgen.api.eig import eig
from cmsgen.api.modes import component_modes

sys.path.insert(0, str(Path(__file__).resolve().parent))
from readings import MODEL, ROOT_FACE, errors, load_table, score, solve, structure, with_platform

T22 = load_table("VII-22")["freq_hz"][6:30]


def loaded(data: dict, n: int = 24, panel_rho: float | None = None) -> np.ndarray:
    """The loaded platform's modes 1–n, the panels' ρ changed to ``panel_rho`` if given."""
    d = copy.deepcopy(data)
    if panel_rho is not None:
        d["material"]["panel_aluminium"]["rho"] = panel_rho
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return np.asarray(component_modes(structure(d), "platform", "loaded",
                                          n).sets["loaded"])


def loaded_vii22(data: dict) -> np.ndarray:
    """The loaded platform's modes 1–24 with the light panels of case study II (ρ = 270)."""
    return loaded(data, panel_rho=270.0)


def bare_free(data: dict, n: int = 8) -> np.ndarray:
    """The free platform's flexible modes 1–n, no panels."""
    return solve(structure(data, panels=False), n + 6)[6:]


def euler_bernoulli_ratio() -> float:
    """(β₁L free-free / β₂L cantilever)²: cos βL cosh βL = 1 and = −1, by brentq."""
    free = so.brentq(lambda x: np.cos(x) * np.cosh(x) - 1.0, 4.0, 5.0)
    cant = so.brentq(lambda x: np.cos(x) * np.cosh(x) + 1.0, 4.0, 5.0)
    return (free / cant) ** 2


def consistency(data: dict) -> None:
    """Free-free 1st bending over cantilever 2nd bending: Euler–Bernoulli, cmsgen, thesis."""
    cant = solve(structure(data, panels=False, clamp=list(ROOT_FACE)), 4)[2:4].mean()
    t1 = float(np.mean(load_table("VII-1")["freq_hz"][2:4]))
    free = bare_free(data)[:2].mean()
    heavy = loaded(data, 6)[4:6].mean()
    light = loaded_vii22(data)[4:6].mean()
    t24 = float(np.mean(load_table("VII-24")["freq_hz"][10:12]))
    t22 = float(load_table("VII-22")["freq_hz"][10])
    print("\nFree-free 1st bending / cantilever 2nd bending (Table VII-1 modes 3-4):\n"
          "| structure | free 1st bending (Hz) | cantilever 2nd bending (Hz) | ratio |\n"
          "|---|---|---|---|\n"
          f"| uniform Euler-Bernoulli beam | | | {euler_bernoulli_ratio():.4f} |\n"
          f"| cmsgen platform, no panels | {free:.3f} | {cant:.3f} | {free / cant:.3f} |\n"
          f"| cmsgen, loaded with the heavy panels (VII-24 modes 11-12) | {heavy:.3f} | "
          f"{cant:.3f} | {heavy / cant:.3f} |\n"
          f"| cmsgen, loaded with the light panels (VII-22 modes 11-12) | {light:.3f} | "
          f"{cant:.3f} | {light / cant:.3f} |\n"
          f"| thesis, heavy panels (VII-24 modes 11-12 / VII-1 modes 3-4) | {t24:.3f} | "
          f"{t1:.3f} | {t24 / t1:.3f} |\n"
          f"| thesis, light panels (VII-22 mode 11 / VII-1 modes 3-4) | {t22:.3f} | "
          f"{t1:.3f} | {t22 / t1:.3f} |", flush=True)


def root_hardware(data: dict) -> None:
    """Point masses on the root-face corners: VII-1 cannot see them; the free tables can."""
    print("\nRoot-face hardware (kg on each of corners 1-4; no refit: VII-1 clamps them):\n"
          "| kg per corner | free 1st bending (Hz) | VII-1 | VII-22 | VII-24 | VII-25 | "
          "VII-31 |\n|---|---|---|---|---|---|---|", flush=True)
    sets = {}
    for kg in (0.0, 5.0, 10.0, 20.0):
        d = with_platform(data, {"root_mass": kg} if kg else {})
        res = score(d)
        cells = [f"{a:.1f} / {b:.1f}" for a, b in res.values()]
        cells.insert(1, "{:.1f} / {:.1f}".format(*errors(loaded_vii22(d), T22)))
        print(f"| {kg:g} | {bare_free(d)[0]:.3f} | " + " | ".join(cells) + " |", flush=True)
        sets[kg] = [set_error(d, spec) for spec in CASE_3_SETS]
    print("\nCase study III mode-set errors, modes 7-30, largest % (thesis 0.28 / 0.28 / "
          "0.42):\n| kg per corner | " + " | ".join(CASE_3_SETS) + " |\n|---|---|---|---|")
    for kg, errs in sets.items():
        print(f"| {kg:g} | " + " | ".join(f"{e:.3f}" for e in errs) + " |", flush=True)


CASE_3_SETS = ("constraint:18", "redundant:24", "loaded:30")
#: the one-element frame refitted to Table VII-1 (600 solutions): D, t (m) per family
ONE_ELEMENT = {"longeron": (0.0384, 0.00172), "batten": (0.0432, 0.00133),
               "diagonal": (0.0381, 0.00200)}


def one_element_sets(data: dict) -> None:
    """Case study III's mode-set errors on the bundled and on the refitted one-element frame."""
    one = with_platform(data, {"subdivisions": 1})
    for family, (d, t) in ONE_ELEMENT.items():
        one["section"][family].update(outer_diameter=d, thickness=t)
    print("\nCase study III mode-set errors, modes 7-30, largest %, by platform reading:\n"
          "| platform | " + " | ".join(CASE_3_SETS) + " |\n|---|---|---|---|")
    for name, d in (("bundled", data), ("one element per member, refitted", one)):
        print(f"| {name} | " + " | ".join(f"{set_error(d, spec):.3f}" for spec in CASE_3_SETS)
              + " |", flush=True)


def set_error(data: dict, spec: str) -> float:
    """Largest |f_CMS − f_FE| / f_FE (%) of modes 7–30 with the platform's set ``spec``."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rep = eig(structure(data), 30, compare_fe=True, mode_sets={"platform": spec})
    cms, fe = np.asarray(rep.cms_hz)[6:30], np.asarray(rep.fe_hz)[6:30]
    return float(np.max(np.abs(100 * (cms - fe) / fe)))


def main() -> None:
    base = tomllib.loads(MODEL.read_text())
    sections = {"--consistency": consistency, "--root": root_hardware,
                "--sets": one_element_sets}
    chosen = [flag for flag in sections if flag in sys.argv] or list(sections)
    for flag in chosen:
        sections[flag](base)


if __name__ == "__main__":
    main()
