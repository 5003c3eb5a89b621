"""Readings of chapter VII's platform and attachment tried against Tables VII-1, 24, 25, 31.

Run: ``python docs/scripts/readings.py [--quick] [--platforms] [--maxfev N] [--skip K]
[--only NAME]`` (about an hour on one busy core; ``--quick`` skips
the member-size refits, a minute; ``--platforms`` runs only them, ``--maxfev`` caps each
refit (default 240 solutions), ``--skip K`` skips the first K platform readings, ``--only``
runs the one platform reading whose name starts with NAME). Results:
``models/thesis/README.md``.

Two families of readings, each one a change of ``models/thesis/case_study_3.toml``:

- *attachment*: the two panels on the corner pair (top: 4 s + 4 / 4 s + 3, bottom:
  4 s + 1 / 4 s + 2) of every station s = 0 … 20 — every numbering scheme that puts the
  thesis's "node 71" on a station corner is one of these — on the bundled platform;
- *platform*: a structural reading of the space frame the text leaves open (bay count,
  diagonal pattern, cross-section bracing, elements per member), each **refitted** first:
  the six tube sizes (diameter, wall of the longerons, battens, diagonals; D/t within 15–50,
  mass ≤ 300 kg, the thesis's bound) by Nelder–Mead on Table VII-1 modes 1–30, so every
  reading is judged on its best cantilever spectrum, not on the bundled sizes; then the
  panels on node 71's station (station 17, or the corner nearest x = 25.5 m when a frame
  has fewer stations).

Each reading is scored on four FE spectra, largest and rms error in %:
VII-1 (root clamped, no panels, modes 1–30), VII-24 (free platform loaded with the panels'
rigid inertia, modes 7–30 but the blank 22: platform and attachment only), VII-25 (free,
flexible panels, modes 7–30) and VII-31 (clamped at the tip face 81–84, modes 1–30).
No number the thesis fixes is changed (E, rho, nu, 30 x 1.5 x 1.5 m, panels of Table VII-20).

What no refit can reach: ``docs/scripts/platform_limits.py``.
"""

from __future__ import annotations

import copy
import sys
import tomllib
import warnings
from pathlib import Path

import numpy as np
import scipy.optimize as so

from cmsgen.api.fe import fe_eig
from cmsgen.api.modes import component_modes
from cmsgen.fe.generators.spaceframe_layout import spaceframe_layout
from cmsgen.fe.rigid import rigid_body_mass
from cmsgen.model.components import build_components
from cmsgen.model.loader import parse_structure

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "models" / "thesis" / "case_study_3.toml"
sys.path.insert(0, str(ROOT / "tests"))
from thesis_tables import load_table  # noqa: E402

FAMILIES = ("longeron", "batten", "diagonal")
T1 = load_table("VII-1")["freq_hz"][:30]
T24 = load_table("VII-24")["freq_hz"][6:30]
T25 = load_table("VII-25")["freq_hz"][6:30]
T31 = load_table("VII-31")["fem_hz"][:30]
ROOT_FACE = (1, 2, 3, 4)
#: platform readings: name -> changes of ``component.platform.fe``
PLATFORMS = {
    "20 bays, alternating diagonals, unbraced, 3 elements per member (bundled)": {},
    "parallel diagonals": {"diagonal_pattern": "parallel"},
    "braced stations (section diagonals)": {"section_diagonals": True},
    "members in 1 element": {"subdivisions": 1},
    "15 bays of 2 m": {"bays": 15},
    "30 bays of 1 m": {"bays": 30},
    "30 bays of 1 m, members in 1 element": {"bays": 30, "subdivisions": 1},
    "30 bays of 1 m, members in 2 elements": {"bays": 30, "subdivisions": 2},
    "1 kg of joint hardware on each of the 84 corners (300 kg with the tubes)": {"joint_mass": 1.0},
    "0.5 kg of joint hardware on each corner": {"joint_mass": 0.5},
    "members in 1 element and 1 kg of joint hardware on each corner":
        {"subdivisions": 1, "joint_mass": 1.0},
    "members in 1 element, parallel diagonals":
        {"subdivisions": 1, "diagonal_pattern": "parallel"},
    "members in 1 element, braced stations": {"subdivisions": 1, "section_diagonals": True},
    "members in 1 element, 0.5 kg of joint hardware on each corner":
        {"subdivisions": 1, "joint_mass": 0.5},
}


