"""Search for a platform-with-panels design meeting 0.3 % on modes 7-36 (docs/case-study-3.md).

Run: ``python docs/scripts/design_search.py [LOG.jsonl]`` (differential evolution, about an
hour on 2 cores; every candidate is appended to the log as one JSON line). Each candidate is
the thesis's two-panel ``models/platform_two_panels.toml`` with braced stations and
eight changes:

- per family (longerons, battens, diagonals): the tube diameter scaled at the same area, then
  the wall thickness scaled (area, mass and EA with it);
- the panels' mass (A, Iy, Iz, J together: the Table VII-20 spectrum is unchanged);
- the panels' length L, with the bending radius of gyration scaled by L² and the torsion
  constant by L², so that the first bending (1.6217 Hz) and torsion (131.33 Hz) stay put
  while the axial mode, sqrt(E/rho) / 4L, rises.

Objective: the larger of the maximum errors of the constraint (12 + 18) and redundant (6 + 24)
sets on modes 7-36, each against the candidate's own global FE model; penalties keep the free-
and fixed-interface sets above 25 % (the pattern of Tables VII-26 and VII-27) and the platform
below 300 kg (the thesis's platform mass). ``case_study_3.searched_design`` is its best result.
"""

from __future__ import annotations

import copy
import json
import sys
import tomllib
from pathlib import Path

import numpy as np
from case_study_3 import MODELS, cms, percent, same_area
from scipy.optimize import differential_evolution

from cmsgen.analysis.eigen import eigensolve
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.model.loader import parse_structure

FAMILIES = ("longeron", "batten", "diagonal")
L0 = 6.0964                                   # bundled panel length (m)
BOUNDS = ([(np.log(0.8), np.log(2.5))] * 3 + [(np.log(0.5), np.log(4.0))] * 3
          + [(np.log(0.5), np.log(2.5)), (3.5, 6.1)])


def candidate(base: dict, x: np.ndarray) -> dict:
    """The design of parameter vector ``x`` (8,): log diameter factors, log thickness factors,
    log panel-mass factor, panel length (m)."""
    d = copy.deepcopy(base)
    d["component"]["platform"]["fe"]["section_diagonals"] = True
    for i, fam in enumerate(FAMILIES):
        sec = d["section"][fam]
        sec["thickness"] *= float(np.exp(x[3 + i]))
        same_area(sec, float(np.exp(x[i])))
    sec, r = d["section"]["panel"], float(x[7]) / L0
    area = sec["A"] * float(np.exp(x[6])) / r                 # mass x exp(x6) at length x7
    inertia = sec["Iy"] / sec["A"] * r ** 4 * area            # radius of gyration x r^2
    sec.update(A=area, Iy=inertia, Iz=inertia, J=2.0 * inertia * r ** 2)
    d["component"]["panel"]["fe"]["length"] = float(x[7])
    return d


def score(base: dict, x: np.ndarray, log) -> float:
    s = parse_structure(candidate(base, x), MODELS)
    g = assemble_global(s)
    mass = float(g.instance_models["platform"].mass[0::6][:, 0::6].sum())
    fe = eigensolve(g.stiffness, g.mass, 36).frequencies_hz
    err = {st: float(np.nanmax(np.abs(percent(cms(s, st, n), fe)[6:36])))
           for st, n in (("constraint", 18), ("redundant", 24), ("free", 30), ("fixed", 30))}
    log.write(json.dumps({"x": [float(v) for v in x], "mass": mass, **err}) + "\n")
    log.flush()
    return (max(err["constraint"], err["redundant"])
            + 0.1 * max(0.0, 25.0 - min(err["free"], err["fixed"]))
            + 0.05 * max(0.0, mass - 300.0))


def main() -> None:
    base = tomllib.loads((MODELS / "platform_two_panels.toml").read_text())
    path = Path(sys.argv[1] if len(sys.argv) > 1 else "design_search.jsonl")
    with path.open("a") as log:
        res = differential_evolution(lambda x: score(base, x, log), BOUNDS, seed=2,
                                     popsize=10, maxiter=60, polish=False, init="sobol")
    print(json.dumps({"x": res.x.tolist(), "objective": res.fun}))


if __name__ == "__main__":
    main()
