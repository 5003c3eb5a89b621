"""Generated C library: casadi.external == CasADi VM == numpy oracle; files, errors, atomicity."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from cmsgen.errors import CmsgenError, InputError, ModelError
from cmsgen.export.emit import codegen as emit
from cmsgen.export.emit.codegen import generate_library, load_function
from cmsgen.export.emit.destinations import move_into
from export.standin import casadi_functions, dynamics_np, energy_np, mass_np, random_state


@pytest.fixture
def built(cart_library):
    """The session's one build of the cart library (tests/conftest.py)."""
    return cart_library


ORACLES = {"mass_matrix": lambda x, u: mass_np(x[:3]), "dynamics": dynamics_np,
           "energy": lambda x, u: energy_np(x)}
ARGS = {"mass_matrix": lambda x, u: [x[:3]], "dynamics": lambda x, u: [x, u],
        "energy": lambda x, u: [x]}


@pytest.mark.parametrize("fn", sorted(ORACLES), ids=sorted(ORACLES))
@pytest.mark.parametrize("seed", [0, 1, 2], ids=["s0", "s1", "s2"])
def test_external_equals_vm_and_numpy(built, fn, seed):
    funcs, lib = built
    x, u = random_state(np.random.default_rng(seed))
    ext = np.array(load_function(lib, fn)(*ARGS[fn](x, u))).reshape(-1)
    vm = np.array(funcs[fn](*ARGS[fn](x, u))).reshape(-1)
    ref = np.asarray(ORACLES[fn](x, u)).reshape(-1)
    scale = np.abs(ref).max()
    assert np.abs(ext - vm).max() <= 1e-12 * scale
    assert np.abs(ext - ref).max() <= 1e-12 * scale


def test_files_and_metadata(built):
    _, lib = built
    names = sorted(p.name for p in lib.directory.iterdir())
    assert names == sorted(["cart.h", "cart.json", "libcart.so"]
                           + [f"cart_{fn}.{e}" for fn in ORACLES for e in "ch"])
    meta = json.loads(lib.metadata.read_text())
    assert meta["coordinates"] == ["x", "t1", "t2"]
    assert meta["functions"]["dynamics"]["inputs"] == [{"name": "x", "shape": [6, 1]},
                                                       {"name": "u", "shape": [2, 1]}]
    assert lib.functions == ("cart_mass_matrix", "cart_dynamics", "cart_energy")
    assert '#include "cart_dynamics.h"' in lib.header.read_text()
    assert not list(lib.directory.parent.glob(".lib.*"))       # the temporary is gone


def test_load_function_by_path(built):
    _, lib = built
    f = load_function(lib.library, "mass_matrix")
    assert np.array(f([0.0, 0.0, 0.0]))[0, 0] == pytest.approx(sum((2.0, 0.7, 0.4)), rel=1e-15)


@pytest.mark.parametrize("name,fn", [("9lives", "mass_matrix"), ("bad-name", "f"),
                                     ("ok", "not ok")], ids=["digit", "dash", "fn-space"])
def test_bad_names(tmp_path, name, fn):
    with pytest.raises(ModelError, match="C identifier"):
        generate_library({fn: casadi_functions()["energy"]}, name, tmp_path / "o")
    assert not (tmp_path / "o").exists()


def test_missing_compiler_leaves_nothing(tmp_path):
    with pytest.raises(CmsgenError, match="no C compiler"):
        generate_library(casadi_functions(), "cart", tmp_path / "o", cc="no-such-cc-xyz")
    assert list(tmp_path.iterdir()) == []


def test_compile_error_leaves_old_folder_untouched(tmp_path):
    out = tmp_path / "o"
    out.mkdir()
    (out / "keep.txt").write_text("x")
    with pytest.raises(CmsgenError, match="compilation failed"):
        generate_library(casadi_functions(), "cart", out, cflags=("-fPIC", "-no-such-flag"))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]
    assert [p.name for p in out.iterdir()] == ["keep.txt"]


@pytest.mark.parametrize("shapes", [((40, 40), (40, 3), (2, 40), (2, 3)),
                                    ((6, 6), (6, 0), (0, 6), (0, 0))],
                         ids=["full", "no-io"])