def with_platform(data: dict, change: dict) -> dict:
    """``data`` with the platform reading ``change``: keys of ``component.platform.fe``,
    ``joint_mass`` (kg), a point mass on every corner node (the thesis's "control
    hardware", within its 300 kg), and ``root_mass`` (kg), one on each root-face corner."""
    d = copy.deepcopy(data)
    change = dict(change)
    joint = change.pop("joint_mass", 0.0)
    root = change.pop("root_mass", 0.0)
    d["component"]["platform"]["fe"].update(change)
    b = d["component"]["platform"]["fe"]["bays"]
    masses = {n: joint for n in range(1, 4 * b + 5)} if joint else {}
    for n in ROOT_FACE if root else ():
        masses[n] = masses.get(n, 0.0) + root
    if masses:
        d["payload"] = [{"name": f"joint_{n}", "instance": "platform", "node": n,
                         "mass": m} for n, m in masses.items()]
    return d


def errors(f: np.ndarray, ref: np.ndarray) -> tuple[float, float]:
    """Largest and rms of 100 (f − ref) / ref over the finite entries of ``ref``."""
    keep = np.isfinite(ref)
    e = 100 * (f[keep] - ref[keep]) / ref[keep]
    return float(np.abs(e).max()), float(np.sqrt(np.mean(e ** 2)))


def structure(data: dict, *, panels: bool = True, clamp: list[int] | None = None):
    d = copy.deepcopy(data)
    if not panels:
        d.pop("attach")
        d["component"].pop("panel")
    d.pop("boundary", None)
    if clamp:
        d["boundary"] = {"clamped": clamp}
    return parse_structure(d, MODEL.parent, MODEL)


def solve(s, n: int) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fe_eig(s, n).result.frequencies_hz


def attach_nodes(data: dict, station: int, face: str = "top") -> tuple[int, int]:
    b = data["component"]["platform"]["fe"]["bays"]
    s = min(station, b)
    return (4 * s + 4, 4 * s + 3) if face == "top" else (4 * s + 1, 4 * s + 2)


def with_attach(data: dict, nodes: tuple[int, int], mass: float = 1.0) -> dict:
    d = copy.deepcopy(data)
    d["attach"][0]["parent_node"], d["attach"][1]["parent_node"] = nodes
    for key in ("A", "Iy", "Iz", "J"):
        d["section"]["panel"][key] *= mass
    return d


def score(data: dict) -> dict[str, tuple[float, float]]:
    """The four spectra's (largest, rms) errors of one reading."""
    b = data["component"]["platform"]["fe"]["bays"]
    tip = [4 * b + c for c in (1, 2, 3, 4)]
    free = structure(data)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        loaded = np.asarray(component_modes(free, "platform", "loaded", 24).sets["loaded"])
    return {"VII-1": errors(solve(structure(data, panels=False, clamp=[1, 2, 3, 4]), 30), T1),
            "VII-24": errors(loaded[:24], T24),
            "VII-25": errors(solve(free, 30)[6:30], T25),
            "VII-31": errors(solve(structure(data, clamp=tip), 30), T31)}


def platform_mass(data: dict) -> float:
    s = structure(data, panels=False)
    fe = build_components(s)["platform"]
    return float(rigid_body_mass(fe.mass, fe.coords)[0, 0])


def family_lengths(data: dict) -> np.ndarray:
    """Total member length (m) of the longerons, battens, diagonals (cross-members: battens)."""
    fe = data["component"]["platform"]["fe"]
    lay = spaceframe_layout(fe["length"], fe["width"], fe["height"], fe["bays"],
                            subdivisions=fe.get("subdivisions", 1),
                            diagonal_pattern=fe.get("diagonal_pattern", "alternating"),
                            section_diagonals=fe.get("section_diagonals", False),
                            centre_nodes=fe.get("centre_nodes", "none"))
    a = lay.elements
    length = np.linalg.norm(lay.coords[a[:, 1]] - lay.coords[a[:, 0]], axis=1)
    fam = np.where(lay.family == 3, 1, lay.family)
    return np.bincount(fam, weights=length, minlength=3)


