"""Methods I and II (lumped nodal masses, discrete components) against independent oracles.

Oracle for the mass: model D's junction maps E_j and bases Z_j (pure numpy, no CasADi)
with the lumped mass in place of the consistent one, ``Σ E_jᵀ Z_jᵀ M_L,j Z_j E_j``.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg as sla

from cmsgen.errors import InputError
from cmsgen.fe.rigid import mass_properties, rigid_body_mass
from cmsgen.model.component_def import ModeSpec
from cmsgen.model.joints import AxisKind
from cmsgen.model.loader import load_structure
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.symbolic.linear import linear_model
from cmsgen.symbolic.methods import lumped_linear_model, lumped_mass, method_ii_transform
from cmsgen.symbolic.structure import structure_bodies
from cmsgen.synthesis import synthesise
from cmsgen.synthesis.reduced import expansions

from structures import BEAM_LIB, MODELS

BUNDLED = ["platform_with_panels.toml", "spaceframe_cantilever.toml", "timoshenko_beam.toml",
           "imported_frame/imported_frame.toml"]
IDS = [p.split("/")[0].removesuffix(".toml") for p in BUNDLED]


def _modest(s: Structure, normal: int = 8) -> Structure:
    comps = {k: dataclasses.replace(c, modes=ModeSpec(c.modes.set, min(c.modes.normal or normal,
                                                                    normal), c.modes.imaginary))
             for k, c in s.components.items()}
    return dataclasses.replace(s, components=comps)


def _lumped_model_d_mass(structure: Structure, rm, exp) -> np.ndarray:
    from cmsgen.model.components import build_components, instance_models

    models = instance_models(structure, build_components(structure))[0]   # not kept by rm
    out = np.zeros((rm.n_dof, rm.n_dof))
    for inst in structure.instances:
        z = rm.blocks[inst].basis
        ml = lumped_mass(models[inst].mass)
        out += exp[inst].T @ (z.T @ (ml @ z)) @ exp[inst]
    return out


@pytest.mark.parametrize("path", BUNDLED, ids=IDS)
def test_method_i_mass_is_lumped_model_d(path) -> None:
    s = _modest(load_structure(MODELS / path))
    cache = ModeSetCache()
    lin1 = lumped_linear_model(s, "I", {}, cache=cache)
    rm = synthesise(s, cache=cache)
    ref = _lumped_model_d_mass(s, rm, rm.expansion)
    np.testing.assert_allclose(lin1.mass, ref, rtol=0,
                               atol=1e-12 * np.abs(ref).max())


# platform_with_panels is left out: its beam-like panels get tiny lumped rotary inertias
# (cond(M) ≈ 3e10), so rounding the entries of M_II = Tᵀ M_I T alone moves its top
# eigenvalues by ~1e-8 relative; T itself is checked below.
@pytest.mark.parametrize("path", BUNDLED[1:], ids=IDS[1:])
def test_methods_i_and_ii_same_eigenvalues(path) -> None:
    s = _modest(load_structure(MODELS / path))
    cache = ModeSetCache()
    lin1 = lumped_linear_model(s, "I", {}, cache=cache)
    lin2 = lumped_linear_model(s, "II", {}, cache=cache)
    a = sla.eigh(lin1.stiffness, lin1.mass, eigvals_only=True)
    b = sla.eigh(lin2.stiffness, lin2.mass, eigvals_only=True)
    flex = a > 1e-9 * a.max()
    np.testing.assert_allclose(b[flex], a[flex], rtol=1e-9)
    assert np.all(np.abs(b[~flex]) < 1e-9 * a.max())


def test_method_ii_rigid_coordinates_are_mass_normalised_modes() -> None:
    s = _modest(load_structure(MODELS / "imported_frame" / "imported_frame.toml"))
    lin = lumped_linear_model(s, "II", {})
    assert lin.names[:6] == tuple(f"frame:rigid{k}" for k in range(1, 7))
    np.testing.assert_allclose(lin.mass[:6, :6], np.eye(6), atol=1e-12)


def test_lumped_mass_keeps_the_rigid_body_mass_and_centre() -> None:
    s = load_structure(MODELS / "imported_frame" / "imported_frame.toml")
    fe = structure_bodies(_modest(s, 2)).models["frame"]
    m_c, c_c, _ = mass_properties(rigid_body_mass(fe.mass, fe.coords, np.zeros(3)))
    m_l, c_l, _ = mass_properties(rigid_body_mass(lumped_mass(fe.mass), fe.coords,
                                                  np.zeros(3)))
    assert m_l == pytest.approx(m_c, rel=1e-12)
    np.testing.assert_allclose(c_l, c_c, atol=1e-9)


@pytest.mark.parametrize("method", ["I", "II"])
def test_turned_joint_equals_lumped_model_d_reoriented(method) -> None:
    s = _modest(load_structure(MODELS / "platform_with_panels.toml"), 6)
    a = s.attachment("panel_left")
    s = s.replace_attachment(dataclasses.replace(
        a, axes=(AxisKind.LOCKED, AxisKind.LOCKED, AxisKind.FREE)))
    cache = ModeSetCache()
    lin = linear_model(s, method=method, at=["panel_left:z=90"], cache=cache)
    rm = synthesise(s, cache=cache)
    turned = s.replace_attachment(dataclasses.replace(s.attachment("panel_left"),
                                                      orientation=a.orientation.then("z", 90)))
    m_ref = _lumped_model_d_mass(turned, rm, expansions(turned, rm.blocks, rm.offsets))
    sb = structure_bodies(s, cache=cache)
    t = np.eye(lin.mass.shape[0])
    if method == "II":         # q = T q_II
        t = method_ii_transform(list(sb.bodies), [lumped_mass(b.mass_matrix)
                                                  for b in sb.bodies])
        k = lin.names.index("panel_left:rigid_z")
        assert lin.mass[k, k] == pytest.approx(1.0, rel=1e-12)   # panel alone about z
    m_i = np.linalg.solve(t.T, np.linalg.solve(t.T, lin.mass.T).T)      # T⁻ᵀ M_II T⁻¹
    np.testing.assert_allclose(m_i, m_ref, rtol=0,
                               atol=1e-11 * np.abs(m_ref).max())


def test_lumped_models_refuse_method_iii_name() -> None:
    s = _modest(load_structure(MODELS / "timoshenko_beam.toml"), 2)
    with pytest.raises(InputError) as err:
        lumped_linear_model(s, "III", {})
    assert err.value.key == "method"


def test_methods_i_and_ii_agree_on_the_platform_with_panels_low_spectrum() -> None:
    """The model left out above: its lowest 24 flexible eigenvalues (up to ~40 Hz, the range
    every use of the model needs) agree to 1e-9; only the top, ill-conditioned end of the
    42-mode spectrum (cond(M) ≈ 3e10) differs by rounding."""
    s = _modest(load_structure(MODELS / "platform_with_panels.toml"))
    cache = ModeSetCache()
    lin1 = lumped_linear_model(s, "I", {}, cache=cache)
    lin2 = lumped_linear_model(s, "II", {}, cache=cache)
    a = sla.eigh(lin1.stiffness, lin1.mass, eigvals_only=True)
    b = sla.eigh(lin2.stiffness, lin2.mass, eigvals_only=True)
    flex = np.flatnonzero(a > 1e-9 * a.max())
    assert flex.size >= 30 and flex[0] == 6
    np.testing.assert_allclose(b[flex[:24]], a[flex[:24]], rtol=1e-9)


PAYLOAD_BEAM = """\
name = "pl"
root = "beam"

