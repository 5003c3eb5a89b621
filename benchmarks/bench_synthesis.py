"""Benchmarks of the synthesis against the global FE model (times from the same run).

    python benchmarks/bench_synthesis.py sweep --bays 250      # ≥ 50,000 DOFs
    python benchmarks/bench_synthesis.py frf                   # bundled platform model
    python benchmarks/bench_synthesis.py eig --bays 500 --panels 8   # ≥ 200,000 DOFs

``sweep``: a 36-angle sweep of one panel (one reduction, 36 re-syntheses) against 36 global
FE eigen-solves of the same configurations (``--fe-solves K`` times K of them and scales).
``frf``: a 1,000-frequency modal FRF (24 system modes) against the global direct FRF at the
same frequencies (``--fe-points K`` times K of them and scales).
``eig``: one full ``eig`` (all reductions + synthesis + solve) against one global ``fe-eig``
for the same number of modes. Generated files go to a temporary folder.
"""

from __future__ import annotations

import argparse
import dataclasses
import re
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

from cmsgen import api
from cmsgen.analysis.eigen import eigensolve
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.model.loader import load_structure

ROOT = Path(__file__).resolve().parents[1]


def structure_file(bays: int, panels: int, folder: Path) -> Path:
    """The bundled platform lengthened to ``bays`` bays with ``panels`` panels (pairs of
    corner nodes along the platform)."""
    text = (ROOT / "models" / "platform_with_panels.toml").read_text()
    text = re.sub(r"length = 30\.0", f"length = {1.5 * bays}", text)
    text = re.sub(r"bays = 20", f"bays = {bays}", text)
    text = text[: text.index("[[attach]]")]
    for k in range(panels):
        side = k % 2
        node = 41 + 2 * (k // 2) * 40 + side           # corner nodes further along
        ang = -90 if side == 0 else 90
        text += (f'\n[[attach]]\nname = "panel_{k}"\ncomponent = "panel"\nparent = "platform"\n'
                 f"parent_node = {node}\nnode = 1\n"
                 f'orientation = {{ sequence = "zyx", angles = [{ang}, 0, 0] }}\n')
    path = folder / "bench.toml"
    path.write_text(text)
    return path


def bench_sweep(args: argparse.Namespace, folder: Path) -> None:
    path = structure_file(args.bays, 2, folder)
    s = load_structure(path)
    angles = np.arange(0.0, 360.0, 10.0)
    t0 = time.perf_counter()
    rep = api.sweep(s, "panel_0", "y", angles, 20)
    t_cms = time.perf_counter() - t0
    att = s.attachment("panel_0")
    t1 = time.perf_counter()
    n_fe = min(args.fe_solves, angles.size)
    for a in angles[:n_fe]:
        s2 = s.replace_attachment(dataclasses.replace(att, orientation=att.orientation.then(
            "y", float(a))))
        g = assemble_global(s2)
        eigensolve(g.stiffness, g.mass, 20)
    t_fe = (time.perf_counter() - t1) * angles.size / n_fe
    print(f"sweep: {g.n_dof} FE DOFs, {angles.size} angles; CMS {t_cms:.2f} s "
          f"(reduction {rep.timing_s['reduction']:.2f} s, per angle "
          f"{rep.timing_s['per_angle'] * 1e3:.1f} ms); FE {t_fe:.2f} s "
          f"({n_fe} solves timed, scaled to {angles.size}); ratio FE/CMS {t_fe / t_cms:.1f}")


def bench_frf(args: argparse.Namespace, folder: Path) -> None:
    path = structure_file(args.bays, 2, folder)
    freq = (0.1, 30.0, 1000)
    t0 = time.perf_counter()
    rep = api.frf(path, ["panel_0:25:uz"], ["panel_0:25:uz", "platform:41:uy"], *freq,
                      modal=24)
    t_cms = time.perf_counter() - t0
    k = args.fe_points
    t1 = time.perf_counter()
    fe = api.frf(path, ["panel_0:25:uz"], ["panel_0:25:uz"], freq[0], freq[1], k,
                     compare_fe=True)
    t_fe = fe.timing_s["fe"] * freq[2] / k
    print(f"frf: {fe.dof['fe']} FE DOFs, 1000 frequencies; CMS modal(24) {t_cms:.2f} s "
          f"(response {rep.timing_s['response']:.3f} s); FE direct {t_fe:.2f} s ({k} "
          f"frequencies timed, scaled); ratio FE/CMS {t_fe / t_cms:.1f} "
          f"[{time.perf_counter() - t1:.1f} s]")


def bench_eig(args: argparse.Namespace, folder: Path) -> None:
    path = structure_file(args.bays, args.panels, folder)
    t0 = time.perf_counter()
    rep = api.eig(path, 30)
    t_cms = time.perf_counter() - t0
    t1 = time.perf_counter()
    fe = api.fe_eig(path, 30)
    t_fe = time.perf_counter() - t1
    print(f"eig: {fe.global_fe.n_dof} FE DOFs, {args.panels} panels, 30 modes; CMS "
          f"{t_cms:.2f} s ({rep.model.n_dof} coordinates); FE {t_fe:.2f} s; ratio FE/CMS "
          f"{t_fe / t_cms:.2f}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("which", choices=("sweep", "frf", "eig"))
    p.add_argument("--bays", type=int, default=250)
    p.add_argument("--panels", type=int, default=8)
    p.add_argument("--fe-solves", type=int, default=36)
    p.add_argument("--fe-points", type=int, default=1000)
    args = p.parse_args()
    warnings.simplefilter("ignore")
    with tempfile.TemporaryDirectory() as d:
        {"sweep": bench_sweep, "frf": bench_frf, "eig": bench_eig}[args.which](args, Path(d))


if __name__ == "__main__":
    main()
