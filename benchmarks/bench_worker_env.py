"""Benchmark: one component's reduction and projection in the cmsgen process, in a Dask worker
started with Dask's own environment, and in one started with cmsgen's
(:func:`cmsgen.runtime.dask_client.worker_environ`: no ``MALLOC_TRIM_THRESHOLD_``).

    python benchmarks/bench_worker_env.py [--bays 276] [--repeat 2]

The component is the free spaceframe platform of ``benchmarks/_structures.py`` (276 bays:
200,670 DOFs, the 1M case's platform, constraint set with 18 normal modes and its 8 panel
junctions), reduced by :func:`cmsgen.synthesis.distributed.reduce_group` on one BLAS thread
after its FE model and survey are built in the same process (not timed). Each variant is a
fresh process (a one-worker ``LocalCluster`` for the Dask ones); the times are the
reductions of ``--repeat`` repetitions, and the ratio is against this process's best.
"""

from __future__ import annotations

import argparse
import logging
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def reduce_platform(path: str, repeat: int) -> list[float]:
    """Seconds of each of ``repeat`` reductions of the platform of the structure at ``path``."""
    from cmsgen.assembly.placement import place_instances
    from cmsgen.model.loader import load_structure
    from cmsgen.runtime import threads
    from cmsgen.synthesis import distributed as d
    from cmsgen.synthesis.modesets import instance_interfaces

    threads.configure(1)
    s = load_structure(path)
    names = list(dict.fromkeys(s.component_of(i).name for i in s.instances))
    fes = {n: d._build(s, n, None) for n in names}
    surveys = {n: d.survey(s, n, fes[n]) for n in names}
    nodes, rigid = {}, {}
    for sv in surveys.values():
        for inst in sv.rigid:
            nodes[inst], rigid[inst] = sv.nodes.get(inst, sv.table), sv.rigid[inst]
    tables = {n: sv.table for n, sv in surveys.items()}
    joints, boundary = instance_interfaces(s, nodes, place_instances(s, tables), s.root, rigid)
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        d.reduce_group(s, fes[s.component_of(s.root).name],
                       ((s.root, tuple(joints), tuple(boundary)),), None)
        out.append(time.perf_counter() - t0)
    return out


def _in_worker(path: str, repeat: int, environ: dict | None) -> list[float]:
    import dask
    from distributed import Client, LocalCluster

    config = {} if environ is None else {"distributed.nanny.pre-spawn-environ": environ}
    with dask.config.set(config), LocalCluster(
            n_workers=1, threads_per_worker=1, dashboard_address=None, memory_limit=0,
            silence_logs=logging.CRITICAL) as cluster, Client(cluster) as client:
        return client.submit(reduce_platform, path, repeat, pure=False).result()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bays", type=int, default=276)
    p.add_argument("--repeat", type=int, default=2)
    a = p.parse_args()
    sys.path.insert(0, str(HERE))
    from cmsgen.runtime.dask_client import worker_environ

    from _structures import platform_with_panels

    with tempfile.TemporaryDirectory() as tmp:
        path = str(platform_with_panels(Path(tmp), panels=8, name="worker_env", bays=a.bays,
                                        subdivisions=10, panel_nx=8, panel_ny=4,
                                        panel_sub=2))
        rows = [("cmsgen process (baseline)", reduce_platform(path, a.repeat)),
                ("Dask worker, Dask's environment", _in_worker(path, a.repeat, None)),
                ("Dask worker, worker_environ(1)", _in_worker(path, a.repeat,
                                                             worker_environ(1)))]
    base = min(rows[0][1])
    print(f"platform of {a.bays} bays, {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}")
    print("| where | reductions (s) | best (s) | ratio |")
    print("|---|---|---|---|")
    for name, ts in rows:
        print(f"| {name} | {', '.join(f'{t:.2f}' for t in ts)} | {min(ts):.2f} | "
              f"{min(ts) / base:.2f} |")


if __name__ == "__main__":
    main()