[component.beam]
fe = { generator = "beam", length = 2.0, elements = 8, material = { E = 7.0e10, rho = 2700.0, \
nu = 0.3 }, section = { type = "general", A = 1.0e-3, Iy = 2.0e-7, Iz = 6.0e-7, J = 3.0e-7 } }
modes = { set = "fixed", normal = "all" }

[boundary]
clamped = [1]

[[payload]]
instance = "beam"
node = 9
mass = 5.0
offset = [1.0, 0.0, 0.0]
inertia = [[1.5, 0.0, 0.3], [0.0, 2.0, 0.0], [0.3, 0.0, 1.0]]
"""


def test_a_payload_enters_methods_i_and_ii_as_the_rigid_body_it_is(tmp_path) -> None:
    """Eq. IV-31 sums the kinetic energy of the concentrated masses at their own points: the
    payload's first moment (m r×) and products of inertia stay. Oracle: the global FE model
    with the beam's own mass lumped and the payload's exact 6 × 6 block (every mode kept).
    Lumping the instance's mass (payload included) lost them: f1 36 % high."""
    import dataclasses as dc

    from cmsgen.assembly.global_fe import assemble_global

    path = tmp_path / "pl.toml"
    path.write_text(PAYLOAD_BEAM)
    s = load_structure(path)
    with_p, without = assemble_global(s), assemble_global(dc.replace(s, payloads=()))
    beam = without.instance_models["beam"].mass
    mass = lumped_mass(beam) + (with_p.instance_models["beam"].mass - beam)
    ell = with_p.expansion["beam"]
    ref = sla.eigh(with_p.stiffness.toarray(), (ell.T @ mass @ ell).toarray(),
                   eigvals_only=True)[:6]
    for method in ("I", "II"):
        lin = lumped_linear_model(s, method, {})
        got = sla.eigh(lin.stiffness, lin.mass, eigvals_only=True)[:6]
        np.testing.assert_allclose(got, ref, rtol=1e-9)


