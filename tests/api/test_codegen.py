"""``cmsgen codegen`` on a structure file: the compiled functions against the symbolic model's
own functions, model D (numpy) and the ``cmsgen ss`` export."""

from __future__ import annotations

import contextlib
import io
import json
import warnings

import casadi as ca
import numpy as np
import pytest

from cmsgen.api import codegen, state_space
from cmsgen.api.fmu import fmu
from cmsgen.cli.main import main
from cmsgen.errors import InputError
from cmsgen.export.dynamics.structure_codegen import model_functions
from cmsgen.export.emit.codegen import load_function
from cmsgen.model.loader import load_structure, parse_dof_address
from cmsgen.model.overrides import with_mode_sets
from cmsgen.modes import ModeSetCache
from cmsgen.symbolic.linear import symbolic_model
from cmsgen.synthesis.dofmap import dof_rows
from cmsgen.synthesis.reduced import synthesise
from roundoff import assert_same_wherever
from runners import Recording

from structures import MODELS, two_beam_toml

INPUTS = ["b1:11:uz", "b1:z"]
OUTPUTS = ["b1:11:uz:acceleration", "b1:z:rate", "a:6:uy"]


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cg")
    path = tmp / "two_beams.toml"
    path.write_text(two_beam_toml(free_axes='["z"]', extra="""
[component.b.damping]
structural = 0.03
"""))
    argv = ["codegen", str(path), "-o", str(tmp / "gen"), "--json"]
    for i in INPUTS:
        argv += ["--input", i]
    for o in OUTPUTS:
        argv += ["--output", o]
    assert main(argv) == 0
    s = load_structure(path)
    cache = ModeSetCache()
    model_d = synthesise(s, cache=cache)
    sym = symbolic_model(s, cache=cache, inputs=[parse_dof_address(INPUTS[0])])
    lib = tmp / "gen" / "libtwo_beams.so"
    return path, lib, model_d, sym          # one coordinate order: model D's is the C's


def test_json_and_files(generated):
    _, lib, model_d, _ = generated
    meta = json.loads((lib.parent / "two_beams.json").read_text())
    n = model_d.n_dof
    assert meta["u"] == INPUTS and len(meta["q"]) == n and len(meta["x"]) == 2 * n
    assert meta["y"] == ["b1:11:uz:acceleration", "b1:z:rate", "a:6:uy:displacement"]
    assert set(meta["functions"]) == {"mass_matrix", "dynamics", "energy", "output",
                                      "linear_ss"}
    for fn in meta["functions"]:
        ca.external(f"two_beams_{fn}", str(lib))       # every contract symbol loads


def test_mass_matrix_equals_model_d(generated):
    _, lib, model_d, _ = generated
    m = np.array(load_function(lib, "mass_matrix")(np.zeros(model_d.n_dof)))
    ref = model_d.mass
    assert np.abs(m - ref).max() <= 1e-12 * np.abs(ref).max()


@pytest.mark.parametrize("seed", [0, 1], ids=["s0", "s1"])
def test_dynamics_equals_symbolic_model(generated, seed):
    """The symbolic model's own dynamics, plus the structural damping (component b, g =
    0.03) as the constant viscous C_s of ``cmsgen ss`` at rest: M(q) Δq̈ = −C_s q̇."""
    path, lib, model_d, sym = generated
    n = model_d.n_dof
    rng = np.random.default_rng(seed)
    x, f = np.r_[0.3 * rng.normal(size=n), rng.normal(size=n)], rng.normal()
    dyn = load_function(lib, "dynamics")
    got = np.array(dyn(x, [f, 0.0])).ravel()
    a_g, a_0 = (state_space(path, INPUTS, OUTPUTS, structural=on).system.A[n:, n:]
                for on in (True, False))
    c_s = model_d.mass @ (a_0 - a_g)
    assert np.abs(c_s).max() > 1e-3 * np.abs(model_d.mass @ a_0).max()     # it is there
    ref = np.array(sym.dynamics(x, [f])).ravel()
    ref[n:] -= np.linalg.solve(np.array(sym.mass_matrix(x[:n])), c_s @ x[n:])
    assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()
    m = np.array(sym.mass_matrix(np.zeros(n)))
    k = sym.names.index("b1:rot_z")
    torque = np.array(dyn(np.zeros(2 * n), [0.0, 1.0])).ravel()   # at rest: no cancellation
    assert not torque[:n].any()                             # a unit joint torque: M q̈ = e_k
    resid = m @ torque[n:] - np.eye(n)[k]
    assert np.abs(resid).max() <= 1e-12 * np.abs(m).max() * np.abs(torque).max()
    e = np.array(load_function(lib, "energy")(x)).ravel()
    assert np.allclose(e, np.array(sym.energy(x)).ravel(), rtol=1e-12, atol=0)


