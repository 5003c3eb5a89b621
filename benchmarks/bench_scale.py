"""Benchmark: `cmsgen eig --modes 30` against `cmsgen fe-eig --modes 30` from 0.2M to 10M FE DOFs,
each a fresh whole process (issue 18), time and peak memory summed over its process tree.

    python benchmarks/bench_scale.py --cases 0.2M,1M,0.2M-90,1M-90     # a few minutes
    python benchmarks/bench_scale.py --cases 3M,10M                     # long: ~20 GB peak
    python benchmarks/bench_scale.py --report                           # table of all results

Structures (benchmarks/_structures.py): a free spaceframe platform (30 m, constraint set,
18 normal modes) with 8 identical grid panels (6 m × 2 m, 12 fixed-interface modes).

- ``0.2M``, ``1M``, ``3M``: the issue's series, the meshes refined by the number of bays and
  panel cells (1M: platform 276 bays = 200,670 DOFs, panels 178 × 8 cells = 100,686 DOFs each).
- ``10M``: the 3M layout (same bays, same panel cells, so the same structure) with 31 instead
  of 10 beam elements per platform member and 19 instead of 6 per panel member. fe-eig
  cannot hold it in 24 GB (see its memory growth over 0.2M–3M, extrapolated), so its 30
  frequencies are checked against fe-eig of the **3M** case: the two differ only by the
  beam subdivision of members that 10 cubic elements already resolve far above the 30th
  global mode, so the 30 lowest frequencies are mesh-converged (this script checks that on
  the ``0.2M`` layout: ``0.2M-fine`` is its 31/19 refinement, fe-eig on both).
- ``1M-distinct``: the 1M case with every panel its own component (1 mm longer than the
  previous), so 9 components are generated and reduced: the run's memory follows the
  largest component (each FE model released once reduced, cmsgen.synthesis.stream), not
  the sum of the distinct ones.
- ``0.2M-90``, ``1M-90``: one component holding 90 % of the DOFs (a long platform of many
  bays, 8 small panels): the case where CMS has nothing to share.

Each variant runs as ``cmsgen … --json --quiet`` in a fresh process; this script samples
``/proc`` every 50 ms and sums the resident memory of the process and all its descendants
(workers of a Dask ``LocalCluster`` included); the peak RSS of the largest single process
from ``wait4`` bounds the sample from below. When ``cmsgen eig`` has ``--workers`` it is run
with 1 and 2 workers as well as with its default. Results accumulate in
``benchmarks/results/scale.json`` (git-ignored) so sizes can be run separately.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results" / "scale.json"

#: case → generator parameters (platform bays, elements per member; panel cells, elements)
CASES = {
    "0.2M": {"bays": 55, "subdivisions": 10, "panel_nx": 36, "panel_ny": 8, "panel_sub": 6},
    "0.2M-fine": {"bays": 55, "subdivisions": 31, "panel_nx": 36, "panel_ny": 8,
                  "panel_sub": 19},
    "1M": {"bays": 276, "subdivisions": 10, "panel_nx": 178, "panel_ny": 8, "panel_sub": 6},
    "3M": {"bays": 828, "subdivisions": 10, "panel_nx": 534, "panel_ny": 8, "panel_sub": 6},
    "10M": {"bays": 828, "subdivisions": 31, "panel_nx": 534, "panel_ny": 8, "panel_sub": 19},
    "1M-distinct": {"bays": 276, "subdivisions": 10, "panel_nx": 178, "panel_ny": 8,
                    "panel_sub": 6, "distinct": True},
    "0.2M-90": {"bays": 248, "subdivisions": 10, "panel_nx": 4, "panel_ny": 8, "panel_sub": 6},
    "1M-90": {"bays": 1239, "subdivisions": 10, "panel_nx": 22, "panel_ny": 8, "panel_sub": 6},
}
NO_FE = {"10M", "1M-distinct"}   # 10M: beyond what fe-eig can hold in 24 GB; 1M-distinct:
#                                 a memory case (its fe-eig would repeat the 1M one's size)
REFERENCE = {"10M": "3M", "0.2M-fine": "0.2M"}   # same structure, other subdivision
FE_ONLY = {"0.2M-fine"}                          # only there for the convergence check
TOLERANCE_PCT = 0.1


def dofs(case: str) -> tuple[int, int]:
    """(platform, panel) FE DOFs of a case: 6 × nodes of the generators' meshes.

    >>> dofs("1M")
    (200670, 100686)
    """
    p = CASES[case]
    b, s = p["bays"], p["subdivisions"]
    nx, ny, ps = p["panel_nx"], p["panel_ny"], p["panel_sub"]
    platform_nodes = 4 * (b + 1) + (13 * b + 5) * (s - 1)
    panel_nodes = (nx + 1) * (ny + 1) + (nx * (ny + 1) + ny * (nx + 1)) * (ps - 1)
    return 6 * platform_nodes, 6 * panel_nodes


def _children() -> dict[int, list[int]]:
    kids: dict[int, list[int]] = {}
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat", "rb") as f:
                stat = f.read()
        except OSError:
            continue
        ppid = int(stat[stat.rindex(b")") + 2:].split()[1])
        kids.setdefault(ppid, []).append(int(d))
    return kids


def _tree_rss(pid: int) -> int:
    """Resident bytes of ``pid`` and all its descendants (0 for processes gone)."""
    kids, total, todo = _children(), 0, [pid]
    while todo:
        p = todo.pop()
        todo += kids.get(p, [])
        try:
            with open(f"/proc/{p}/statm") as f:
                total += int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
        except (OSError, ValueError, IndexError):
            pass
    return total


def run(args: list[str], env: dict[str, str] | None = None) -> dict:
    """Run ``cmsgen ARGS --json --quiet``: its JSON, wall and CPU seconds, peak tree RSS."""
    cmd = [*_cmsgen(), *args, "--json", "--quiet"]
    load = [round(v, 1) for v in os.getloadavg()]       # other jobs on the machine
    out = tempfile.TemporaryFile()
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=out, stderr=subprocess.PIPE, env=env)
    peak = [0, 0]                                  # bytes, samples
    done = threading.Event()

    def sample() -> None:
        while not done.is_set():
            peak[0] = max(peak[0], _tree_rss(proc.pid))
            peak[1] += 1
            done.wait(0.05)

    th = threading.Thread(target=sample, daemon=True)
    th.start()
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    done.set()
    th.join()
    proc.returncode = os.waitstatus_to_exitcode(status)
    err = proc.stderr.read().decode(errors="replace")
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}): {err[-2000:]}")
    out.seek(0)
    js = json.loads(out.read().decode().strip().splitlines()[-1])
    single = usage.ru_maxrss * 1024
    return {"cmd": cmd[len(_cmsgen()):], "wall_s": wall, "load_average": load,
            "cpu_s": usage.ru_utime + usage.ru_stime, "peak_tree_gb": max(peak[0], single) / 1e9,
            "peak_single_gb": single / 1e9, "samples": peak[1],
            "hz": js.get("cms_hz", js.get("fe_hz")), "dof": js["dof"],
            "timing_s": js.get("timing_s", {})}


def _cmsgen() -> list[str]:
    """The ``cmsgen`` command of this interpreter (the one that imports this cmsgen)."""
    return [sys.executable, "-m", "cmsgen.cli.main"]


def has_workers() -> bool:
    """Whether this cmsgen's ``eig`` takes ``--workers`` (issue 18's Dask runs)."""
    out = subprocess.run([*_cmsgen(), "eig", "--help"], capture_output=True, text=True)
    return "--workers" in out.stdout


def error_pct(hz: list[float], ref: list[float]) -> float:
    """Largest 100 |f − f_ref| / f_ref over the flexible modes (rigid: both 0 Hz).

    >>> error_pct([0.0, 1.001, 2.0], [0.0, 1.0, 2.0])
    0.1
    """
    pairs = [(f, r) for f, r in zip(hz, ref, strict=True) if r > 0.0]
    return round(max(100 * abs(f - r) / r for f, r in pairs), 12)


def measure(case: str, modes: int, results: dict, skip: tuple[str, ...] = (),
            extra_args: tuple[str, ...] = ()) -> None:
    params = CASES[case]
    eig_variants = [("eig", [])]
    if case not in FE_ONLY and has_workers():
        eig_variants += [("eig --workers 1", ["--workers", "1"]),
                         ("eig --workers 2", ["--workers", "2"])]
    with tempfile.TemporaryDirectory() as tmp:
        sys.path.insert(0, str(HERE))
        from _structures import platform_with_panels

        name = "scale_" + case.replace(".", "p").replace("-", "_")   # a C identifier
        path = str(platform_with_panels(Path(tmp), panels=8, name=name, **params))
        entry = results.setdefault(case, {})
        entry.update({"params": params, "dofs": dofs(case),
                      "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()),
                      "machine": machine(), "load_average": os.getloadavg()})
        if case not in NO_FE and "fe-eig" not in skip:
            print(f"[{case}] fe-eig …", flush=True)
            entry["fe-eig"] = run(["fe-eig", path, "--modes", str(modes), *extra_args])
            _save(results, case)
        if case in FE_ONLY or "eig" in skip:
            return
        for label, extra in eig_variants:
            print(f"[{case}] {label} …", flush=True)
            entry[label] = run(["eig", path, "--modes", str(modes), *extra, *extra_args])
            _save(results, case)


def machine() -> str:
    cpu = next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo")
                if ln.startswith("model name")), platform.processor())
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return (f"{cpu}, {os.cpu_count()} cores, {mem:.0f} GiB, Python "
            f"{platform.python_version()}")


def _save(results: dict, case: str) -> None:
    """Write ``results[case]`` into the results file (merged with what other runs of this
    script wrote there since this one started)."""
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    on_disk = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    on_disk[case] = results[case]
    tmp = RESULTS.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(json.dumps(on_disk, indent=1))
    os.replace(tmp, RESULTS)


def report(results: dict) -> None:
    print("| case | FE DOFs (platform + 8 × panel) | variant | wall (s) | CPU (s) | peak RSS, "
          "tree (GB) | wall ratio fe/eig | CPU ratio fe/eig | memory ratio eig/fe | max freq. "
          "diff. (%) | load avg. |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for case in CASES:
        if case not in results:
            continue
        e = results[case]
        plat, panel = e["dofs"]
        total = plat + 8 * panel
        fe = e.get("fe-eig")
        ref_case = REFERENCE.get(case)
        ref = results.get(ref_case, {}).get("fe-eig") if ref_case else fe
        for label in ("fe-eig", "eig", "eig --workers 1", "eig --workers 2"):
            r = e.get(label)
            if r is None:
                continue
            t = c = m = ""
            if fe is not None and label != "fe-eig":
                t = f"{fe['wall_s'] / r['wall_s']:.2f}"
                c = f"{fe['cpu_s'] / r['cpu_s']:.2f}"
                m = f"{r['peak_tree_gb'] / fe['peak_tree_gb']:.2f}"
            if label == "fe-eig":
                d = (f"{error_pct(r['hz'], ref['hz']):.4f} vs {ref_case} fe-eig"
                     if ref_case and ref else "")
            elif ref is not None:
                d = f"{error_pct(r['hz'], ref['hz']):.4f}" + (f" vs {ref_case} fe-eig"
                                                               if ref_case else "")
            else:
                d = "no reference run"
            print(f"| {case} | {total:,} ({plat:,} + 8 × {panel:,}) | `{label}` | "
                  f"{r['wall_s']:.1f} | {r['cpu_s']:.1f} | {r['peak_tree_gb']:.2f} | {t} | {c} "
                  f"| {m} | {d} | {r.get('load_average', ['?'])[0]} |")
    growth = [(sum_dofs(results[c]), results[c]["fe-eig"]["peak_tree_gb"])
              for c in ("0.2M", "1M", "3M") if "fe-eig" in results.get(c, {})]
    if len(growth) >= 2:
        (n0, g0), (n1, g1) = growth[-2], growth[-1]
        slope = (g1 - g0) / (n1 - n0)
        n10 = sum_dofs({"dofs": dofs("10M")})
        est = g1 + slope * (n10 - n1)
        pts = ", ".join(f"{n / 1e6:.2f}M: {g:.2f} GB" for n, g in growth)
        print(f"\nfe-eig peak RSS: {pts}; {slope * 1e6:.2f} GB per million DOFs between the "
              f"last two, so about {est:.0f} GB at {n10 / 1e6:.1f}M DOFs (extrapolated, not "
              "run).")
    for case, r in results.items():
        if "eig" in r and case in NO_FE:
            ok = r["eig"]["peak_tree_gb"] < 24.0
            print(f"{case}: eig peak {r['eig']['peak_tree_gb']:.2f} GB "
                  f"({'within' if ok else 'ABOVE'} 24 GB).")
    for case, r in results.items():
        for label in ("eig", "eig --workers 1", "eig --workers 2"):
            ref_case = REFERENCE.get(case, case)
            ref = results.get(ref_case, {}).get("fe-eig")
            if label in r and ref is not None:
                err = error_pct(r[label]["hz"], ref["hz"])
                if err > TOLERANCE_PCT:
                    print(f"{case} `{label}`: frequencies {err:.3f} % from fe-eig "
                          f"(target {TOLERANCE_PCT} %)")


def sum_dofs(entry: dict) -> int:
    plat, panel = entry["dofs"]
    return plat + 8 * panel


def main() -> None:
    global RESULTS
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--cases", default="0.2M,0.2M-fine,1M,0.2M-90,1M-90",
                   help=f"comma-separated, of {', '.join(CASES)}")
    p.add_argument("--modes", type=int, default=30)
    p.add_argument("--report", action="store_true", help="only print the table")
    p.add_argument("--skip", choices=("fe-eig", "eig"), action="append", default=[],
                   help="do not run this command (repeatable)")
    p.add_argument("--rigid-cutoff", type=float, default=None, metavar="HZ",
                   help="passed to both commands (10M: model D's rigid rows carry round-off "
                        "∝ ‖K‖, beyond the default 0.001 Hz)")
    p.add_argument("--results", default=RESULTS.name,
                   help=f"file in {RESULTS.parent.name}/ to write (the report reads every "
                        "scale*.json there)")
    a = p.parse_args()
    RESULTS = RESULTS.parent / a.results
    results = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    if not a.report:
        for case in a.cases.split(","):
            if case not in CASES:
                raise SystemExit(f"unknown case {case!r}; use {', '.join(CASES)}")
            extra = () if a.rigid_cutoff is None else ("--rigid-cutoff", str(a.rigid_cutoff))
            measure(case, a.modes, results, tuple(a.skip), extra)
    merged: dict = {}
    for f in sorted(RESULTS.parent.glob("scale*.json")):
        for case, entry in json.loads(f.read_text()).items():
            merged.setdefault(case, {}).update(entry)
    report(merged)


if __name__ == "__main__":
    main()
