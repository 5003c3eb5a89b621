"""Benchmark: building and linearising the symbolic model of each bundled structure.

Baseline: the model-D synthesis of the same structure (same mode sets, shared cache, so
both times exclude the component reductions). Prints absolute times and the ratio.
Run: /work/venv/bin/python benchmarks/symbolic_build.py
"""

from __future__ import annotations

import time
from pathlib import Path

from cmsgen.model.loader import load_structure
from cmsgen.modes import ModeSetCache
from cmsgen.symbolic.lagrange import build_model
from cmsgen.symbolic.linearise import linearise
from cmsgen.symbolic.methods import lumped_linear_model
from cmsgen.symbolic.structure import structure_bodies
from cmsgen.synthesis import synthesise

MODELS = Path(__file__).resolve().parents[1] / "models"
FILES = ["platform_with_panels.toml", "spaceframe_cantilever.toml", "timoshenko_beam.toml",
         "imported_frame/imported_frame.toml"]


def _best(f, repeat: int = 3) -> float:
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    print(f"{'model':<24} {'n_q':>4} {'model D':>9} {'bodies':>9} {'build':>9} "
          f"{'linearise':>9} {'method I':>9} {'III/D':>7}")
    for name in FILES:
        s = load_structure(MODELS / name)
        cache = ModeSetCache()
        synthesise(s, cache=cache)                      # fill the cache: reductions excluded
        t_d = _best(lambda s=s, c=cache: synthesise(s, cache=c))
        t_b = _best(lambda s=s, c=cache: structure_bodies(s, cache=c))
        bodies = list(structure_bodies(s, cache=cache).bodies)
        t_m = _best(lambda b=bodies: build_model(b), 1)
        model = build_model(bodies)
        t_l = _best(lambda m=model: linearise(m))
        t_1 = _best(lambda s=s, c=cache: lumped_linear_model(s, "I", {}, cache=c))
        total = t_b + t_m + t_l
        print(f"{name.split('/')[-1]:<24} {model.n_q:>4} {t_d:>8.3f}s {t_b:>8.3f}s "
              f"{t_m:>8.3f}s {t_l:>8.3f}s {t_1:>8.3f}s {total / t_d:>7.1f}")


if __name__ == "__main__":
    main()