def test_linearised_dynamics_and_linear_ss_equal_cmsgen_ss(generated):
    path, lib, model_d, _ = generated
    n = model_d.n_dof
    ext = load_function(lib, "dynamics")
    h = 1e-5                           # central differences of the C code: O(h²) ≈ 1e-10
    cols = [np.array(ext(h * e, np.zeros(2)) - ext(-h * e, np.zeros(2))).ravel() / (2 * h)
            for e in np.eye(2 * n)]
    a_num = np.array(cols).T
    ref = state_space(path, INPUTS, OUTPUTS).system        # structural damping included
    for rows in (slice(0, n), slice(n, 2 * n)):             # each block to its own scale
        for cols_ in (slice(0, n), slice(n, 2 * n)):
            want = ref.A[rows, cols_]
            assert np.abs(a_num[rows, cols_] - want).max() <= 1e-8 * max(np.abs(want).max(),
                                                                        1.0)
    a, b, c, d = (np.array(v) for v in load_function(lib, "linear_ss").call([]))
    assert np.abs(a - ref.A).max() <= 1e-8 * np.abs(ref.A).max()
    assert np.abs(b - ref.B).max() <= 1e-8 * np.abs(ref.B).max()
    assert np.abs(c - ref.C).max() <= 1e-8 * np.abs(ref.C).max()
    assert np.abs(d - ref.D).max() <= 1e-8 * np.abs(ref.D).max()


def test_linear_ss_is_data_equal_to_the_scalar_function(generated):
    """The library's linear_ss and ``<name>_linear_ss.npz`` against the CasADi function of
    :func:`model_functions` evaluated by CasADi's VM (the values today's scalar C function
    returned). Both are the same doubles written with 17 significant digits, so they agree
    exactly; 1e-12 relative would also hold for any correctly rounded decimal of 16 digits."""
    path, lib, *_ = generated
    funcs, _ = model_functions(load_structure(path), INPUTS, OUTPUTS)
    ref = [np.array(v) for v in funcs["linear_ss"].call([])]
    got = [np.array(v) for v in load_function(lib, "linear_ss").call([])]
    saved = np.load(lib.parent / "two_beams_linear_ss.npz")
    for name, r, g in zip("ABCD", ref, got, strict=True):
        assert g.shape == r.shape and np.abs(g - r).max() <= 1e-12 * np.abs(r).max()
        assert np.array_equal(saved[name], r)
    text = (lib.parent / "two_beams_linear_ss.c").read_text()
    assert "res[0][" not in text                          # arrays, not one line per entry


def test_output_function(generated):
    _, lib, model_d, _ = generated
    n = model_d.n_dof
    rng = np.random.default_rng(5)
    x, u = 0.2 * rng.normal(size=2 * n), rng.normal(size=2)
    c = np.array(load_function(lib, "linear_ss").call([])[2])
    xdot = np.array(load_function(lib, "dynamics")(x, u)).ravel()
    y = np.array(load_function(lib, "output")(x, u)).ravel()
    row = dof_rows(model_d, [parse_dof_address("b1:11:uz")])[0]
    assert y[0] == pytest.approx(row @ xdot[n:], rel=1e-12)   # acceleration: C_a q̈(x, u)
    assert np.allclose(y[1:], (c @ x)[1:], rtol=1e-12, atol=0)   # rate, displacement


@pytest.mark.parametrize("extra,message", [(["--input", "b1:y"], "not a free joint axis"),
                                           (["--output", "b1:99:ux"], "not a node"),
                                           (["--input", "b1:11:uz:velocity"], "outputs only"),
                                           (["--input", "b1:z", "--input", "b1:z"], "twice"),
                                           (["--cc", "no-such-cc-h10"], "no C compiler")],
                         ids=["locked-axis", "bad-node", "input-qty", "twice", "no-cc"])
