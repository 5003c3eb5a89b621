"""Continuous beam components in methods I and II against independent oracles.

Oracles: the clamped-free roots of ``1 + cos z cosh z = 0`` found by mpmath at 30 digits
(closed-form Euler–Bernoulli, torsion and axial frequencies), the global FE model of the
equivalent ``beam`` generator (``cmsgen fe-eig``, Timoshenko elements with consistent
mass), exact Gauss integration of polynomials, and method I against method II.
"""

from __future__ import annotations

import dataclasses
import itertools
import json
from pathlib import Path

import mpmath
import numpy as np
import pytest
import scipy.io as sio
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.api import fe_eig
from cmsgen.cli.main import main
from cmsgen.errors import InputError
from cmsgen.fe.material import Material
from cmsgen.fe.section import Section, circular_tube
from cmsgen.model.loader import load_structure
from cmsgen.model.structure import Structure
from cmsgen.symbolic.continuous import (
    ContinuousBeam,
    cantilever_roots,
    cantilever_shapes,
    ritz_beam,
)
from cmsgen.symbolic.linear import eigen
from profiles import examples

E, RHO, NU = 7.2e10, 2700.0, 0.3
SEC = circular_tube(0.05, 0.002)
LIB = f"""
[material.al]
E = {E}
rho = {RHO}
nu = {NU}
[section.tube]
type = "circular_tube"
outer_diameter = 0.05
thickness = 0.002
"""


def _beam(theory: str, functions: int, points: int, fe_elements: int) -> str:
    return (f'type = "beam", material = "al", section = "tube", theory = "{theory}", '
            f"functions = {functions}, points = {points}, fe_elements = {fe_elements}")


def _beam_toml(theory: str = "euler-bernoulli", functions: int = 6, points: int = 20,
               fe_elements: int = 40) -> str:
    return f"""name = "boom"
root = "boom"
{LIB}
[component.boom]
continuous = {{ {_beam(theory, functions, points, fe_elements)}, length = 6.0 }}
modes = {{ set = "fixed", normal = "all" }}
[boundary]
clamped = [1]
"""


def _hub_toml(functions: int, points: int, fe_elements: int = 80, extra: str = "",
              normal: str = '"all"') -> str:
    """A free rigid hub (one FE node, diagonal mass, CoM at the node) with a hinged panel."""
    return f"""name = "hub_panel"
root = "hub"
{LIB}
[component.hub]
fe = {{ stiffness = "K.mtx", mass = "M.mtx", nodes = "nodes.csv" }}
modes = {{ set = "free", normal = 0 }}
[component.panel]
continuous = {{ {_beam("timoshenko", functions, points, fe_elements)}, length = 4.0 }}
modes = {{ set = "fixed", normal = {normal} }}
[[attach]]
name = "panel"
component = "panel"
parent = "hub"
parent_node = 7
node = 1
orientation = {{ sequence = "zyx", angles = [30, -20, 10] }}
free_axes = ["x"]
{extra}"""


def _write(tmp: Path, text: str, name: str = "s.toml") -> Path:
    sio.mmwrite(tmp / "K.mtx", sp.coo_matrix((6, 6)), symmetry="symmetric")
    sio.mmwrite(tmp / "M.mtx", sp.diags([400.0, 400, 400, 90, 60, 50]).tocoo(),
                symmetry="symmetric")
    (tmp / "nodes.csv").write_text("id,x,y,z\n7,0.3,0.2,0.1\n")
    path = tmp / name
    path.write_text(text)
    return path


def _roots_mp(n: int) -> np.ndarray:
    """β_kL by mpmath (30 digits) from the asymptotic guess (2k − 1)π/2."""
    mpmath.mp.dps = 30
    f = lambda z: mpmath.sech(z) + mpmath.cos(z)     # noqa: E731  (1 + cos cosh) / cosh
    return np.array([float(mpmath.findroot(f, (2 * k - 1) * mpmath.pi / 2))
                     for k in range(1, n + 1)])


def _closed_form_hz(n: int, length: float = 6.0) -> np.ndarray:
    """All 4N clamped-free frequencies the N-function EB model spans, ascending (Hz)."""
    bend = _roots_mp(n) ** 2 * np.sqrt(E * SEC.Iz / (RHO * SEC.A)) / length**2
    odd = (2 * np.arange(1, n + 1) - 1) * np.pi / (2 * length)
    g = E / (2 * (1 + NU))
    tors = odd * np.sqrt(g * SEC.J / (RHO * SEC.Ip))
    axial = odd * np.sqrt(E / RHO)
    return np.sort(np.concatenate([bend, bend, tors, axial])) / (2 * np.pi)


def test_cantilever_roots_match_mpmath() -> None:
    np.testing.assert_allclose(cantilever_roots(40), _roots_mp(40), rtol=1e-14)


