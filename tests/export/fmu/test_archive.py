"""``cmsgen fmu``: the FMU checked by fmpy (which cmsgen did not write) — validation, names,
and a spin-up simulated by fmpy's CVode against ``solve_ivp`` of the same generated dynamics.

The scenario and the two integrations are those of the documented example
``docs/scripts/simulate.py`` (imported here, so that it is tested too)."""

from __future__ import annotations

import importlib.util
import json
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description  # the fmu extra: pip install -e '.[fmu]'
from fmpy.fmi2 import FMU2Model
from fmpy.validation import validate_fmu

from cmsgen.api.fmu import fmu
from cmsgen.cli.main import main
from cmsgen.errors import InputError
from cmsgen.export.emit import codegen as emit
from cmsgen.export.emit import compiler

_SCRIPT = Path(__file__).resolve().parents[3] / "docs" / "scripts" / "simulate.py"
_spec = importlib.util.spec_from_file_location("simulate_example", _SCRIPT)
sim = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(sim)

COORDS = ["panel:rot_z", "panel:eta1", "panel:eta2"]
STATES = [*COORDS, *(f"{c}_dot" for c in COORDS)]
OUTPUTS = ["panel:7:uy:acceleration", "panel:z:rate"]


def _build(d: Path, version: str) -> tuple[Path, list[tuple[list[str], list[str]]]]:
    """The example's FMU, built through the command line, and the C files of each
    ``compile_sources`` call of the build (sources, kernels)."""
    toml = d / "spin.toml"
    toml.write_text(sim.SPIN_TOML)
    argv = ["fmu", str(toml), "-o", str(d / "spin.fmu"), "--json", "--fmi", version[0]]
    for i in sim.INPUTS:
        argv += ["--input", i]
    for o in sim.OUTPUTS:
        argv += ["--output", o]
    for s, v in sim.X0.items():
        argv += ["--start", f"{s}={v}"]
    for s in STATES:
        argv += ["--nominal", f"{s}={sim.NOMINAL}"]
    calls, compile_sources = [], compiler.compile_sources

    def recording(sources, library, **kw):
        calls.append(([Path(p).name for p in sources],
                      [Path(p).name for p in kw.get("kernels", ())]))
        return compile_sources(sources, library, **kw)

    with pytest.MonkeyPatch.context() as mp:
        for module in (compiler, emit):
            mp.setattr(module, "compile_sources", recording)
        assert main(argv) == 0
    return d / "spin.fmu", calls


@pytest.fixture(scope="module")
def builds(tmp_path_factory):
    """Each FMI version's FMU, built once when first asked for: (folder, FMU, the C files
    compiled, :func:`_build`)."""
    cache: dict[str, tuple] = {}

    def get(version: str) -> tuple[Path, Path]:
        if version not in cache:
            d = tmp_path_factory.mktemp(f"fmu{version[0]}")
            cache[version] = (d, *_build(d, version))
        return cache[version]
    return get


@pytest.fixture(scope="module", params=["2.0", "3.0"], ids=["fmi2", "fmi3"])
def built(request, builds):
    return builds(request.param)


@pytest.fixture(scope="module")
def built2(builds):
    return builds("2.0")


def test_validate_fmu_clean(built):
    assert validate_fmu(str(built[1])) == []


def test_archive_layout(built):
    names = set(zipfile.ZipFile(built[1]).namelist())
    v = read_model_description(str(built[1])).fmiVersion[0]
    platform = {"2": "linux64", "3": "x86_64-linux"}[v]
    assert {"modelDescription.xml", f"binaries/{platform}/spin.so", "resources/spin.json",
            f"sources/fmi{v}_wrapper.c", "sources/cmsgen_fmu_config.h",
            "sources/spin_dynamics.c", f"sources/fmi{v}Functions.h"} <= names


