"""Benchmark: `cmsgen eig` with its component reductions in this process (``--workers 1``)
against a 2-process local Dask cluster (``--workers 2``), same structure, each a fresh
`cmsgen` process; wall time and memory of the whole process tree (cmsgen and its workers).

    python benchmarks/bench_cluster.py [--bays 137] [--panel-nx 88] [--panels 8] [--modes 30]

The structure (benchmarks/_structures.py): a free spaceframe platform and ``panels`` identical
grid panels (defaults: about 500,000 FE DOFs, platform ≈ 100,000, each panel ≈ 50,000); two
distinct reductions (platform, panel), so two workers can at best hide the shorter one.

Memory and CPU: every 0.05 s the resident set and CPU time of each process of the tree are
read from /proc; the table gives the peak of their sum, the sum of each process's own peak
(VmHWM) and the CPU seconds of all of them (up to their last sample), which a busy machine
changes less than the wall time.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def _status(pid: int) -> dict[str, int]:
    out = {}
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith(("VmRSS:", "VmHWM:")):
                out[line.split(":")[0]] = int(line.split()[1])      # kB
    except OSError:
        pass
    return out


def _cpu_s(pid: int) -> float:
    """User + system CPU seconds of ``pid`` so far (its own threads, not its children)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _tree(root: int) -> list[int]:
    parents: dict[int, int] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                parents[int(entry.name)] = int(
                    (entry / "stat").read_text().rsplit(")", 1)[1].split()[1])
            except OSError:
                continue
    out, todo = [], [root]
    while todo:
        pid = todo.pop()
        out.append(pid)
        todo += [c for c, p in parents.items() if p == pid]
    return out


def run(argv: list[str]) -> dict:
    """Run ``argv`` (a cmsgen command with --json); wall time, memory, its JSON."""
    t0 = time.perf_counter()
    p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    hwm: dict[int, int] = {}
    cpu: dict[int, float] = {}
    peak_sum = 0
    while p.poll() is None:
        now = 0
        for pid in _tree(p.pid):
            st = _status(pid)
            now += st.get("VmRSS", 0)
            hwm[pid] = max(hwm.get(pid, 0), st.get("VmHWM", 0))
            cpu[pid] = max(cpu.get(pid, 0.0), _cpu_s(pid))
        peak_sum = max(peak_sum, now)
        time.sleep(0.05)
    out, err = p.communicate()
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"{' '.join(argv)}: exit {p.returncode}: {err}")
    return {"wall": wall, "peak_sum_mb": peak_sum / 1024, "hwm_sum_mb": sum(hwm.values()) / 1024,
            "processes": len(hwm), "cpu_s": sum(cpu.values()), "json": json.loads(out)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--bays", type=int, default=137)
    p.add_argument("--subdivisions", type=int, default=10)
    p.add_argument("--panels", type=int, default=8)
    p.add_argument("--panel-nx", type=int, default=88)
    p.add_argument("--panel-ny", type=int, default=8)
    p.add_argument("--panel-sub", type=int, default=6)
    p.add_argument("--modes", type=int, default=30)
    p.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    p.add_argument("--repeat", type=int, default=1,
                   help="runs of each worker count, alternating; the fastest is reported")
    a = p.parse_args()
    sys.path.insert(0, str(HERE))
    import numpy as np

    from _structures import platform_with_panels

    exe = [sys.executable, "-m", "cmsgen.cli.main"]
    rows = {}
    with tempfile.TemporaryDirectory() as tmp:
        path = platform_with_panels(Path(tmp), bays=a.bays, subdivisions=a.subdivisions,
                                    panels=a.panels, panel_nx=a.panel_nx,
                                    panel_ny=a.panel_ny, panel_sub=a.panel_sub)
        env_note = os.environ.get("OPENBLAS_NUM_THREADS", "unset")
        for _ in range(a.repeat):
            for n in a.workers:
                r = run([*exe, "eig", str(path), "--modes", str(a.modes), "--json", "--quiet",
                         "--workers", str(n)])
                r["walls"] = [*rows.get(n, {}).get("walls", []), r["wall"]]
                if n not in rows or r["wall"] < rows[n]["wall"]:
                    rows[n] = r
                else:
                    rows[n]["walls"] = r["walls"]
    base = rows[a.workers[0]]
    hz0 = np.array(base["json"]["cms_hz"])
    print(f"## eig on a local Dask cluster ({time.strftime('%Y-%m-%d')}, {platform.node()}, "
          f"{platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}, OPENBLAS_NUM_THREADS {env_note})\n")
    print(f"Platform ({a.bays} bays) + {a.panels} identical panels ({a.panel_nx} × "
          f"{a.panel_ny}, {a.panel_sub} elements per member); {a.modes} modes.\n")
    print("| `--workers` | processes | wall time (s), best | all runs (s) | CPU (s) | "
          "peak Σ RSS (MB) | Σ peak RSS (MB) | time ratio | max rel. freq. difference |")
    print("|---|---|---|---|---|---|---|---|---|")
    for n, r in rows.items():
        hz = np.array(r["json"]["cms_hz"])
        rel = np.max(np.abs(hz - hz0) / np.maximum(np.abs(hz0), 1e-300))
        walls = ", ".join(f"{w:.1f}" for w in r["walls"])
        print(f"| {n} | {r['processes']} | {r['wall']:.2f} | {walls} | {r['cpu_s']:.1f} | "
              f"{r['peak_sum_mb']:.0f} | "
              f"{r['hwm_sum_mb']:.0f} | {r['wall'] / base['wall']:.2f} | {rel:.1e} |")
    print("\nCMS stages (s): " + "; ".join(f"--workers {n}: {json.dumps(r['json']['timing_s'])}"
                                          for n, r in rows.items()))


if __name__ == "__main__":
    main()