def test_cantilever_shapes_orthonormal_and_stable() -> None:
    n, length = 30, 2.5
    g, w = np.polynomial.legendre.leggauss(120)
    x, w = 0.5 * length * (g + 1), 0.5 * length * w
    f, _, d2 = cantilever_shapes(x, length, n)
    beta = _roots_mp(n) / length
    np.testing.assert_allclose(f.T @ (w[:, None] * f), length * np.eye(n), atol=1e-10)
    np.testing.assert_allclose(d2.T @ (w[:, None] * d2) / beta**4, length * np.eye(n),
                               atol=1e-9)
    tip = cantilever_shapes(np.array([length]), length, n)[0][0]
    np.testing.assert_allclose(tip, 2.0 * (-1.0) ** np.arange(n), atol=1e-9)


@settings(max_examples=examples(25))
@given(length=st.floats(0.1, 50.0), points=st.integers(2, 30),
       theory=st.sampled_from(["euler-bernoulli", "timoshenko"]))
def test_point_masses_integrate_rigid_inertia_exactly(length, points, theory) -> None:
    """Gauss with P ≥ 2 points integrates x⁰, x¹, x² exactly: mass, moment, inertia."""
    sec = Section(2e-3, 3e-7, 5e-7, 7e-7)
    r = ritz_beam(ContinuousBeam(length, Material(E=1e9, rho=1500.0), sec, theory, 1, points))
    m = r.point_mass[0::6]
    rho_a = 1500.0 * sec.A
    np.testing.assert_allclose([m.sum(), m @ r.x, m @ r.x**2],
                               [rho_a * length, rho_a * length**2 / 2,
                                rho_a * length**3 / 3], rtol=1e-12)
    np.testing.assert_allclose(r.point_mass[3::6].sum(), 1500.0 * sec.Ip * length, rtol=1e-12)


@pytest.mark.parametrize("functions,points", [(2, 6), (4, 10), (6, 14), (10, 24)],
                         ids=["N2-P6", "N4-P10", "N6-P14", "N10-P24"])
@pytest.mark.parametrize("method", ["I", "II"])
def test_euler_bernoulli_beam_is_closed_form(tmp_path, method, functions, points) -> None:
    """Eigenfunctions as admissible functions: the whole 4N spectrum is exact."""
    path = _write(tmp_path, _beam_toml("euler-bernoulli", functions, points))
    np.testing.assert_allclose(eigen(path, method), _closed_form_hz(functions), rtol=1e-9)


def test_euler_bernoulli_converges_with_points(tmp_path) -> None:
    ref = _closed_form_hz(6)
    err = [np.abs(eigen(_write(tmp_path, _beam_toml("euler-bernoulli", 6, p)), "I") / ref
                  - 1).max() for p in (7, 8, 10, 12, 16)]
    assert all(b < a for a, b in itertools.pairwise(err)), err
    assert err[-1] < 1e-9


@pytest.fixture(scope="module", params=["euler-bernoulli", "timoshenko"])
def boom_fe(request, tmp_path_factory) -> tuple[str, np.ndarray]:
    """Global FE (160 elements of the same theory) of the boom: first 12 modes = 6 bending
    pairs."""
    path = _write(tmp_path_factory.mktemp("fe"), _beam_toml(request.param, fe_elements=160))
    return request.param, fe_eig(path, 12).result.frequencies_hz


def test_beam_converges_to_the_global_fe_of_its_theory(tmp_path, boom_fe) -> None:
    theory, fe_hz = boom_fe
    err = []
    for n in (6, 10, 16):
        f = eigen(_write(tmp_path, _beam_toml(theory, n, 3 * n)), "I")[:12]
        err.append(np.abs(f / fe_hz - 1).max())
    if theory == "timoshenko":
        assert err[0] > err[1] > err[2], err
        assert err[2] < 5e-5, err          # ≈ N⁻³: 1e-4 at N = 6 → ~3e-5 at N = 16
    else:   # the admissible functions hold the cantilever modes from N = 6: what is left is
        # the FE's own error, 1.6e-6 on the sixth bending pair with 160 Hermite elements
        assert max(err) < 3e-6, err


@pytest.mark.parametrize("theory", ["euler-bernoulli", "timoshenko"])
def test_methods_i_and_ii_agree_clamped(tmp_path, theory) -> None:
    path = _write(tmp_path, _beam_toml(theory, 5, 12))
    np.testing.assert_allclose(eigen(path, "II"), eigen(path, "I"), rtol=1e-9)


@pytest.fixture(scope="module")
def hub_fe_hz(tmp_path_factory) -> np.ndarray:
    path = _write(tmp_path_factory.mktemp("hub"), _hub_toml(4, 8, fe_elements=320))
    return fe_eig(path, 16).result.frequencies_hz


