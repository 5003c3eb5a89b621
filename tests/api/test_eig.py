"""``cmsgen eig``: cond_mass, repeated roots paired as subspaces, indefinite models refused."""

from __future__ import annotations

import dataclasses
import json
import operator

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen import api
from cmsgen.analysis.mac import mac, pair_by_mac
from cmsgen.api.fe import solve_global
from cmsgen.assembly.global_fe import assemble_global
from cmsgen.cli.main import main
from cmsgen.model.joints import AxisKind
from cmsgen.model.loader import load_structure
from cmsgen.runtime import threads
from cmsgen.synthesis.reduced import synthesise
from cmsgen.synthesis.solve import reduced_eigen
from roundoff import WHEREVER_RTOL
from runners import Recording

from structures import MODELS

SQUARE_BEAMS = """
name = "square_beams"
root = "a"
[material.al]
E = 7.2e10
rho = 2700.0
nu = 0.3
[section.sq]            # square section: equal bending pairs in the two planes
type = "general"
A = 1e-3
Iy = 1e-7
Iz = 1e-7
J = 1.4e-7
[component.a]
fe = { generator = "beam", length = 2.0, elements = 10, material = "al", section = "sq" }
modes = { set = "constraint", normal = 12 }
[component.b]
fe = { generator = "beam", length = 2.0, elements = 10, material = "al", section = "sq" }
modes = { set = "fixed", normal = 12 }
[boundary]
clamped = [1]
[[attach]]
name = "b1"
component = "b"
parent = "a"
parent_node = 11
node = 1
"""


def test_symmetric_structure_raises_no_false_mac_flags(write_toml):
    path = write_toml(SQUARE_BEAMS)
    rep = api.eig(path, 10, compare_fe=True)
    fe = np.asarray(rep.fe_hz)
    assert np.all(np.abs(fe[1::2] - fe[0::2]) <= 1e-9 * fe[0::2])     # five double roots
    assert np.all(rep.mac_value > 0.999)
    # each CMS mode is paired within its own double root
    assert np.all(np.abs(fe[rep.mac_pair] - fe) <= 1e-9 * fe)
    # oracle that the test can fail: mode-by-mode MAC pairing of the same shapes
    s = load_structure(path)
    res = reduced_eigen(synthesise(s))
    gfe = assemble_global(s)
    sol = solve_global(gfe, 10)
    fe_shapes = np.vstack([gfe.expansion[i] @ sol.vectors for i in s.instances])
    _, plain = pair_by_mac(mac(res.stacked_shapes(slice(0, 10)), fe_shapes))
    assert plain.min() < 0.9