def refit(data: dict, maxfev: int = 240) -> dict:
    """The reading's tube sizes by Nelder–Mead on log(f / f_VII-1), modes 1–30 (rms + the
    largest / 4, so that the 2 % target's worst mode weighs), D/t in 15–50, mass ≤ 300 kg."""
    d = copy.deepcopy(data)
    lengths, rho = family_lengths(d), d["material"]["aluminium"]["rho"]
    x0 = np.log([d["section"][f][k] for f in FAMILIES for k in ("outer_diameter", "thickness")])

    def put(x: np.ndarray) -> None:
        for i, f in enumerate(FAMILIES):
            d["section"][f].update(outer_diameter=float(np.exp(x[2 * i])),
                                   thickness=float(np.exp(x[2 * i + 1])))

    def objective(x: np.ndarray) -> float:
        put(x)
        ratio = np.exp(x[0::2] - x[1::2])
        pen = 10 * float(np.sum(np.clip(np.log(ratio / 50), 0, None) ** 2
                                + np.clip(np.log(15 / ratio), 0, None) ** 2))
        area = np.pi * np.exp(x[1::2]) * (np.exp(x[0::2]) - np.exp(x[1::2]))
        joints = sum(p["mass"] for p in d.get("payload", ()))
        pen += 10 * max(0.0, np.log((rho * float(area @ lengths) + joints) / 300.0)) ** 2
        e = np.log(solve(structure(d, panels=False, clamp=[1, 2, 3, 4]), 30) / T1)
        return float(np.sqrt(np.mean(e ** 2)) + 0.25 * np.abs(e).max()) + pen

    r = so.minimize(objective, x0, method="Nelder-Mead",
                    options={"maxfev": maxfev, "xatol": 1e-3, "fatol": 1e-6})
    put(r.x)
    return d


def row(name: str, res: dict[str, tuple[float, float]], extra: str = "") -> str:
    cells = " | ".join(f"{a:.1f} / {b:.1f}" for a, b in res.values())
    return f"| {name} | {extra} | {cells} |"


def main() -> None:
    base = tomllib.loads(MODEL.read_text())
    head = "| reading | note | " + " | ".join(f"{t} max / rms %" for t in
                                           ("VII-1", "VII-24", "VII-25", "VII-31")) + " |"
    print("Attachment readings (bundled platform):\n" + head + "\n|---|---|---|---|---|---|")
    for s in range(21) if "--platforms" not in sys.argv else ():
        d = with_attach(base, attach_nodes(base, s))
        print(row(f"station {s} top {attach_nodes(base, s)}", score(d)), flush=True)
    for m in (0.5, 1.5, 2.0) if "--platforms" not in sys.argv else ():
        d = with_attach(base, (72, 71), m)
        print(row("station 17 top (72, 71)", score(d), f"panel mass x {m}"), flush=True)
    if "--quick" in sys.argv:
        return
    maxfev = int(sys.argv[sys.argv.index("--maxfev") + 1]) if "--maxfev" in sys.argv else 240
    print("\nPlatform readings (each refitted to Table VII-1, panels on node 71's station):\n"
          + head + "\n|---|---|---|---|---|---|")
    skip = int(sys.argv[sys.argv.index("--skip") + 1]) if "--skip" in sys.argv else 0
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else ""
    for name, change in list(PLATFORMS.items())[skip:]:
        if not name.startswith(only):
            continue
        d = refit(with_platform(base, change), maxfev)
        b = d["component"]["platform"]["fe"]["bays"]
        d = with_attach(d, attach_nodes(d, round(17 * b / 20)))
        sizes = ", ".join(f"{f} {1e3 * d['section'][f]['outer_diameter']:.1f}x"
                          f"{1e3 * d['section'][f]['thickness']:.2f}" for f in FAMILIES)
        print(row(name, score(d), f"{platform_mass(d):.0f} kg of tubes; {sizes} mm"), flush=True)


if __name__ == "__main__":
    main()
