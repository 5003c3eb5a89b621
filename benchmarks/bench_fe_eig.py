"""Benchmark: `cmsgen fe-eig` against plain `scipy.sparse.linalg.eigsh` on the same matrices.

Each variant runs in a fresh subprocess so its peak resident memory is its own. Usage:

    python benchmarks/bench_fe_eig.py [--bays 200] [--subdivisions 10] [--panels 8] [--modes 30]

Prints a markdown table (wall time, peak RSS, the ratio cmsgen / eigsh) with machine and date.
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent

CMSGEN = """
import json, resource, sys, time
from cmsgen import api
import scipy.sparse as sp
t0 = time.perf_counter()
rep = api.fe_eig(sys.argv[1], int(sys.argv[2]))
wall = time.perf_counter() - t0
g = rep.global_fe
sp.save_npz(sys.argv[3] + "_K.npz", g.stiffness); sp.save_npz(sys.argv[3] + "_M.npz", g.mass)
print(json.dumps({"wall": wall, "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
                  / 1024, "dof": g.n_dof, "hz": rep.result.frequencies_hz.tolist(),
                  "sturm_ok": rep.result.sturm.ok, "timing": rep.timing_s}))
"""

EIGSH = """
import json, resource, sys, time
import numpy as np, scipy.sparse as sp, scipy.sparse.linalg as spla
K = sp.load_npz(sys.argv[1] + "_K.npz").tocsc(); M = sp.load_npz(sys.argv[1] + "_M.npz").tocsc()
n = int(sys.argv[2])
t0 = time.perf_counter()
lam = spla.eigsh(K, k=n, M=M, sigma=-1.0, which="LM", return_eigenvectors=True)[0]
wall = time.perf_counter() - t0
print(json.dumps({"wall": wall, "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
                  / 1024, "hz": (np.sqrt(np.clip(np.sort(lam), 0, None)) / 2 / np.pi).tolist()}))
"""


def _run(code: str, *args: str) -> dict:
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--bays", type=int, default=200)
    p.add_argument("--subdivisions", type=int, default=10)
    p.add_argument("--panels", type=int, default=8)
    p.add_argument("--modes", type=int, default=30)
    a = p.parse_args()
    sys.path.insert(0, str(HERE))
    from _structures import platform_with_panels

    with tempfile.TemporaryDirectory() as tmp:
        path = platform_with_panels(Path(tmp), bays=a.bays, subdivisions=a.subdivisions,
                                    panels=a.panels)
        t = time.perf_counter()
        c = _run(CMSGEN, str(path), str(a.modes), str(Path(tmp) / "m"))
        e = _run(EIGSH, str(Path(tmp) / "m"), str(a.modes))
        total = time.perf_counter() - t
    import numpy as np

    diff = float(np.max(np.abs(np.array(c["hz"][6:]) - np.array(e["hz"][6:]))
                        / np.array(c["hz"][6:])))
    print(f"## fe-eig vs plain eigsh ({time.strftime('%Y-%m-%d')}, {platform.node()}, "
          f"{platform.processor() or platform.machine()}, Python {platform.python_version()})\n")
    print(f"Structure: free spaceframe platform ({a.bays} bays, {a.subdivisions} elements per "
          f"member) + {a.panels} grid panels: {c['dof']} DOFs; {a.modes} modes.\n")
    print("| variant | wall time (s) | peak RSS (MB) | time ratio | memory ratio |")
    print("|---|---|---|---|---|")
    print(f"| plain `eigsh` (shift-invert, baseline; matrices given) | {e['wall']:.2f} | "
          f"{e['rss_mb']:.0f} | 1.00 | 1.00 |")
    print(f"| `cmsgen fe-eig` (build FE + assemble + Lanczos + Sturm check) | {c['wall']:.2f} | "
          f"{c['rss_mb']:.0f} | {c['wall'] / e['wall']:.2f} | {c['rss_mb'] / e['rss_mb']:.2f} |")
    print(f"\ncmsgen stages (s): {json.dumps(c['timing'])}; Sturm check ok: {c['sturm_ok']}; "
          f"max relative frequency difference (flexible modes): {diff:.1e}; "
          f"benchmark wall {total:.0f} s.")


if __name__ == "__main__":
    main()
