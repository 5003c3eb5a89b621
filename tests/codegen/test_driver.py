"""The C driver (codegen/driver.c): builds with the system compiler, loads a generated library
with dlopen and prints the same values as Python (casadi.external and the numpy oracle)."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from cmsgen.export.emit.codegen import load_function
from export.standin import dynamics_np, mass_np, random_state

DRIVER = Path(__file__).parents[2] / "codegen" / "driver.c"

pytestmark = pytest.mark.skipif(shutil.which("cc") is None, reason="no system C compiler")


@pytest.fixture(scope="module")
def setup(tmp_path_factory, cart_library):
    """The driver, built here, and the session's cart library (tests/conftest.py)."""
    exe = tmp_path_factory.mktemp("drv") / "driver"
    subprocess.run(["cc", "-O2", "-Wall", "-Werror", "-o", str(exe), str(DRIVER), "-ldl"],
                   check=True)
    return exe, cart_library[1]


def _run(exe, lib, fn, inputs, repeat=0):
    text = "\n".join(" ".join(repr(float(v)) for v in a) for a in inputs)
    out = subprocess.run([str(exe), str(lib.library), f"cart_{fn}", str(repeat)], input=text,
                         capture_output=True, text=True, check=True)
    return [np.array(line.split(), dtype=float) for line in out.stdout.splitlines()], out.stderr


@pytest.mark.parametrize("seed", [0, 1], ids=["s0", "s1"])
def test_driver_prints_python_values(setup, seed):
    exe, lib = setup
    x, u = random_state(np.random.default_rng(seed))
    (m,), _ = _run(exe, lib, "mass_matrix", [x[:3]])
    ref_m = np.array(load_function(lib, "mass_matrix")(x[:3])).reshape(-1, order="F")
    assert np.array_equal(m, ref_m)                       # %.17g: exact round trip
    assert np.abs(m - mass_np(x[:3]).reshape(-1, order="F")).max() <= 1e-12 * np.abs(m).max()
    (xd,), _ = _run(exe, lib, "dynamics", [x, u])
    assert np.abs(xd - dynamics_np(x, u)).max() <= 1e-12 * np.abs(xd).max()


def test_driver_times_repeated_calls(setup):
    exe, lib = setup
    _, err = _run(exe, lib, "energy", [np.zeros(6)], repeat=10)
    assert err.startswith("cart_energy: 10 calls, ") and err.rstrip().endswith("us/call")


@pytest.mark.parametrize("args,message", [(["nope.so", "cart_energy"], "cannot load"),
                                          (["LIB", "cart_nothing"], "not found")],
                         ids=["no-lib", "no-symbol"])
def test_driver_errors(setup, args, message):
    exe, lib = setup
    argv = [str(lib.library) if a == "LIB" else a for a in args]
    res = subprocess.run([str(exe), *argv], input="", capture_output=True, text=True)
    assert res.returncode == 1 and message in res.stderr


def test_driver_short_input(setup):
    exe, lib = setup
    res = subprocess.run([str(exe), str(lib.library), "cart_dynamics"], input="1 2 3",
                         capture_output=True, text=True)
    assert res.returncode == 1 and "needs 6 numbers" in res.stderr