def test_model_description_names_match_json(built):
    md = read_model_description(str(built[1]))
    meta = json.loads(zipfile.ZipFile(built[1]).read("resources/spin.json"))
    by = {c: [v.name for v in md.modelVariables if v.causality == c]
          for c in ("input", "output")}
    states = [d.variable.derivative.name for d in md.derivatives]
    # against the library's <name>.json and, independently, against what was asked for
    assert states == meta["x"] == STATES
    assert by["input"] == meta["u"] == list(sim.INPUTS)
    assert by["output"] == meta["y"] == OUTPUTS
    assert [d.variable.name for d in md.derivatives] == [f"der({s})" for s in STATES]
    assert md.numberOfContinuousStates == 6 and md.numberOfEventIndicators == 0
    start = {v.name: float(v.start) for v in md.modelVariables if v.start is not None}
    assert start == {**dict.fromkeys(STATES, 0.0), **dict.fromkeys(sim.INPUTS, 0.0), **sim.X0}
    if md.fmiVersion.startswith("3"):                 # FMI 3.0: one independent variable
        assert [v.name for v in md.modelVariables if v.causality == "independent"] == ["time"]


def test_simulate_equals_solve_ivp(built):
    """fmpy (CVode, rtol 1e-12, absolute tolerance 1e-12 × nominal 1e-4) against DOP853
    (rtol 1e-12, atol 1e-14) of the very ``spin_dynamics`` in the FMU's binary, at fmpy's
    output points. The reference is good to ~1.5e-11 of each state's peak (DOP853 at rtol
    1e-13, atol 1e-16 differs by that); CVode's global error, measured 1.4e-9 of the peak of
    the 3.49 Hz modal velocity (the worst signal), sets the bound 1e-8."""
    d, path, _ = built
    res = sim.fmu_trajectory(path, [*STATES, *OUTPUTS], {**sim.INPUTS, **sim.X0})
    assert res["time"][0] == 0.0 and np.isclose(res["time"][-1], sim.STOP)
    assert len(res) == round(sim.STOP / sim.INTERVAL) + 1
    x0 = np.array([sim.X0.get(s, 0.0) for s in STATES])
    x_ref, y_ref = sim.reference_trajectory(sim.binary(path, d / "bin"), "spin", x0,
                                            np.array(list(sim.INPUTS.values())), res["time"])
    x = np.column_stack([res[s] for s in STATES])
    y = np.column_stack([res[o] for o in OUTPUTS])
    assert np.abs(x_ref).max(axis=0).min() > 1e-3          # every state moves: a real check
    assert np.all(sim.relative_differences(x, x_ref) <= 1e-8)
    assert np.all(sim.relative_differences(y, y_ref) <= 1e-8)
    # the spin-up itself, against the rigid panel: θ̇(T) = (τ + F_y L) T / J, J = ρ A L³ / 3
    # (the tip force F_y acts in the panel frame, at the lever arm L); the flexible panel's
    # inertia differs from the rigid one's by the deflection squared (< 1e-5 here)
    area = np.pi / 4 * (0.03**2 - 0.026**2)
    inertia = 2700.0 * area * 6.0**3 / 3
    rate = (sim.INPUTS["panel:z"] + sim.INPUTS["panel:7:uy"] * 6.0) * sim.STOP / inertia
    assert x[-1, 3] == pytest.approx(rate, rel=1e-4)


def _instance(path: Path, d: Path, guid: str | None = None) -> FMU2Model:
    md = read_model_description(str(path))
    unzip = d / "unzipped"
    if not unzip.exists():
        zipfile.ZipFile(path).extractall(unzip)
    fmu = FMU2Model(guid=guid or md.guid, unzipDirectory=str(unzip),
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="t")
    return fmu


def test_wrong_guid_is_refused(built2):
    d, path, _ = built2
    fmu = _instance(path, d, guid="{00000000-0000-4000-8000-000000000000}")
    with pytest.raises(Exception, match="instantiate"):
        fmu.instantiate()


@pytest.mark.parametrize("what, initialised, ok", [
    ("state", False, True),          # a start value (the initial state x0) may be set
    ("state", True, False),          # afterwards the states change through the integrator only
    ("input", True, True),
    ("derivative", False, False),
    ("output", False, False),
], ids=["x0", "x-late", "u", "der", "y"])
def test_which_variables_can_be_set(built2, what, initialised, ok):
    d, path, _ = built2
    md = read_model_description(str(path))
    pick = {"state": lambda v: v.name == STATES[0], "input": lambda v: v.causality == "input",
            "derivative": lambda v: v.derivative is not None,
            "output": lambda v: v.causality == "output"}[what]
    var = next(v for v in md.modelVariables if pick(v))
    fmu = _instance(path, d)
    fmu.instantiate()
    try:
        if initialised:
            fmu.setupExperiment(startTime=0.0)
            fmu.enterInitializationMode()
            fmu.exitInitializationMode()
        if ok:
            fmu.setReal([var.valueReference], [0.25])
            assert fmu.getReal([var.valueReference]) == [0.25]
        else:
            with pytest.raises(Exception, match=r"fmi2SetReal failed with status 3"):
                fmu.setReal([var.valueReference], [0.25])
    finally:
        fmu.freeInstance()