def test_function_of_no_input_is_data(tmp_path, shapes):
    """Constant outputs (the ``linear_ss`` case): every value returned bit-exactly by the C
    (17 significant digits round-trip a double) and by the .npz, written as arrays (no
    per-entry assignments), dense and column-major as CasADi's outputs."""
    import casadi as ca

    rng = np.random.default_rng(3)
    mats = {}
    for name, shape in zip("ABCD", shapes, strict=True):
        m = rng.normal(size=shape) * 10.0 ** rng.integers(-300, 300, size=shape)
        m[rng.random(shape) < 0.3] = 0.0                       # zeros stay dense entries
        mats[name] = m
    f = ca.Function("c", [], [ca.DM(m) for m in mats.values()], [], list(mats))
    lib = generate_library({"const": f}, "demo", tmp_path / "out")
    got = load_function(lib, "const")()
    saved = np.load(lib.data[0])
    for name, m in mats.items():
        assert load_function(lib, "const").sparsity_out(name).is_dense()
        assert np.array_equal(np.array(got[name]).reshape(m.shape), m)
        assert np.array_equal(saved[name], m)
    text = lib.sources[0].read_text()
    assert "res[0][" not in text and text.count("static const casadi_real") >= 1
    meta = json.loads(lib.metadata.read_text())
    assert meta["functions"]["const"]["data"] == lib.data[0].name
    assert str(lib.data[0]) in lib.files


@pytest.mark.parametrize("blocking", ["cart_dynamics.c", "cart_energy.h", "cart.h",
                                      "libcart.so", "cart.json"],
                         ids=["source", "own-header", "header", "library", "metadata"])
def test_a_folder_in_the_way_is_refused_before_any_c(tmp_path, monkeypatch, blocking):
    """A file of the library that exists in ``out_dir`` as a folder: an input error naming
    it before any C is generated or compiled; ``out_dir`` is left as it was."""
    out = tmp_path / "o"
    (out / blocking).mkdir(parents=True)
    (out / "cart_mass_matrix.c").write_text("old")
    monkeypatch.setattr(emit, "compile_sources", lambda *a, **k: pytest.fail("compiled"))
    with pytest.raises(InputError, match=f"{blocking}: it is a folder") as err:
        generate_library(casadi_functions(), "cart", out)
    assert err.value.key == "out_dir"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o"]        # no temporary left
    assert sorted(p.name for p in out.iterdir()) == sorted([blocking, "cart_mass_matrix.c"])
    assert (out / "cart_mass_matrix.c").read_text() == "old"


@pytest.mark.parametrize("kind", ["folder", "fifo"], ids=["folder", "fifo"])
def test_move_into_checks_every_destination_before_moving(tmp_path, kind):
    """A destination that appeared while the library was built (after the first check):
    nothing is moved, the built files stay in the temporary (removed by the caller)."""
    built, out = tmp_path / ".o.tmp", tmp_path / "o"
    built.mkdir()
    out.mkdir()
    for n in ("a.c", "b.json", "z.so"):
        (built / n).write_text(n)
    (out / "a.c").write_text("old")
    (out / "z.so").mkdir() if kind == "folder" else os.mkfifo(out / "z.so")
    with pytest.raises(InputError, match=r"z\.so") as err:
        move_into(built, out)
    assert err.value.key == "out_dir"
    assert sorted(p.name for p in built.iterdir()) == ["a.c", "b.json", "z.so"]
    assert sorted(p.name for p in out.iterdir()) == ["a.c", "z.so"]
    assert (out / "a.c").read_text() == "old"


def test_not_compiled_writes_the_c_and_json_only(tmp_path, monkeypatch):
    """``compiled=False`` (the FMU's library, compiled once by build_fmu): every source, header
    and the JSON, with the flags to build them with, and no library; no compiler is run."""
    monkeypatch.setattr(emit, "compile_sources", lambda *a, **k: pytest.fail("compiled"))
    lib = generate_library(casadi_functions(), "cart", tmp_path / "o", cflags=("-O3",),
                           compiled=False)
    assert not lib.library.exists() and str(lib.library) not in lib.files
    assert all(os.path.exists(p) for p in lib.files)
    meta = json.loads(lib.metadata.read_text())
    assert meta["compiler"] == {"cc": "cc", "cflags": ["-O3"], "kernels": []}