def test_a_spider_carries_the_lumped_point_masses(tmp_path) -> None:
    """A solid block behind an RBE3 and an RBE2 spider: the lumped masses are the nodes'
    point masses carried by the spiders (no negative mass, total mass kept); lumping the
    spidered instance's mass gave −1.14 kg entries and, with every mode kept, a mass matrix
    that was not positive definite."""
    from cmsgen.fe.rigid import rigid_body_modes
    from cmsgen.model.components import build_components, instance_fe

    block = ('generator = "solid_block", size = [0.4, 0.2, 0.2], elements = [2, 2, 2], '
             'origin = [0.0, -0.1, -0.1], material = { E = 7.2e10, rho = 2700.0, nu = 0.3 }')
    face = "nodes = [1, 4, 7, 10, 13, 16, 19, 22, 25]"
    path = tmp_path / "sp.toml"
    path.write_text(f"""name = "sp"
root = "hub"
[component.hub]
fe = {{ generator = "beam", length = 1.0, elements = 2, material = {{ E = 7e10, rho = 2700.0 }}, \
section = {{ type = "circular_tube", outer_diameter = 0.1, thickness = 0.005 }} }}
modes = {{ set = "free", normal = "all" }}
[component.block]
fe = {{ {block} }}
modes = {{ set = "fixed", normal = "all" }}
[[attach]]
name = "b3"
component = "block"
parent = "hub"
parent_node = 3
node = {{ spider = "rbe3", id = 500, centre = [0.0, 0.0, 0.0], {face} }}
[[attach]]
name = "b2"
component = "block"
parent = "hub"
parent_node = 1
node = {{ spider = "rbe2", id = 500, centre = [0.0, 0.0, 0.0], {face} }}
""")
    s = load_structure(path)
    lin = lumped_linear_model(s, "I", {})
    assert np.linalg.eigvalsh(lin.mass).min() > 0.0
    fes = build_components(s)
    ml = lumped_mass(fes["block"].mass)
    for inst in ("b3", "b2"):
        fe = instance_fe(s, {**fes, "block": fes["block"].with_matrices(mass=ml)}, inst)
        assert fe.mass.diagonal().min() >= 0.0
        phi = rigid_body_modes(fe.coords)
        # the point masses' rigid-body mass, whatever the spider: 0.4 · 0.2 · 0.2 · 2700 kg
        assert abs((phi.T @ fe.mass @ phi)[0, 0] - 43.2) <= 1e-9 * 43.2


def _given_tree(folder) -> object:
    """A free 2-element beam ``core`` carrying a grid panel supplied already reduced: the
    panel's fixed-interface set exported (boundary node 2 + 48 modal coordinates) and read
    back with ``modes = { set = "given" }``."""
    from cmsgen.api.export_component import export_component

    beam = ('fe = { generator = "beam", length = 1.0, elements = 2, material = "al", '
            'section = "tube" }\nmodes = { set = "fixed", normal = "all" }\n')
    head = f'name = "g"\nroot = "core"\n{BEAM_LIB}\n[component.core]\n{beam}'
    joint = ('[[attach]]\nname = "pan"\ncomponent = "pan"\nparent = "core"\nparent_node = 3\n'
             'node = 2\n')
    src = folder / "src.toml"
    src.write_text(head + '[component.pan]\nfe = { generator = "panel", length = 2.0, '
                   'width = 1.0, nx = 2, ny = 2, material = "al", section = "tube" }\n'
                   'modes = { set = "fixed", normal = "all" }\n' + joint)
    rep = export_component(src, "pan", folder / "exp")
    path = folder / "given.toml"
    path.write_text(head + rep.files[-1].read_text().replace('"pan_', '"exp/pan_') + joint)
    return path


@pytest.mark.parametrize("method", ["I", "II"], ids=["method-I", "method-II"])
@pytest.mark.parametrize("via", ["api", "cli"], ids=["api", "cli"])
def test_methods_i_ii_refuse_a_given_component(tmp_path, capsys, method, via) -> None:
    """A given component has no nodal masses to lump: its pseudo-nodes' row sums gave a
    lumped diagonal <= 0 and eig failed with exit 1 ('SolverError: … mass matrix not
    positive semi-definite'); now exit 2 naming the file and component.pan.modes.set.
    Method III of the same file still runs."""
    from cmsgen.api import eig
    from cmsgen.cli.main import main

    path = _given_tree(tmp_path)
    key = "component.pan.modes.set"
    if via == "api":
        with pytest.raises(InputError, match="use method III") as err:
            eig(path, 8, method=method)
        assert err.value.key == key and err.value.file == str(path)
    else:
        assert main(["eig", str(path), "--modes", "8", "--method", method]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"cmsgen: error: {path}: {key}: ") and err.count("\n") == 1
    assert eig(path, 8).cms_hz[6] > 1.0