@pytest.mark.parametrize("target, message", [
    ("spin.zip", "must end in .fmu"),
    ("folder.fmu/", "is a folder"),
    ("afile/x.fmu", "is not a folder"),
], ids=["suffix", "folder", "parent-is-file"])
def test_bad_output_path_exit_2(tmp_path, capsys, target, message):
    (tmp_path / "folder.fmu").mkdir()
    (tmp_path / "afile").write_text("")
    toml = tmp_path / "spin.toml"
    toml.write_text(sim.SPIN_TOML)
    before = sorted(p.name for p in tmp_path.rglob("*"))
    assert main(["fmu", str(toml), "-o", str(tmp_path / target)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "-o" in err
    assert sorted(p.name for p in tmp_path.rglob("*")) == before      # nothing written


@pytest.fixture(scope="module")
def driven(tmp_path_factory):
    """The example's panel on a driven z axis (r = [θ; θ̇; θ̈] inputs) with one tip force."""
    d = tmp_path_factory.mktemp("fmu_driven")
    toml = d / "spin.toml"
    toml.write_text(sim.SPIN_TOML.replace('free_axes = ["z"]', 'driven_axes = ["z"]'))
    argv = ["fmu", str(toml), "-o", str(d / "spin.fmu"), "--input", "panel:7:uy"]
    for s in ("panel:eta1", "panel:eta2", "panel:eta1_dot", "panel:eta2_dot"):
        argv += ["--nominal", f"{s}={sim.NOMINAL}"]
    assert main(argv) == 0
    return d, d / "spin.fmu"


def test_driven_axis_inputs(driven):
    """The driven angle, rate and acceleration are FMU inputs in the order of ``r`` in
    ``<name>.json``; held at distinct constants (plus the tip force) the FMU equals
    ``solve_ivp`` of ``spin_dynamics(x, u, r)`` to 1e-8 (bound as above)."""
    d, path = driven
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    meta = json.loads(zipfile.ZipFile(path).read("resources/spin.json"))
    inputs = [v.name for v in md.modelVariables if v.causality == "input"]
    assert inputs == [*meta["u"], *meta["r"]] == [
        "panel:7:uy", "panel:rot_z", "panel:rot_z:rate", "panel:rot_z:acc"]
    states = [dv.variable.derivative.name for dv in md.derivatives]
    assert states == meta["x"]
    values = dict(zip(inputs, [0.5, 0.3, 0.4, 0.2], strict=True))
    res = sim.fmu_trajectory(path, states, values, stop=1.0)
    x_ref = _driven_reference(sim.binary(path, d / "bin"), values, inputs, res["time"])
    x = np.column_stack([res[s] for s in states])
    # every state moves: the 1e-8 relative comparison of a state needs it above 1e-6 (the
    # reference's atol 1e-14 over 1e-8); 1e-4 leaves two decades (its sizes follow the
    # modes' sign convention: the force and the drive's inertial load add or partly cancel)
    assert np.abs(x_ref).max(axis=0).min() > 1e-4
    assert np.all(sim.relative_differences(x, x_ref) <= 1e-8)


def _driven_reference(lib: Path, values, inputs, times):
    import casadi as ca
    from scipy.integrate import solve_ivp

    f = ca.external("spin_dynamics", str(lib))
    u, r = [values[inputs[0]]], [values[n] for n in inputs[1:]]
    sol = solve_ivp(lambda _t, x: np.asarray(f(x, u, r)).ravel(), (times[0], times[-1]),
                    np.zeros(4), method="DOP853", rtol=1e-12, atol=1e-14, t_eval=times)
    return sol.y.T


@pytest.mark.parametrize("kwargs, message", [
    ({"start": {"nope": 1.0}}, "'nope' is not a state or an input"),
    ({"nominal": {"th_dot": 0.0}}, "must be positive"),
    ({"nominal": {"tau": 1.0}}, "'tau' is not a state"),
    ({"start": {"th": float("nan")}}, "start value of 'th' must be a finite number"),
    ({"start": {"tau": float("-inf")}}, "start value of 'tau' must be a finite number"),
], ids=["start-name", "nominal-zero", "nominal-input", "start-nan", "start-inf"])
def test_bad_start_or_nominal(tmp_path, kwargs, message):
    """Checked before anything is compiled (the library folder holds only its json)."""
    from cmsgen.errors import InputError
    from cmsgen.export.fmu.archive import build_fmu

    (tmp_path / "demo.json").write_text(json.dumps(
        {"x": ["th", "th_dot"], "u": ["tau"], "y": []}))
    with pytest.raises(InputError, match=message):
        build_fmu(tmp_path, "demo", tmp_path / "demo.fmu", **kwargs)
    assert not (tmp_path / "demo.fmu").exists()


@pytest.mark.parametrize("names", [
    (("a", "a"), (), (), ()),
    (("a", "b"), ("a",), (), ()),
    (("a", "b"), (), (), ("der(a)",)),
], ids=["state-twice", "input-is-state", "output-is-derivative"])
def test_variable_names_unique(names):
    from cmsgen.errors import ModelError
    from cmsgen.export.fmu.archive import FmuVariables

    with pytest.raises(ModelError, match="used twice"):
        FmuVariables(*names)


def test_sources_compile_warning_free(built, tmp_path):
    """The FMU's sources/ under -Wall -Wextra -Werror: cmsgen's own C (the wrapper with the
    header generated for this model, the kernels and their plans, ``compiler.kernels`` of
    the JSON) as clean C99; CasADi's files too but for -Wunused-parameter, which its fixed
    calling convention (arg, res, iw, w, mem) raises in every function that does not use
    them all, in text cmsgen does not edit."""
    import shutil
    import subprocess

    cc = shutil.which("cc")
    assert cc is not None
    with zipfile.ZipFile(built[1]) as z:
        z.extractall(tmp_path, [n for n in z.namelist() if n.startswith("sources/")])
        own = {next(n.name for n in (tmp_path / "sources").glob("fmi*_wrapper.c")),
               *json.loads(z.read("resources/spin.json"))["compiler"]["kernels"]}
    src = tmp_path / "sources"
    assert len(own) == 3                             # the wrapper, the kernels, their plans
    strict = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-O2", "-fPIC", f"-I{src}"]
    for c in sorted(src.glob("*.c")):
        flags = strict if c.name in own else [*strict, "-Wno-unused-parameter"]
        run = subprocess.run([cc, *flags, "-c", str(c), "-o", str(tmp_path / "o.o")],
                             capture_output=True, text=True)
        assert run.returncode == 0, f"{c.name}: {run.stderr}"


def test_sources_are_compiled_once(built):
    """One C build per FMU (was two: the library's lib<name>.so, then the FMU's binary):
    the wrapper and CasADi's files with the FMU's flags, cmsgen's kernels (the JSON's
    ``compiler.kernels``) as kernels, with their own flags (warnings are errors)."""
    calls = built[2]
    meta = json.loads(zipfile.ZipFile(built[1]).read("resources/spin.json"))
    assert len(calls) == 1
    sources, kernels = calls[0]
    assert sorted(kernels) == sorted(meta["compiler"]["kernels"]) == ["cmsgen_kernels.c",
                                                                      "spin_kernels.c"]
    assert sources[0].startswith("fmi") and "spin_dynamics.c" in sources
    assert not set(sources) & set(kernels)


def test_cflags_that_break_the_generated_code_are_named(tmp_path):
    """Flags the compiler probe accepts but the generated code does not build with, on the
    FMU's one build: an input error keyed ``cflags`` (the command line's exit 2), no FMU."""
    toml = tmp_path / "spin.toml"
    toml.write_text(sim.SPIN_TOML)
    bad = ["-O2", "-fPIC", "-Dcasadi_real=void"]
    with pytest.raises(InputError, match="C compilation failed with 'cc -O2 -fPIC "
                       "-Dcasadi_real=void") as err:
        fmu(toml, tmp_path / "spin.fmu", inputs=list(sim.INPUTS), cflags=bad)
    assert err.value.key == "cflags"
    assert not (tmp_path / "spin.fmu").exists()
