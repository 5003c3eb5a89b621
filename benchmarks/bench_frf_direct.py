"""Benchmark: the global direct FRF of ``cmsgen frf --compare-fe``, before and after issue 14.

    python benchmarks/bench_frf_direct.py [--points 400] [--busy 0]

The bundled 4,062-DOF ``models/platform_with_panels.toml``, force ``panel_left:25:uz``,
response ``platform:41:uz``, 0.1–20 Hz. Each variant runs in its own process and times the
global FE part only (assembly + every frequency):

* before (baseline): one ``splu`` per frequency with SciPy's defaults (COLAMD ordering,
  partial pivoting), BLAS threads as OpenBLAS chooses — the code before issue 14 — and the
  same with ``OPENBLAS_NUM_THREADS=1`` (what the threads alone cost);
* after: ``cmsgen frf … --compare-fe`` (its ``timing_s["fe"]``): symmetric mode on one
  minimum-degree ordering, one BLAS thread, frequency blocks as tasks (``--workers``).

Both responses are compared (largest difference relative to the peak). ``--busy K`` spins K
processes meanwhile.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "models" / "platform_with_panels.toml"

BEFORE = """
import json, sys, time
import numpy as np, scipy.sparse as sp, scipy.sparse.linalg as spla
from cmsgen.api.frf import parse_force
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.model.loader import load_structure, parse_dof_address
path, points = sys.argv[1], int(sys.argv[2])
t0 = time.perf_counter()
g = assemble_global(load_structure(path))
f = g.selector(parse_force("panel_left:25:uz").dof, "--force").toarray().ravel() + 0j
c = g.selector(parse_dof_address("platform:41:uz", "--response"), "--response")
base = (g.stiffness + 1j * g.structural).astype(complex)
out = []
for w in 2 * np.pi * np.linspace(0.1, 20.0, points):
    z = base + (1j * w) * g.viscous - (w * w) * g.mass
    out.append((c @ spla.splu(sp.csc_matrix(z)).solve(f))[0])
out = np.array(out)
print(json.dumps({"fe": time.perf_counter() - t0, "real": out.real.tolist(),
                  "imag": out.imag.tolist()}))
"""


def _before(points: int, single: bool = False) -> dict:
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if single:
        env["OPENBLAS_NUM_THREADS"] = "1"
    out = subprocess.run([sys.executable, "-c", BEFORE, str(MODEL), str(points)],
                         capture_output=True, text=True, check=True, env=env)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _after(points: int, threads: str | None) -> dict:
    cmd = [sys.executable, "-m", "cmsgen.cli.main", "frf", str(MODEL), "--force",
           "panel_left:25:uz", "--response", "platform:41:uz", "--fmin", "0.1", "--fmax",
           "20", "--points", str(points), "--compare-fe", "--json", "--quiet"]
    if threads:
        cmd += ["--threads", threads]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True)
    js = json.loads(out.stdout)
    r = js["responses"][0]
    return {"fe": js["timing_s"]["fe"], "real": r["fe_real"], "imag": r["fe_imag"]}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--points", type=int, default=400)
    p.add_argument("--busy", type=int, default=0)
    a = p.parse_args()
    import numpy as np

    busy = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
            for _ in range(a.busy)]
    try:
        before = _before(a.points)
        before_1 = _before(a.points, single=True)
        after = {"default": _after(a.points, None), "1": _after(a.points, "1")}
    finally:
        for b in busy:
            b.kill()
            b.wait()
    ref = np.array(before["real"]) + 1j * np.array(before["imag"])
    print(f"## Direct FRF, global FE ({time.strftime('%Y-%m-%d %H:%M')}, {platform.machine()}, "
          f"{os.cpu_count()} cores, Python {platform.python_version()})\n")
    print(f"`{MODEL.name}` (4,062 DOFs), {a.points} frequencies, {a.busy} busy processes.\n")
    print("| variant | FE time (s) | ratio | max difference / peak |")
    print("|---|---|---|---|")
    print(f"| before: `splu` per frequency, SciPy defaults (baseline) | {before['fe']:.2f} | "
          "1.00 | — |")
    x1 = np.array(before_1["real"]) + 1j * np.array(before_1["imag"])
    print(f"| before, with `OPENBLAS_NUM_THREADS=1` | {before_1['fe']:.2f} | "
          f"{before_1['fe'] / before['fe']:.3f} | "
          f"{np.max(np.abs(x1 - ref)) / np.max(np.abs(ref)):.1e} |")
    for name, r in after.items():
        x = np.array(r["real"]) + 1j * np.array(r["imag"])
        diff = np.max(np.abs(x - ref)) / np.max(np.abs(ref))
        opt = "" if name == "default" else f" --threads {name}"
        print(f"| after: `cmsgen frf --compare-fe{opt}` | {r['fe']:.2f} | "
              f"{r['fe'] / before['fe']:.3f} | {diff:.1e} |")


if __name__ == "__main__":
    main()
