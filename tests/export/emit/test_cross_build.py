"""The generated C builds for aarch64 (Debian's ``gcc-aarch64-linux-gnu``) and gives, under
``qemu-user``, the numbers of the host's ``lib<name>.so`` loaded by ``casadi.external``.

Every C file of the session's tree library (tests/export/conftest.py: its
``GeneratedLibrary.sources`` and any other C file in its folder) and the driver
tests/export/data/static_driver.c are compiled by the package's own
:func:`~cmsgen.export.emit.compiler.compile_sources` with the cross compiler into one static
executable, run under ``qemu-aarch64 -L SYSROOT``. Without the cross tools the tests skip with
the reason (``-ra`` prints it); with ``CI`` set they fail instead (.ci/run installs them).
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from cmsgen.export.emit.codegen import load_function
from cmsgen.export.emit.compiler import compile_sources
from export.dynamics.test_structured import CASES, _states

CROSS_CC = "aarch64-linux-gnu-gcc"
QEMU = "qemu-aarch64"
DRIVER = Path(__file__).parents[1] / "data" / "static_driver.c"
INSTALL = "apt-get install gcc-aarch64-linux-gnu qemu-user libc6-dev-arm64-cross"
SEEDS = (0, 1, 2)
EPS = np.finfo(float).eps


def _sysroot() -> Path:
    """The cross C library's root (``-L`` of qemu): where the cross compiler finds libc.a;
    fails (or skips outside CI) when a tool or the cross C library is missing."""
    missing = [t for t in (CROSS_CC, QEMU) if shutil.which(t) is None]
    libc = None
    if not missing:
        found = subprocess.run([CROSS_CC, "-print-file-name=libc.a"], capture_output=True,
                               text=True, check=True).stdout.strip()
        libc = Path(found).resolve() if os.path.isabs(found) else None
        if libc is None or not libc.is_file():
            missing.append(f"the cross C library ({CROSS_CC} finds no libc.a)")
    if missing:
        reason = f"aarch64 cross build: {', '.join(missing)} missing ({INSTALL})"
        if os.environ.get("CI"):
            pytest.fail(f"{reason}; CI must install them (.ci/run does)")
        pytest.skip(reason)
    return libc.parents[1]                      # SYSROOT/lib/libc.a


@pytest.fixture(scope="module", params=sorted(CASES), ids=sorted(CASES))
def cross(request, build_once, tree_functions, tree_library):
    """(model, host library, aarch64 driver, sysroot) of a case; the driver is built once."""
    sysroot = _sysroot()
    case = request.param
    lib = tree_library(case)

    def build(folder: Path) -> Path:
        # cmsgen's kernels (their own translation unit and flags, as the host build does)
        kernels = sorted(k for k in lib.kernels if k.suffix == ".c")
        sources = sorted({*lib.sources, *lib.directory.glob("*.c")} - set(kernels))
        flags = ("-O2", "-Wall", f"-I{lib.directory}", f"-DCMSGEN_NAME={lib.name}",
                 f'-DCMSGEN_HEADER="{lib.name}.h"')
        return compile_sources([*sources, DRIVER], folder / "driver", cc=CROSS_CC,
                               cflags=flags, link=("-static",), kernels=kernels)
    exe = build_once(("aarch64-driver", case), build)
    return tree_functions(case)[0], lib, exe, sysroot


def _run(exe: Path, sysroot: Path, fn: str, sets: list[list[np.ndarray]]) -> np.ndarray:
    """The driver's outputs of ``fn`` (one output each here), one row per input set."""
    text = "\n".join(" ".join(repr(float(v)) for a in args for v in a) for args in sets)
    out = subprocess.run([QEMU, "-L", str(sysroot), str(exe), fn], input=text,
                         capture_output=True, text=True, check=True)
    rows = out.stdout.splitlines()
    assert len(rows) == len(sets), out.stderr
    return np.array([row.split() for row in rows], dtype=float)


def test_driver_is_aarch64(cross):
    _, _, exe, _ = cross
    assert exe.read_bytes()[:20][18:20] == (183).to_bytes(2, "little")   # ELF e_machine AArch64


@pytest.mark.parametrize("fn", ["mass_matrix", "dynamics"])
def test_aarch64_equals_host(cross, fn):
    model, lib, exe, sysroot = cross
    host = load_function(lib, fn)
    states = [_states(model.n_q, seed) for seed in SEEDS]
    sets = [[x[:model.n_q]] if fn == "mass_matrix" else [x, u] for x, u in states]
    got = _run(exe, sysroot, fn, sets)
    for (x, _), args, row in zip(states, sets, got, strict=True):
        ref = np.array(host(*args).nonzeros())
        # Both builds evaluate the same operations in the same order except for rounding:
        # aarch64 GCC contracts a*b + c into FMA (-ffp-contract=fast), the host picks its
        # AVX2/FMA kernels (another summation order) or plain SSE2. M(q) is sums of products
        # over at most n_q terms; q_dot_dot = M^-1 f adds the LDL^T solve's amplification
        # cond(M). Rounding errors of that many operations grow like sqrt(n_q) eps (Higham
        # and Mary's probabilistic bound), so the two differ by about sqrt(n_q) cond(M) eps
        # of the output's largest entry: 1e-12 holds (checked first) with room for the
        # constant (cond(M) <= 410 here: 4e-13; measured differences <= 7e-16).
        cond = np.linalg.cond(np.array(model.mass_matrix(x[:model.n_q])))
        assert np.sqrt(model.n_q) * cond * EPS < 1e-12
        assert row.shape == ref.shape
        assert np.abs(row - ref).max() <= 1e-12 * np.abs(ref).max()
