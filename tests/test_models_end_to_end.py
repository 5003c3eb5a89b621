"""Every bundled structure file in ``models/`` is checked and eigen-solved through the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

from cmsgen.cli.main import main

from structures import MODELS

FILES = sorted(MODELS.rglob("*.toml"))
#: codegen compiles every model (seconds each): the chapter-VII variants of models/thesis
#: share their components with the bundled models, so they are checked and FE-solved only.
CODEGEN_FILES = [p for p in FILES if "thesis" not in p.relative_to(MODELS).parts]


def test_there_are_bundled_models():
    assert len(FILES) >= 4


@pytest.mark.parametrize("path", FILES, ids=[p.stem for p in FILES])
def test_check_then_fe_eig(capsys, path):
    assert main(["check", str(path), "--json", "--strict"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["ok"] is True and summary["dof"]["fe"] > 0
    assert main(["fe-eig", str(path), "--modes", "12", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    hz = np.array(data["fe_hz"])
    assert hz.size == 12 and np.all(np.diff(hz) >= 0) and data["sturm"]["ok"]
    free = not summary["clamped"]
    n_free_axes = sum(len(i.get("free_axes", [])) for i in summary["instances"])
    expected_rigid = (6 if free else 0) + n_free_axes
    assert int(np.sum(hz < 1e-3)) == expected_rigid


@pytest.mark.parametrize("path", CODEGEN_FILES, ids=[p.stem for p in CODEGEN_FILES])
def test_codegen_equals_casadi(capsys, tmp_path, compiler_log, path):
    """``cmsgen codegen`` on every bundled model: the compiled mass matrix equals the same
    CasADi function in its virtual machine (1e-12 relative); the accelerations of the
    compiled dynamics solve the same equations: M (q̈_C − q̈_VM) is round-off of M q̈
    (1e-12 ‖M‖ ‖q̈‖; the platform with panels has cond M ≈ 7e9, so the accelerations
    themselves agree only to ≈ 1e-10); the generated mass matrix compiles without a
    warning (read off the build itself, by the logging compiler: no second compilation)."""
    from cmsgen.export.dynamics.structure_codegen import model_functions
    from cmsgen.export.emit.codegen import load_function
    from cmsgen.model.loader import load_structure

    assert main(["codegen", str(path), "-o", str(tmp_path / "gen"), "--json",
                 "--cc", str(compiler_log.path)]) == 0
    capsys.readouterr()
    lib = next((tmp_path / "gen").glob("lib*.so"))
    funcs, _ = model_functions(load_structure(path), [], [])
    n = funcs["mass_matrix"].size1_in(0)
    rng = np.random.default_rng(n)
    x = np.r_[0.05 * rng.normal(size=n), 0.1 * rng.normal(size=n)]
    u = np.zeros(funcs["dynamics"].size1_in(1))
    m_c = np.array(load_function(lib, "mass_matrix")(x[:n]))
    m_vm = np.array(funcs["mass_matrix"](x[:n]))
    assert np.abs(m_c - m_vm).max() <= 1e-12 * np.abs(m_vm).max()
    xd_c = np.array(load_function(lib, "dynamics")(x, u)).ravel()
    xd_vm = np.array(funcs["dynamics"](x, u)).ravel()
    assert np.array_equal(xd_c[:n], xd_vm[:n])                       # q̇
    acc = xd_vm[n:]
    residual = np.abs(m_vm @ (xd_c[n:] - acc)).max()
    assert residual <= 1e-12 * np.abs(m_vm).sum(axis=1).max() * np.abs(acc).max()
    _linear_ss_is_the_symbolic_models(path, lib, funcs, n)
    src = next((tmp_path / "gen").glob("*_mass_matrix.c"))      # the default flags: no warning
    (args, err), = compiler_log.compiles(src)
    assert args[:2] == ["-O2", "-fPIC"] and err == "", err[-2000:]


def _linear_ss_is_the_symbolic_models(path, lib, funcs, n):
    """The library's constant A, B, C, D are the values of the CasADi function built from the
    symbolic model, bit for bit (17 significant digits round-trip a double), and A is the
    first-order form of the symbolic model linearised at rest: [[0, I], [A21, A22]] with
    M A21 = −K to round-off of M A21 (a backward error, whatever cond M: 7e9 here)."""
    from cmsgen.export.emit.codegen import load_function
    from cmsgen.symbolic.linear import symbolic_model
    from cmsgen.symbolic.linearise import linearise

    got = [np.array(v) for v in load_function(lib, "linear_ss").call([])]
    ref = [np.array(v) for v in funcs["linear_ss"].call([])]
    for g, r in zip(got, ref, strict=True):
        assert g.shape == r.shape and np.array_equal(g, r)
    a = got[0]
    lin = linearise(symbolic_model(path))
    assert not a[:n, :n].any() and np.array_equal(a[:n, n:], np.eye(n))
    resid = np.abs(lin.mass @ a[n:, :n] + lin.stiffness).max()
    assert resid <= 1e-12 * np.abs(lin.mass).sum(axis=1).max() * np.abs(a[n:, :n]).max()
