"""Benchmark: one full `cmsgen eig` (all reductions + synthesis + solve) against one global
`cmsgen fe-eig`, same structure, same number of modes, each in a fresh subprocess (own peak RSS).

    python benchmarks/bench_eig_vs_fe.py [--bays 60] [--subdivisions 10] [--panels 8] [--modes 30]

The structure (benchmarks/_structures.py): a free spaceframe platform with ``panels`` identical
grid panels (≥ 200,000 DOFs with the defaults: platform ≈ 20 %, each panel ≈ 10 % of the DOFs,
the proportions of the thesis's case study VI-2-5-1); platform constraint set (6 per interface
+ 18 normal), panels 12 fixed-interface modes; identical panels are reduced once.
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

RUN = """
import json, resource, sys, time
from cmsgen import api
which, path, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
t0 = time.perf_counter()
if which == "fe":
    rep = api.fe_eig(path, n); hz = rep.result.frequencies_hz.tolist(); dof = rep.global_fe.n_dof
    extra = {"sturm_ok": rep.result.sturm.ok}
else:
    rep = api.eig(path, n); js = rep.to_json(); hz = js["cms_hz"]; dof = js["dof"]["cms"]
    extra = {"timing": js.get("timing_s", {})}
wall = time.perf_counter() - t0
print(json.dumps({"wall": wall, "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
                  / 1024, "hz": hz, "dof": dof, **extra}))
"""


def _run(*args: str) -> dict:
    out = subprocess.run([sys.executable, "-c", RUN, *args], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--bays", type=int, default=60)
    p.add_argument("--subdivisions", type=int, default=10)
    p.add_argument("--panels", type=int, default=8)
    p.add_argument("--modes", type=int, default=30)
    p.add_argument("--panel-nx", type=int, default=40)
    p.add_argument("--panel-ny", type=int, default=8)
    p.add_argument("--panel-sub", type=int, default=6)
    a = p.parse_args()
    sys.path.insert(0, str(HERE))
    import numpy as np

    from _structures import platform_with_panels

    with tempfile.TemporaryDirectory() as tmp:
        path = platform_with_panels(Path(tmp), bays=a.bays, subdivisions=a.subdivisions,
                                    panels=a.panels, panel_nx=a.panel_nx,
                                    panel_ny=a.panel_ny, panel_sub=a.panel_sub)
        fe = _run("fe", str(path), str(a.modes))
        cms = _run("cms", str(path), str(a.modes))
    f_fe, f_cms = np.array(fe["hz"][6:]), np.array(cms["hz"][6:])
    err = 100 * np.abs(f_cms - f_fe) / f_fe
    print(f"## eig (CMS) vs fe-eig ({time.strftime('%Y-%m-%d')}, {platform.node()}, "
          f"{platform.machine()}, Python {platform.python_version()})\n")
    print(f"Free spaceframe platform ({a.bays} bays, {a.subdivisions} elements per member) + "
          f"{a.panels} identical grid panels: {fe['dof']} FE DOFs, {cms['dof']} CMS DOFs; "
          f"{a.modes} modes.\n")
    print("| variant | wall time (s) | peak RSS (MB) | time ratio | memory ratio |")
    print("|---|---|---|---|---|")
    print(f"| `cmsgen fe-eig` (baseline: build, assemble, Lanczos, Sturm) | {fe['wall']:.2f} | "
          f"{fe['rss_mb']:.0f} | 1.00 | 1.00 |")
    print(f"| `cmsgen eig` (build, reductions, synthesis, solve) | {cms['wall']:.2f} | "
          f"{cms['rss_mb']:.0f} | {cms['wall'] / fe['wall']:.2f} | "
          f"{cms['rss_mb'] / fe['rss_mb']:.2f} |")
    print(f"\nCMS stages (s): {json.dumps(cms.get('timing', {}))}. Frequency error of the "
          f"CMS model on the {f_fe.size} flexible modes: max {err.max():.3f} %, median "
          f"{np.median(err):.3f} %.")


if __name__ == "__main__":
    main()