def test_cli_bad_items_exit_2_name_the_flag_and_write_nothing(generated, tmp_path, capsys,
                                                               extra, message):
    path = generated[0]
    assert main(["codegen", str(path), "-o", str(tmp_path / "gen"), *extra]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"cmsgen: error: {extra[0]}: ") and message in err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("kw,key", [({"inputs": ["b1:y"]}, "inputs"),
                                    ({"outputs": ["b1:99:ux"]}, "outputs"),
                                    ({"inputs": ["b1:z", "b1:z"]}, "inputs"),
                                    ({"cc": "no-such-cc-h10"}, "cc")],
                         ids=["locked-axis", "bad-node", "twice", "no-cc"])
def test_api_errors_name_the_parameter(generated, tmp_path, kw, key):
    with pytest.raises(InputError) as err:
        codegen(generated[0], tmp_path / "gen", **kw)
    assert err.value.key == key and err.value.file is None


@pytest.mark.parametrize("structure_file", ["two_beams.json", "two_beams_output.h"])
def test_api_refuses_to_write_over_the_structure_file(tmp_path, structure_file):
    # out_dir holding the structure file under a name of the library (was: replaced by it)
    path = tmp_path / structure_file
    path.write_text(two_beam_toml())
    with pytest.raises(InputError, match=f"{structure_file} is the structure file") as err:
        codegen(path, tmp_path)
    assert err.value.key == "out_dir"
    assert [p.name for p in tmp_path.iterdir()] == [structure_file]