def test_cond_mass_of_the_bundled_platform(capsys):
    path = MODELS / "platform_with_panels.toml"
    assert main(["eig", str(path), "--modes", "8", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    m = synthesise(load_structure(path)).mass
    # oracle: extreme eigenvalues of the SPD M; λ_min carries a relative error ≈ ε cond(M)
    # ≈ 2e-4, hence rtol 1e-3
    w = sla.eigvalsh(m)
    assert out["cond_mass"] == pytest.approx(w[-1] / w[0], rel=1e-3)
    assert 1e11 < out["cond_mass"] < 1e13                   # about 7.5e11
    d = 1 / np.sqrt(np.diag(m))
    ws = sla.eigvalsh(d[:, None] * m * d[None, :])
    assert out["cond_mass_scaled"] == pytest.approx(ws[-1] / ws[0], rel=1e-3)
    assert out["cond_mass_scaled"] < out["cond_mass"] / 10
    assert out["cms_hz"][:6] == [0.0] * 6 and out["rigid_cutoff_hz"] == 1e-3


def test_cond_mass_of_the_symbolic_methods(capsys):
    path = MODELS / "timoshenko_beam.toml"
    assert main(["eig", str(path), "--method", "II", "--modes", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["cond_mass"] >= out["cond_mass_scaled"] >= 1.0


def test_eig_on_two_workers_equals_serial(two_workers):
    # Two distinct components (platform, panel): two reduction tasks, on two processes. Same
    # functions on the same numbers; only BLAS threads of dense work >= LARGE_DENSE may
    # differ (a few ulps), hence 1e-12.
    path = MODELS / "platform_with_panels.toml"
    serial = api.eig(path, 20, workers=1)
    para = api.eig(path, 20, workers=two_workers)
    assert two_workers.distributed and para.reductions == serial.reductions == {
        "done": 2, "reused": 3}
    np.testing.assert_allclose(para.cms_hz, serial.cms_hz, rtol=1e-12, atol=0)
    for name in ("mass", "stiffness"):
        a, b = getattr(para.model, name), getattr(serial.model, name)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12 * np.abs(b).max())




def _panel_left_turns(s):
    """``s`` with panel_left's joint free about x (``--at panel_left:x=DEG`` applies)."""
    a = s.attachment("panel_left")
    return s.replace_attachment(dataclasses.replace(
        a, axes=(AxisKind.FREE, AxisKind.LOCKED, AxisKind.LOCKED)))


def _workers_threads(cluster):
    """This process's BLAS pools held at the workers' thread count. Dense work outside
    threads.small_dense (in cmsgen.modes for a component with a free joint axis, and in the
    symbolic path) depends on it: 2 threads against 1 move the frequencies below by ~1e-11.
    That is not what the tests below compare (where the reductions run)."""
    (n,) = set(cluster.map(operator.call, [threads.count] * 2))
    return threads.limits(n)


@pytest.mark.parametrize(("method", "at", "done"), [
    ("II", (), 2), ("I", (), 2), ("III", ("panel_left:x=30",), 3)],
    ids=["method-II", "method-I", "at"])
def test_symbolic_eig_on_two_workers_equals_serial(two_workers, method, at, done):
    """Methods I and II and ``--at`` (the symbolic model of method III linearised about a
    turned joint): the distinct reductions (platform, panel; with ``--at`` panel_left, whose
    joint is free, apart) as tasks of the session's 2-process cluster give the serial run's
    frequencies (roundoff.WHEREVER_RTOL: same functions on the same numbers)."""
    s = load_structure(MODELS / "platform_with_panels.toml")
    if at:
        s = _panel_left_turns(s)
    run = Recording(two_workers)
    with _workers_threads(two_workers):
        para = api.eig(s, 16, method=method, at=at, workers=run)
        serial = api.eig(s, 16, method=method, at=at, workers=1)
    assert run.labels == ["component reductions"]
    assert para.reductions == serial.reductions == {"done": done, "reused": 5 - done}
    rigid = 6 + len(at)
    assert para.n_rigid == serial.n_rigid == rigid and para.cms_hz[rigid] > 0.1
    np.testing.assert_allclose(para.cms_hz, serial.cms_hz, rtol=WHEREVER_RTOL, atol=0)


EVERY_MODE = """name = "every_mode"
root = "a"
[material.al]
E = 7.0e10
rho = 2700.0
[section.tube]
type = "circular_tube"
outer_diameter = 0.05
thickness = 0.003
[component.a]
fe = { generator = "beam", length = 1.0, elements = 3, material = "al", section = "tube" }
modes = { set = "constraint", normal = "all" }
[component.b]
fe = { generator = "beam", length = 0.8, elements = 2, material = "al", section = "tube" }
modes = { set = "fixed", normal = "all" }
[boundary]
clamped = [1]
[[attach]]
name = "b1"
component = "b"
parent = "a"
parent_node = 4
node = 1
orientation = { sequence = "zxz", angles = [37, -113, 90] }
free_axes = ["y", "z"]
"""


@pytest.mark.parametrize(("method", "at"), [("III", []), ("III", ["b1:z=0"]), ("I", [])],
                         ids=["model-D", "at-0", "method-I"])
def test_compare_fe_takes_every_mode(tmp_path, capsys, method, at):
    """Every mode kept, so model D is the global FE model (32 DOFs, 2 joint modes): eig
    --compare-fe --modes 32 was refused ('must be between 1 and 31 (the order of the model)')
    by the Lanczos rule N − 1, though fe-eig solves it dense and gives all 32. Now the count
    is bounded by what the FE eigen-solve gives (fe_mode_capacity), and named so."""
    path = tmp_path / "every_mode.toml"
    path.write_text(EVERY_MODE)
    n = assemble_global(load_structure(path)).n_dof
    rep = api.eig(path, n, method=method, at=at, compare_fe=True)
    assert rep.cms_hz.size == rep.fe_hz.size == n == 32
    if method == "III":
        flex = rep.fe_hz > 0
        assert int(np.sum(~flex)) == 2
        assert np.abs(rep.cms_hz[flex] / rep.fe_hz[flex] - 1).max() < 1e-8
    argv = ["eig", str(path), "--modes", str(n + 1), "--compare-fe", "--method", method]
    assert main([*argv, *(f"--at={a}" for a in at)]) == 2
    assert f"must be between 1 and {n} (" in capsys.readouterr().err