def test_hub_with_continuous_panel_converges_to_global_fe(tmp_path, hub_fe_hz) -> None:
    """Free hub + hinged panel: 7 rigid-body modes (6 + hinge), then 9 flexible modes."""
    fe = hub_fe_hz[7:]
    err = {}
    for n in (6, 10, 14):
        path = _write(tmp_path, _hub_toml(n, 3 * n))
        for method in ("I", "II"):
            f = eigen(path, method, None, 16)
            np.testing.assert_allclose(f[:7], 0.0, atol=1e-6 * fe[0])
            err[method, n] = np.abs(f[7:] / fe - 1).max()
    for method in ("I", "II"):
        assert err[method, 6] > err[method, 10] > err[method, 14], err
        assert err[method, 14] < 5e-5, err     # 2.4e-4 at N = 6, roughly ∝ N^-2.5


@pytest.mark.parametrize("normal", [4, 10], ids=["normal4", "normal10"])
def test_methods_i_and_ii_agree_hub_with_hinged_panel(tmp_path, normal) -> None:
    """Free hub, hinged panel; ``normal`` clamped panel modes keep λ_max / λ_min modest
    (with all Ritz modes the Timoshenko shear modes make the eigensolver's round-off
    ε λ_max / λ reach 1e-8 in method I's hybrid coordinates)."""
    path = _write(tmp_path, _hub_toml(8, 24, normal=str(normal)))
    lam1 = (2 * np.pi * eigen(path, "I")) ** 2
    lam2 = (2 * np.pi * eigen(path, "II")) ** 2
    assert lam1.size == 7 + normal
    np.testing.assert_allclose(lam2[7:], lam1[7:], rtol=1e-9)
    assert np.all(lam1[:7] < 1e-9 * lam1[7]) and np.all(lam2[:7] < 1e-9 * lam1[7])


def test_cli_eig_method_ii_json(tmp_path, capsys) -> None:
    path = _write(tmp_path, _hub_toml(4, 8, normal="10"))
    assert main(["eig", str(path), "--method", "II", "--modes", "10", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["method"] == "II" and out["dof"]["cms"] == 7 + 10
    np.testing.assert_allclose(out["cms_hz"], eigen(path, "I", None, 10), rtol=1e-9,
                               atol=1e-9)


_PAYLOAD = """
[[payload]]
instance = "panel"
node = 3
mass = 1.0
"""
_CHILD = """
[[attach]]
name = "tip"
component = "panel"
parent = "panel"
parent_node = 5
node = 1
"""


def _variant(s: Structure, kind: str) -> Structure:
    comp = s.components["panel"]
    if kind == "set":
        modes = dataclasses.replace(comp.modes, set="free")
        return dataclasses.replace(s, components={**s.components, "panel": dataclasses.replace(
            comp, modes=modes)})
    if kind == "points":
        t = {**comp.continuous, "functions": 8, "points": 7}
        return dataclasses.replace(s, components={**s.components, "panel": dataclasses.replace(
            comp, continuous=t)})
    if kind == "node":
        return s.replace_attachment(dataclasses.replace(s.attachment("panel"), node=3))
    if kind == "root":
        return dataclasses.replace(s, root="panel", attachments=(), payloads=())
    if kind == "clamped":
        return dataclasses.replace(s, root="panel", attachments=(), clamped=(1, 2))
    return s


@pytest.mark.parametrize("kind,extra,key", [
    ("set", "", "component.panel.modes.set"),
    ("points", "", "component.panel.continuous.points"),
    ("node", "", "attach[0].node"),
    ("root", "", "root"),
    ("clamped", "", "boundary.clamped"),
    ("child", _CHILD, "attach[1].parent"),
    ("payload", _PAYLOAD, "payload[0].instance"),
], ids=["modes-set", "points", "attach-node", "free-root", "clamped-nodes", "child",
        "payload"])
@pytest.mark.parametrize("method", ["I", "II"])
def test_refused_uses_name_the_key(tmp_path, method, kind, extra, key) -> None:
    s = _variant(load_structure(_write(tmp_path, _hub_toml(4, 8, 8, extra))), kind)
    with pytest.raises(InputError) as exc:
        eigen(s, method)
    assert exc.value.key == key, str(exc.value)


@pytest.mark.parametrize(("argv", "text", "key"),
                         [(["check"], _beam_toml(functions=8, points=4), "continuous.points"),
                          (["eig", "--method", "I"],
                           _beam_toml().replace('set = "fixed"', 'set = "free"'),
                           "component.boom.modes.set")],
                         ids=["points-below-functions", "set-not-fixed"])
def test_bad_continuous_tables_name_the_file_and_key(tmp_path, capsys, argv, text, key):
    """points < functions passed check (the Ritz rule was tested only when methods I or II
    built the model), and the methods' refusals named the key without the file."""
    path = _write(tmp_path, text)
    assert main([argv[0], str(path), *argv[1:]]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"cmsgen: error: {path}: ") and key in err and err.count("\n") == 1