def test_cli_json(generated, tmp_path, capsys):
    path = generated[0]
    out = tmp_path / "gen"
    assert main(["codegen", str(path), "-o", str(out), "--output", "b1:z", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    n = generated[2].n_dof
    assert (rep["states"], rep["inputs"], rep["outputs"]) == (2 * n, 0, 1)
    assert sorted(rep["files"]) == sorted(str(p) for p in out.iterdir())


@pytest.fixture(scope="module")
def driven(tmp_path_factory):
    """Beam b1 on a free axis x and a driven axis z (prescribed θ(t)), b keeping 4 of its
    fixed-interface modes (not the default 12): a driven structure is built without cmsgen's
    C kernels, so its generated C (compiled at -O2) grows steeply with the coordinates, and
    nothing checked here depends on how many elastic modes b has (11 coordinates, not 19)."""
    tmp = tmp_path_factory.mktemp("cgd")
    path = tmp / "driven.toml"
    b_modes = '[component.b.modes]\nset = "fixed"\nnormal = 4\n'
    path.write_text(two_beam_toml(free_axes='["x"]', extra=b_modes).replace(
        'free_axes = ["x"]', 'free_axes = ["x"]\ndriven_axes = ["z"]'))
    argv = ["codegen", str(path), "-o", str(tmp / "gen"), "--input", "b1:11:uz",
            "--input", "b1:x", "--output", "b1:11:uz:acceleration"]
    with contextlib.redirect_stderr(io.StringIO()) as err:        # its one-line warnings
        assert main(argv) == 0
    sym = symbolic_model(load_structure(path), inputs=[parse_dof_address("b1:11:uz")])
    return path, tmp / "gen" / "libtwo_beams.so", sym, err.getvalue()


def test_driven_axis_names_and_inputs(driven):
    _, lib, sym, _ = driven
    meta = json.loads((lib.parent / "two_beams.json").read_text())
    assert meta["r"] == ["b1:rot_z", "b1:rot_z:rate", "b1:rot_z:acc"]
    assert meta["u"] == ["b1:11:uz", "b1:x"] and len(meta["q"]) == sym.n_q
    for fn, names in (("mass_matrix", ["q", "r"]), ("dynamics", ["x", "u", "r"]),
                      ("energy", ["x", "r"]), ("output", ["x", "u", "r"])):
        assert [i["name"] for i in meta["functions"][fn]["inputs"]] == names


@pytest.mark.parametrize("seed", [0, 1], ids=["s0", "s1"])
def test_driven_axis_functions_equal_symbolic_model(driven, seed):
    """C (x, u, r) against the symbolic model's own functions; the prescribed angle changes
    M; a unit joint torque on the free axis gives M q̈ = e_k at rest."""
    _, lib, sym, _ = driven
    n = sym.n_q
    rng = np.random.default_rng(seed)
    x, r, f = np.r_[0.3 * rng.normal(size=n), rng.normal(size=n)], rng.normal(size=3), \
        rng.normal()
    q = x[:n]
    m_c = np.array(load_function(lib, "mass_matrix")(q, r))
    m_s = np.array(sym.mass_matrix(q, r))
    assert np.abs(m_c - m_s).max() <= 1e-12 * np.abs(m_s).max()
    m_0 = np.array(sym.mass_matrix(q, np.zeros(3)))
    assert np.abs(m_s - m_0).max() > 1e-6 * np.abs(m_s).max()          # θ matters
    got = np.array(load_function(lib, "dynamics")(x, [f, 0.0], r)).ravel()
    ref = np.array(sym.dynamics(x, [f], r)).ravel()
    assert np.abs(got - ref).max() <= 1e-12 * np.abs(ref).max()
    torque = np.array(load_function(lib, "dynamics")(np.zeros(2 * n), [0.0, 1.0],
                                                      np.zeros(3))).ravel()
    k = sym.names.index("b1:rot_x")
    m = np.array(sym.mass_matrix(np.zeros(n), np.zeros(3)))
    assert np.abs(m @ torque[n:] - np.eye(n)[k]).max() <= 1e-12 * np.abs(m).max() * \
        np.abs(torque).max()
    e = np.array(load_function(lib, "energy")(x, r)).ravel()
    assert np.allclose(e, np.array(sym.energy(x, r)).ravel(), rtol=1e-12, atol=0)
    y = np.array(load_function(lib, "output")(x, [f, 0.0], r)).ravel()
    s = load_structure(driven[0])
    row = dof_rows(synthesise(s), [parse_dof_address("b1:11:uz")])[0]
    assert y.shape == (1,) and y[0] == pytest.approx(row @ got[n:], rel=1e-12)


def test_driven_axis_linear_ss_equals_cmsgen_ss(driven):
    """linear_ss at θ = 0, at rest, against ``cmsgen ss`` (same inputs and outputs)."""
    path, lib, sym, _ = driven
    n = sym.n_q
    a, b, c, d = (np.array(v) for v in load_function(lib, "linear_ss").call([]))
    ref = state_space(path, ["b1:11:uz", "b1:x"], ["b1:11:uz:acceleration"]).system
    assert np.abs(a - ref.A).max() <= 1e-8 * np.abs(ref.A).max()
    assert np.abs(b - ref.B).max() <= 1e-8 * np.abs(ref.B).max()
    assert np.abs(c - ref.C).max() <= 1e-8 * np.abs(ref.C).max()
    assert np.abs(d - ref.D).max() <= 1e-8 * np.abs(ref.D).max()
    assert a.shape == (2 * n, 2 * n)


def test_driven_axes_warn_and_strict_refuses(driven, tmp_path, capsys):
    """A structure with driven axes is built without cmsgen's C kernels: a FastPathWarning
    by default; strict=True / --strict turn it into an error (exit 2, one line, nothing
    written)."""

    path = driven[0]
    with pytest.raises(InputError) as err:
        codegen(path, tmp_path / "api", inputs=["b1:11:uz"], strict=True)
    assert err.value.key == "strict" and "driven axes" in str(err.value)
    assert not (tmp_path / "api").exists()
    assert main(["codegen", str(path), "-o", str(tmp_path / "cli"), "--strict"]) == 2
    err_text = capsys.readouterr().err
    assert err_text.startswith("cmsgen: error: --strict: ") and err_text.count("\n") == 1
    assert not (tmp_path / "cli").exists()
    warned = [line for line in driven[3].splitlines() if "driven axes" in line]
    assert warned and warned[0].startswith("cmsgen: warning: ")   # the fixture's build


#: 6 rigid + 2 platform + 4 × 1 panel coordinates: CasADi graphs built in a fraction of a
#: second.
MODEST = {"platform": "fixed:2", "panel": "fixed:1"}


def test_codegen_on_two_workers_equals_serial(two_workers, library_functions, tmp_path):
    """The component reductions as tasks of the session's 2-process cluster: the same mass
    matrix M(q) as in this process (roundoff.WHEREVER_RTOL). No C is compiled."""
    s = with_mode_sets(load_structure(MODELS / "platform_with_panels.toml"), MODEST)
    run = Recording(two_workers)
    for workers in (run, 1):
        with pytest.raises(library_functions.stop):
            codegen(s, tmp_path / "gen", inputs=["panel_left:25:uz"],
                    outputs=["panel_left:25:uz:acceleration"], workers=workers)
    assert "component reductions" in run.labels
    para, serial = library_functions.functions
    n = 12
    for q in (np.zeros(n), np.random.default_rng(0).uniform(-0.3, 0.3, n)):
        assert_same_wherever(np.array(para["mass_matrix"](q)),
                             np.array(serial["mass_matrix"](q)))


def _functions_of(library_functions, entry, path, out):
    with pytest.raises(library_functions.stop):
        if entry == "fmu":
            fmu(path, out / "m.fmu")
        else:
            codegen(path, out / "gen")
    return library_functions.functions[-1]


@pytest.mark.parametrize("entry", ["codegen", "fmu"])
@pytest.mark.parametrize("instance", ["c-2", "arm__x", "_arm"],
                         ids=["dash", "double-underscore", "leading-underscore"])
def test_any_instance_name_the_loader_accepts_builds(library_functions, tmp_path, entry,
                                                     instance):
    """Instance names that are no CasADi function names (a ``-``, ``__``, a leading ``_``) on
    a free joint axis: the internal functions are named by the body's
    index, so codegen and fmu build the same functions as with the name ``b1``."""
    ref_path, path = tmp_path / "ref.toml", tmp_path / "s.toml"
    ref_path.write_text(two_beam_toml(free_axes='["z"]'))
    path.write_text(two_beam_toml(free_axes='["z"]').replace('name = "b1"',
                                                             f'name = "{instance}"'))
    got = _functions_of(library_functions, entry, path, tmp_path)
    ref = _functions_of(library_functions, entry, ref_path, tmp_path)
    n = ref["mass_matrix"].size1_in(0)
    rng = np.random.default_rng(0)
    q, qd = rng.uniform(-0.3, 0.3, n), rng.normal(size=n)
    assert_same_wherever(np.array(got["mass_matrix"](q)), np.array(ref["mass_matrix"](q)))
    u = np.zeros(ref["dynamics"].size1_in(1))
    assert_same_wherever(np.array(got["dynamics"](np.r_[q, qd], u)),
                         np.array(ref["dynamics"](np.r_[q, qd], u)))


@pytest.mark.parametrize(("inputs", "outputs", "told"),
                         [(None, None, "no inputs and no outputs"),
                          (["beam:41:uz"], None, "no outputs"),
                          (None, ["beam:41:uz"], "no inputs")],
                         ids=["neither", "no-outputs", "no-inputs"])
def test_a_library_without_inputs_or_outputs_is_told(tmp_path, monkeypatch, inputs, outputs,
                                                     told):
    """The bundled Timoshenko beam has no [[load]] and no [[output]]: its _linear_ss had B
    of 0 columns and C of 0 rows, without a word."""
    from cmsgen.errors import InputWarning

    class Built(Exception):
        pass

    def names_only(structure, inputs, outputs, **kwargs):
        return {}, {"inputs": list(inputs), "outputs": list(outputs), "states": [],
                    "coordinates": []}

    def stop(*args, **kwargs):
        raise Built

    # the functions are not built: the warning comes once the items are checked
    monkeypatch.setattr("cmsgen.export.dynamics.structure_codegen.model_functions",
                        names_only)
    monkeypatch.setattr("cmsgen.export.emit.codegen.generate_library", stop)
    with pytest.warns(InputWarning, match=told + r" \(the file has no"), \
            pytest.raises(Built):
        codegen(MODELS / "timoshenko_beam.toml", tmp_path / "gen", inputs=inputs,
                outputs=outputs)
    with warnings.catch_warnings():
        warnings.simplefilter("error", InputWarning)          # an FMU does not say it
        with pytest.raises(Built):
            codegen(MODELS / "timoshenko_beam.toml", tmp_path / "gen", inputs=inputs,
                    outputs=outputs, warn_empty=False)
