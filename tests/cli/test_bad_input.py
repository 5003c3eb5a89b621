"""Every bad or hostile input: exit 2, one line on standard error naming the file and the key
or option, before any work, and no output file created or left half-written.

The corpus is data: one row per case (id, files to create, argv, substrings the one-line
message must hold, substrings it must not hold). Each case runs ``cmsgen.cli.main.main``
in-process in a fresh folder (the working directory), and checks the folder's files are
unchanged afterwards. Closed pipes and Ctrl-C run ``cmsgen`` in a subprocess.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.cli.main import EXIT_INTERRUPTED, EXIT_PIPE, main
from cmsgen.fe.generators import build_generated
from cmsgen.fe.io import read_matrix_market, write_matrix_market, write_nodes

BASE = """\
name = "demo"
root = "hub"

[material.al]
E = 7.0e10
rho = 2700.0

[section.tube]
type = "circular_tube"
outer_diameter = 0.05
thickness = 0.002

[component.hub]
fe = { generator = "beam", length = 2.0, elements = 4, material = "al", section = "tube" }
modes = { set = "fixed", normal = 6 }

[component.arm]
fe = { generator = "beam", length = 1.0, elements = 2, material = "al", section = "tube" }
modes = { set = "fixed", normal = 4 }

[boundary]
clamped = [1]

[[attach]]
name = "arm1"
component = "arm"
parent = "hub"
parent_node = 5
node = 1
free_axes = ["z"]

[[payload]]
instance = "arm1"
node = 3
mass = 1.0

[[load]]
dof = "arm1:3:uz"

[[output]]
dof = "arm1:3:uz"
"""

HUB_FE = ('fe = { generator = "beam", length = 2.0, elements = 4, material = "al", '
          'section = "tube" }')


def _imported_files(elements: int = 2) -> dict[str, str]:
    """K.mtx, M.mtx and n.csv of a beam of ``elements`` elements (default 2: 3 nodes, 18
    DOFs), as text."""
    fe = build_generated({"generator": "beam", "length": 1.0, "elements": elements,
                          "material": {"E": 7e10, "rho": 2700.0},
                          "section": {"type": "circular_tube", "outer_diameter": 0.05,
                                      "thickness": 0.002}}, "fe")
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        write_matrix_market(d / "K.mtx", fe.stiffness)
        write_matrix_market(d / "M.mtx", fe.mass)
        write_nodes(d / "n.csv", fe.node_ids, fe.coords)
        return {n: (d / n).read_text() for n in ("K.mtx", "M.mtx", "n.csv")}


IMPORTED = _imported_files()


#: K.mtx, M.mtx and n.csv of a 300-element beam (1806 DOFs): beyond the dense limits of the
#: eigen-solvers, so shift-invert Lanczos solves it.
IMPORTED_LONG = _imported_files(300)


def _indefinite_mass(files: dict[str, str] = IMPORTED, factor: float = 10.0) -> str:
    """M.mtx of ``files`` with M[0, 6] = M[6, 0] = factor √(M₀₀ M₆₆) (ux of nodes 1 and 2):
    every diagonal entry positive, M indefinite."""
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "M.mtx"
        p.write_text(files["M.mtx"])
        m = read_matrix_market(p).tolil()
        m[0, 6] = m[6, 0] = factor * np.sqrt(m[0, 0] * m[6, 6])
        write_matrix_market(p, m.tocsr())
        return p.read_text()


def _lumped_mass(files: dict[str, str] = IMPORTED) -> str:
    """M.mtx of ``files`` lumped on the translations (each row's sum; rotations massless)."""
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "M.mtx"
        p.write_text(files["M.mtx"])
        m = read_matrix_market(p)
        lumped = np.asarray(m.sum(axis=1)).ravel() * np.tile([1.0] * 3 + [0.0] * 3,
                                                              m.shape[0] // 6)
        write_matrix_market(p, sp.diags(lumped).tocsr())
        return p.read_text()


INDEFINITE_M = _indefinite_mass()
INDEFINITE_M_LONG = _indefinite_mass(IMPORTED_LONG)
#: Barely indefinite (1.5 √(M₀₀ M₆₆)): its negative-mass direction misses the modes eig and
#: frf keep, which accepted it (exit 0, no warning) before M was checked on import.
INDEFINITE_M_MILD = _indefinite_mass(factor=1.5)


def _negated_stiffness_entry(files: dict[str, str] = IMPORTED) -> str:
    """K.mtx of ``files`` with K[0, 0] (ux of node 1) of the wrong sign: K indefinite, one
    eigenvalue of (K, M) far below 0 (-3.3e8 rad²/s²), the rest as before."""
    with tempfile.TemporaryDirectory() as tmp:
        p = Path(tmp) / "K.mtx"
        p.write_text(files["K.mtx"])
        k = read_matrix_market(p).tolil()
        k[0, 0] = -k[0, 0]
        write_matrix_market(p, k.tocsr())
        return p.read_text()


#: An imported K with one diagonal entry of the wrong sign: the free set's Lanczos never saw
#: its negative eigenvalue and dropped it with the rigid-body modes (eig, frf, modes: exit 0,
#: 5 rigid-body modes of a free structure; ss, codegen: 'frame: the root mode set has 5 rigid
#: columns, expected 6', no file named, after two warnings).
INDEFINITE_K = _negated_stiffness_entry()
IMP_TOML = """\
name = "imp"
root = "frame"

[component.frame]
fe = { stiffness = "K.mtx", mass = "M.mtx", nodes = "n.csv" }
modes = { set = "free", normal = 4 }
"""
#: The imported 2-element beam with a lumped mass, clamped at node 1, a payload with inertia
#: on node 2 appended in the synthesis only: its fixed-set eigenproblem has the 6
#: translations of nodes 2 and 3 (the rotations are massless there, not in the synthesis).
LUMPED_TOML = IMP_TOML.replace('set = "free", normal = 4', 'set = "fixed", normal = 7') + """
[boundary]
clamped = [1]

[[payload]]
instance = "frame"
node = 2
mass = 1.0
inertia = [1.0, 2.0, 3.0]
in_modes = false
"""
LUMPED = {**IMPORTED, "M.mtx": _lumped_mass(), "s.toml": LUMPED_TOML}
GARBAGE = bytes(range(256)) * 8 + b"\x00\xff\xfe" * 100
try:            # ansys-mapdl-reader's example .full and .rst (a 1 × 1 × 5 block of hexahedra)
    from ansys.mapdl.reader import examples as _ansys_examples
    ANSYS_FULL = Path(_ansys_examples.fullfile).read_bytes()
    ANSYS_RST = Path(_ansys_examples.rstfile).read_bytes()
except ImportError:                 # the optional reader: its rows are left out
    ANSYS_FULL = ANSYS_RST = None
#: pyNastran's test superelement (11 boundary grids, 39 modal coordinates) as OP4 text.
SE_OP4 = (Path(__file__).parents[1] / "data" / "nastran" / "se_test_n11.op4").read_text()


@dataclass(frozen=True)
class Case:
    """One bad input: ``files`` (name → text, bytes, or None for a folder) in a fresh folder,
    ``argv`` run there; exit 2 with every ``expect`` substring and no ``absent`` one."""

    id: str
    argv: tuple[str, ...]
    expect: tuple[str, ...]
    files: dict = field(default_factory=dict)
    absent: tuple[str, ...] = ()
    root_skip: bool = False           # a read-only folder does not stop root
    setup: Callable[[Path], None] | None = None     # what files cannot say (links, FIFOs)


def base(old: str = "", new: str = "", extra: str = "") -> dict:
    """The base structure file with ``old`` replaced by ``new`` (which must occur)."""
    if old:
        assert old in BASE, old
    return {"s.toml": (BASE.replace(old, new, 1) if old else BASE) + extra}


def hub_fe(**changes: str) -> dict:
    """The base file with keys of the hub's ``fe`` table changed (raw TOML values)."""
    fe = HUB_FE
    for k, v in changes.items():
        if f"{k} = " in fe:
            start = fe.index(f"{k} = ")
            end = fe.index(",", start) if "," in fe[start:] else fe.index(" }", start)
            fe = fe[:start] + f"{k} = {v}" + fe[end:]
        else:
            fe = fe.replace(" }", f", {k} = {v} }}")
    return base(HUB_FE, fe)


def material(key: str, value: str) -> dict:
    return base(f"{key} = " + {"E": "7.0e10", "rho": "2700.0"}.get(key, ""), f"{key} = {value}") \
        if key in ("E", "rho") else base("rho = 2700.0", f"rho = 2700.0\n{key} = {value}")


def section(extra: str) -> dict:
    return base("thickness = 0.002", extra)


def imported(toml: str | None = None, **files: str | bytes | None) -> dict:
    out: dict = {"s.toml": IMP_TOML if toml is None else toml, **IMPORTED}
    for name, content in files.items():
        out[name.replace("_", ".")] = content
    return out


def mtx(header: str, *lines: str) -> str:
    return "%%MatrixMarket matrix coordinate " + header + "\n" + "\n".join(lines) + "\n"


CHECK = ("check", "s.toml")
S = "s.toml"
FRF = ("frf", S, "--force", "arm1:3:uz", "--response", "arm1:3:uz", "--fmin", "1",
       "--fmax", "10", "--points", "5")
SS = ("ss", S, "-o", "out.npz", "--input", "arm1:3:uz", "--output", "arm1:3:uz")
SWEEP = ("sweep", S, "--attach", "arm1", "--axis", "z", "--angles", "0:90:45")
CODEGEN = ("codegen", S, "-o", "gen")
#: A file name of the form of a mode-set cache entry, <SHA-256>.npz.
CACHE_ENTRY = "0123456789abcdef" * 4 + ".npz"
FMU = ("fmu", S, "-o", "m.fmu")
#: export-component of the arm, attached without free axes (its joint node the boundary).
EXPORT = ("export-component", S, "--component", "arm", "-o", "arm.op4")
FIXED_ARM = 'free_axes = ["z"]\n'

#: The base structure clamped, without free joint axes, keeping no normal modes.
NO_COORDINATES = {S: BASE.replace(FIXED_ARM, "").replace("normal = 6 }", "normal = 0 }")
                  .replace("normal = 4 }", "normal = 0 }")}


#: frf of the imported beam (IMP_TOML, free), tip to tip.
IMP_FRF = ("frf", S, "--force", "frame:3:uz", "--response", "frame:3:uz", "--fmin", "1",
           "--fmax", "2", "--points", "2")
#: The base structure whose arm is imported from the files export-component writes for it
#: (arm_K.mtx, arm_M.mtx, arm_nodes.csv), attached without free axes.
EXPORTED_ARM = {
    "s.toml": BASE.replace(FIXED_ARM, "").replace(
        'fe = { generator = "beam", length = 1.0, elements = 2, material = "al", '
        'section = "tube" }',
        'fe = { stiffness = "arm_K.mtx", mass = "arm_M.mtx", nodes = "arm_nodes.csv" }'),
    "arm_K.mtx": IMPORTED["K.mtx"], "arm_M.mtx": IMPORTED["M.mtx"],
    "arm_nodes.csv": IMPORTED["n.csv"]}


def frf(**opts: str) -> tuple[str, ...]:
    argv = list(FRF)
    for k, v in opts.items():
        flag = "--" + k.replace("_", "-")
        if flag in argv:
            argv[argv.index(flag) + 1] = v
        else:
            argv += [flag, v]
    return tuple(argv)


def with_opt(argv: tuple[str, ...], flag: str, value: str) -> tuple[str, ...]:
    a = list(argv)
    if flag in a:
        a[a.index(flag) + 1] = value
        return tuple(a)
    return (*a, flag, value)


C = Case
CASES = [
    # --- the structure file itself ---
    C("file-missing", ("check", "none.toml"), ("none.toml", "file not found")),
    # an empty FILE is blamed on FILE, not on the API's parameter name (path) or on -o
    C("file-name-empty-eig", ("eig", ""), ("FILE: give a file name",), absent=("path:",)),
    C("file-name-empty-ss", ("ss", "", "-o", "o.npz", "--input", "a:1:ux", "--output",
                             "a:1:ux"), ("FILE: give a file name",), absent=("-o:",)),
    C("file-is-folder", CHECK, (S, "folder"), {S: None}),
    C("file-empty", CHECK, (S, "name", "required key is missing"), {S: ""}),
    C("file-not-utf8", CHECK, (S, "line 2", "not UTF-8"),
      {S: b'name = "demo"\nroot = "\xff\xfe"\n'}),
    C("file-binary-garbage", CHECK, (S, "not UTF-8"), {S: GARBAGE}),
    C("file-nul-byte", CHECK, (S, "NUL"), {S: 'name = "demo"\n\x00\n'}),
    C("file-bad-toml", CHECK, (S, "invalid TOML"), {S: "name = \n"}),
    C("file-deep-arrays", CHECK, (S, "nested too deeply"), {S: "x = " + "[" * 100_000}),
    C("file-deep-tables", CHECK, (S, "nested too deeply"),
      {S: "x = " + "{a = " * 100_000 + "1" + "}" * 100_000}),
    C("file-symlink-loop", ("check", "loop.toml"), ("loop.toml", "symbolic links"),
      setup=lambda d: (d / "loop.toml").symlink_to("loop.toml")),
    C("file-fifo", ("check", "fifo.toml"), ("fifo.toml", "not a regular file"),
      setup=lambda d: os.mkfifo(d / "fifo.toml")),
    C("file-device", ("check", os.devnull), (os.devnull, "not a regular file")),
    C("file-huge", CHECK, (S, "too big"), {S: "# " + "x" * (65 * 2**20) + "\n"}),
    C("top-unknown-key", CHECK, (S, "componnet", "did you mean 'component'"),
      base(extra="[componnet.x]\n")),
    C("name-not-identifier", CHECK, (S, "name", "not a valid C identifier"),
      base('name = "demo"', 'name = "my demo"')),
    C("name-double-underscore", CHECK, (S, "name", "cannot prefix the generated functions"),
      base('name = "demo"', 'name = "my__demo"')),
    C("name-leading-underscore", CHECK, (S, "name", "start with a letter"),
      base('name = "demo"', 'name = "_demo"')),
    C("name-trailing-underscore", CHECK, (S, "name", "do not end in _"),
      base('name = "demo"', 'name = "demo_"')),
    C("name-not-string", CHECK, (S, "name", "expected a string"),
      base('name = "demo"', "name = 3")),
    C("root-unknown", CHECK, (S, "root", "'nub'"), base('root = "hub"', 'root = "nub"')),
    C("components-empty", CHECK, (S, "component", "at least one"),
      {S: 'name = "d"\nroot = "x"\ncomponent = {}\n'}),
    C("components-not-table", CHECK, (S, "component", "expected a table"),
      {S: 'name = "d"\nroot = "x"\ncomponent = 3\n'}),
    C("component-not-table", CHECK, (S, "component.x", "expected a table"),
      {S: 'name = "d"\nroot = "x"\n[component]\nx = 3\n'}),
    C("component-fe-and-continuous", CHECK, (S, "component.hub", "exactly one"),
      base("modes = { set = \"fixed\", normal = 6 }",
           'continuous = { type = "beam", length = 1.0, material = "al", section = "tube" }')),
    C("component-no-fe", CHECK, (S, "component.hub", "exactly one"), base(HUB_FE, "")),
    C("fe-no-generator", CHECK, (S, "component.hub.fe", "generator"),
      base(HUB_FE, "fe = { length = 2.0 }")),
    C("fe-unknown-generator", CHECK, (S, "component.hub.fe.generator", "'bean'"),
      hub_fe(generator='"bean"')),
    C("fe-unknown-key", CHECK, (S, "component.hub.fe.lenght", "did you mean 'length'"),
      hub_fe(lenght="2.0")),
    C("fe-not-table", CHECK, (S, "component.hub.fe", "expected a table"),
      base(HUB_FE, "fe = 3")),
    C("elements-zero", CHECK, (S, "component.hub.fe.elements", "at least 1"),
      hub_fe(elements="0")),
    C("elements-negative", CHECK, (S, "component.hub.fe.elements", "at least 1"),
      hub_fe(elements="-3")),
    C("elements-float", CHECK, (S, "component.hub.fe.elements", "integer"),
      hub_fe(elements="1.5")),
    C("elements-string", CHECK, (S, "component.hub.fe.elements", "integer"),
      hub_fe(elements='"4"')),
    C("elements-bool", CHECK, (S, "component.hub.fe.elements", "integer"),
      hub_fe(elements="true")),
    C("elements-1e9", CHECK, (S, "component.hub.fe.elements", "memory", "available"),
      hub_fe(elements="1_000_000_000")),
    C("elements-int64-max", CHECK, (S, "component.hub.fe.elements", "memory"),
      hub_fe(elements="9223372036854775807")),
    C("elements-beyond-int64", CHECK, (S, "component.hub.fe.elements", "memory"),
      hub_fe(elements="99999999999999999999999")),
    C("solid-elements-8e9", CHECK, (S, "component.hub.fe.elements", "hexahedra", "memory"),
      base(HUB_FE, 'fe = { generator = "solid_block", size = [1.0, 1.0, 1.0], '
                   'elements = [2000, 2000, 2000], material = "al" }')),
    # eig counts a generated component's DOFs from its layout before building it: the
    # layout of a huge truss or panel was built first (OverflowError, exit 1, or gigabytes)
    C("eig-spaceframe-bays-int64-max", ("eig", S), (S, "component.hub.fe", "memory"),
      base(HUB_FE, 'fe = { generator = "spaceframe", length = 2.0, width = 1.0, height = 1.0, '
                   'bays = 9223372036854775807, material = "al", section = "tube" }')),
    C("eig-spaceframe-bays-1e9", ("eig", S), (S, "component.hub.fe", "memory"),
      base(HUB_FE, 'fe = { generator = "spaceframe", length = 2.0, width = 1.0, height = 1.0, '
                   'bays = 1_000_000_000, material = "al", section = "tube" }')),
    C("eig-spine-nx-int64-max", ("eig", S), (S, "component.hub.fe.nx", "memory"),
      base(HUB_FE, 'fe = { generator = "panel", layout = "spine", length = 2.0, '
                   'nx = 9223372036854775807, material = "al", section = "tube" }')),
    C("eig-grid-ny-1e9", ("eig", S), (S, "component.hub.fe", "memory"),
      base(HUB_FE, 'fe = { generator = "panel", length = 2.0, width = 1.0, nx = 4, '
                   'ny = 1_000_000_000, material = "al", section = "tube" }')),
    # a truss 1.5e-12 m wide beside 0.7 m diagonals: no reliable factorisation of its K (this
    # one: exit 0, fe-eig 'MODES MISSED'; on platform_two_panels.toml fe-eig exit 1 SolverError)
    *(C(f"spaceframe-width-1e-12-{argv[0]}", argv, (S, "component.hub.fe", "ratio below 1e-09"),
        base(HUB_FE, 'fe = { generator = "spaceframe", length = 30.0, width = 1.5e-12, '
                     'height = 1.5, bays = 20, subdivisions = 3, material = "al", '
                     'section = "tube" }')) for argv in (CHECK, ("fe-eig", S))),
    C("length-zero", CHECK, (S, "component.hub.fe.length", "positive"), hub_fe(length="0.0")),
    C("length-negative", CHECK, (S, "component.hub.fe.length", "positive"),
      hub_fe(length="-2.0")),
    C("length-nan", CHECK, (S, "component.hub.fe.length", "finite"), hub_fe(length="nan")),
    C("length-inf", CHECK, (S, "component.hub.fe.length", "finite"), hub_fe(length="inf")),
    C("length-string", CHECK, (S, "component.hub.fe.length", "number"),
      hub_fe(length='"2"')),
    C("length-huge", CHECK, (S, "component.hub.fe.length", "above"), hub_fe(length="1e307")),
    C("length-1e6-overflow-free", CHECK, (S, "component.hub.fe.length", "above"),
      hub_fe(length="2e6")),
    C("length-array", CHECK, (S, "component.hub.fe.length", "number"),
      hub_fe(length="[2.0]")),
    C("direction-zero", CHECK, (S, "component.hub.fe.direction", "zero"),
      hub_fe(direction="[0, 0, 0]")),
    C("direction-short", CHECK, (S, "component.hub.fe.direction", "3 finite numbers"),
      hub_fe(direction="[1, 0]")),
    C("direction-nan", CHECK, (S, "component.hub.fe.direction", "3 finite numbers"),
      hub_fe(direction="[1, 0, nan]")),
    C("reference-parallel", CHECK, (S, "component.hub.fe.reference", "parallel"),
      hub_fe(reference="[2, 0, 0]")),
    C("first-node-string", CHECK, (S, "component.hub.fe.first_node", "integer"),
      hub_fe(first_node='"a"')),
    C("origin-inf", CHECK, (S, "component.hub.fe.origin", "finite"),
      hub_fe(origin="[0, 0, inf]")),
    # --- materials ---
    C("E-1e308", CHECK, (S, "material.al.E", "above"), material("E", "1e308")),
    C("E-huge", CHECK, (S, "material.al.E", "above"), material("E", "1e20")),
    C("E-negative", CHECK, (S, "material.al.E", "positive"), material("E", "-7e10")),
    C("E-zero", CHECK, (S, "material.al.E", "positive"), material("E", "0.0")),
    C("E-nan", CHECK, (S, "material.al.E", "finite"), material("E", "nan")),
    C("E-inf", CHECK, (S, "material.al.E", "finite"), material("E", "inf")),
    C("E-string", CHECK, (S, "material.al.E", "number"), material("E", '"stiff"')),
    C("rho-zero", CHECK, (S, "material.al.rho", "positive"), material("rho", "0.0")),
    C("rho-1e300", CHECK, (S, "material.al.rho", "above"), material("rho", "1e300")),
    C("rho-negative-inf", CHECK, (S, "material.al.rho", "finite"), material("rho", "-inf")),
    # a density whose mass matrix leaves floating point: eig/sweep were exit 1 ("array must
    # not contain infs or NaNs", IndexError), ss a keyless "needs at least one input"
    C("rho-1e-300", CHECK, (S, "material.al.rho", "below 1e-100"), material("rho", "1e-300")),
    C("rho-2e-308-eig", ("eig", S), (S, "material.al.rho", "below 1e-100"),
      material("rho", "2.2e-308")),
    C("E-7e-290", CHECK, (S, "material.al.E", "below 1e-100"), material("E", "7.2e-290")),
    C("G-1e-300", CHECK, (S, "material.al.G", "below 1e-100"), material("G", "1e-300")),
    C("nu-half", CHECK, (S, "material.al.nu", "(-1, 0.5)"), material("nu", "0.5")),
    C("nu-minus-one", CHECK, (S, "material.al.nu", "(-1, 0.5)"), material("nu", "-1.0")),
    C("G-negative", CHECK, (S, "material.al.G", "positive"), material("G", "-1.0")),
    C("G-huge", CHECK, (S, "material.al.G", "above"), material("G", "1e300")),
    C("material-unknown-key", CHECK, (S, "material.al.Young", "allowed"),
      material("Young", "1.0")),
    C("material-missing-E", CHECK, (S, "material.al.E", "required"),
      base("E = 7.0e10\n", "")),
    C("material-unknown-name", CHECK, (S, "component.hub.fe.material", "unknown material"),
      hub_fe(material='"steel"')),
    C("material-number", CHECK, (S, "component.hub.fe.material", "expected a material"),
      hub_fe(material="3")),
    C("material-table-not-table", CHECK, (S, "material.al", "expected a table"),
      {S: BASE.replace("[material.al]\nE = 7.0e10\nrho = 2700.0\n", "material = { al = 3 }\n")}),
    # --- sections ---
    C("section-unknown-type", CHECK, (S, "section.tube.type", "'square'"),
      base('type = "circular_tube"', 'type = "square"')),
    C("section-thickness-negative", CHECK, (S, "section.tube.thickness", "positive"),
      section("thickness = -0.002")),
    C("section-thickness-too-big", CHECK, (S, "section.tube.thickness", "outer radius"),
      section("thickness = 0.03")),
    C("section-thickness-nan", CHECK, (S, "section.tube.thickness", "finite"),
      section("thickness = nan")),
    C("section-diameter-huge", CHECK, (S, "section.tube.outer_diameter", "above"),
      base("outer_diameter = 0.05", "outer_diameter = 1e200")),
    C("section-general-J-huge", CHECK, (S, "component.hub.fe.section.J", "above"),
      hub_fe(section='{ type = "general", A = 1e-3, Iy = 1e-8, Iz = 1e-8, J = 1e300 }')),
    C("section-unknown-name", CHECK, (S, "component.hub.fe.section", "unknown section"),
      hub_fe(section='"pipe"')),
    C("section-general-A-zero", CHECK, (S, "component.hub.fe.section.A", "positive"),
      hub_fe(section='{ type = "general", A = 0.0, Iy = 1e-8, Iz = 1e-8, J = 2e-8 }')),
    C("section-general-missing-J", CHECK, (S, "component.hub.fe.section.J", "required"),
      hub_fe(section='{ type = "general", A = 1e-3, Iy = 1e-8, Iz = 1e-8 }')),
    C("section-general-Iy-inf", CHECK, (S, "component.hub.fe.section.Iy", "finite"),
      hub_fe(section='{ type = "general", A = 1e-3, Iy = inf, Iz = 1e-8, J = 2e-8 }')),
    # --- modes ---
    C("modes-set-unknown", CHECK, (S, "component.hub.modes.set", "'fixd'"),
      base('set = "fixed", normal = 6', 'set = "fixd", normal = 6')),
    C("modes-normal-negative", CHECK, (S, "component.hub.modes.normal", "at least 0"),
      base("normal = 6", "normal = -1")),
    C("modes-normal-string", CHECK, (S, "component.hub.modes.normal", '"all"'),
      base("normal = 6", 'normal = "many"')),
    C("modes-normal-float", CHECK, (S, "component.hub.modes.normal", "integer"),
      base("normal = 6", "normal = 1.5")),
    C("modes-normal-1000-check", CHECK, (S, "component.hub.modes.normal", "at most 19"),
      base("normal = 6", "normal = 1000")),
    C("modes-normal-1000-eig", ("eig", S), (S, "component.hub.modes.normal", "at most 19"),
      base("normal = 6", "normal = 1000")),
    C("modes-normal-payload-not-in-modes", ("eig", S),
      (S, "component.frame.modes.normal", "7 normal modes asked", "at most 6"), LUMPED),
    C("modes-normal-arm-too-many", CHECK, (S, "component.arm.modes.normal", "at most"),
      base("normal = 4", "normal = 13")),
    C("modes-unknown-key", CHECK, (S, "component.hub.modes.count", "allowed"),
      base("normal = 6 }", "normal = 6, count = 3 }")),
    C("modes-imaginary-not-list", CHECK, (S, "component.hub.modes.imaginary", "node ids"),
      base("normal = 6 }", "normal = 6, imaginary = 3 }")),
    C("modes-imaginary-unknown-node", CHECK, (S, "component.arm.modes.imaginary[0]", "node 99"),
      base('set = "fixed", normal = 4', 'set = "constraint", normal = 4, imaginary = [99]')),
    C("modes-redundant-determinate", CHECK, (S, "component.arm.modes", "redundant"),
      base('set = "fixed", normal = 4', 'set = "redundant", normal = 4')),
    # --- boundary ---
    C("clamped-unknown-node", CHECK, (S, "boundary.clamped[0]", "node 99"),
      base("clamped = [1]", "clamped = [99]")),
    C("clamped-duplicate", CHECK, (S, "boundary.clamped", "twice"),
      base("clamped = [1]", "clamped = [1, 1]")),
    C("clamped-not-list", CHECK, (S, "boundary.clamped", "node ids"),
      base("clamped = [1]", "clamped = 1")),
    C("clamped-strings", CHECK, (S, "boundary.clamped", "node ids"),
      base("clamped = [1]", 'clamped = ["1"]')),
    C("boundary-unknown-key", CHECK, (S, "boundary.fixed", "unknown key"),
      base("clamped = [1]", "clamped = [1]\nfixed = [2]")),
    # --- attachments ---
    C("attach-unknown-component", CHECK, (S, "attach[0].component", "'arn'"),
      base('component = "arm"', 'component = "arn"')),
    C("attach-unknown-parent", CHECK, (S, "attach[0].parent", "'hib'"),
      base('parent = "hub"', 'parent = "hib"')),
    C("attach-parent-node-99", CHECK, (S, "attach[0].parent_node", "node 99"),
      base("parent_node = 5", "parent_node = 99")),
    C("attach-node-99", CHECK, (S, "attach[0].node", "node 99"),
      base("node = 1\nfree", "node = 99\nfree")),
    C("attach-name-is-root", CHECK, (S, "attach[0].name", "duplicate"),
      base('name = "arm1"', 'name = "hub"')),
    C("attach-duplicate-names", CHECK, (S, "attach[1].name", "duplicate"),
      base(extra='[[attach]]\nname = "arm1"\ncomponent = "arm"\nparent = "hub"\n'
                 'parent_node = 3\nnode = 1\n')),
    C("attach-cycle", CHECK, (S, "attach", "cycle"),
      base(extra='[[attach]]\nname = "a"\ncomponent = "arm"\nparent = "b"\nparent_node = 3\n'
                 'node = 1\n[[attach]]\nname = "b"\ncomponent = "arm"\nparent = "a"\n'
                 'parent_node = 3\nnode = 1\n')),
    C("attach-self-parent", CHECK, (S, "attach[1]", "cycle a -> a"),
      base(extra='[[attach]]\nname = "a"\ncomponent = "arm"\nparent = "a"\nparent_node = 3\n'
                 'node = 1\n')),
    C("attach-free-axis-unknown", CHECK, (S, "attach[0].free_axes", "'w'"),
      base('free_axes = ["z"]', 'free_axes = ["w"]')),
    C("attach-free-axis-twice", CHECK, (S, "attach[0].free_axes", "twice"),
      base('free_axes = ["z"]', 'free_axes = ["z", "z"]')),
    C("attach-missing-component", CHECK, (S, "attach[0].component", "required"),
      base('component = "arm"\n', "")),
    C("attach-not-array", CHECK, (S, "attach", "array of tables"),
      {S: BASE.split("[material.al]")[0] + 'attach = 3\n[material.al]'
       + BASE.split("[material.al]")[1].split("[[attach]]")[0]}),
    C("attach-orientation-nan", CHECK, (S, "attach[0].orientation.angles", "finite"),
      base('free_axes = ["z"]', 'free_axes = ["z"]\norientation = { angles = [0, nan, 0] }')),
    C("attach-orientation-sequence", CHECK, (S, "attach[0].orientation.sequence", "'abc'"),
      base('free_axes = ["z"]', 'free_axes = ["z"]\norientation = { sequence = "abc" }')),
    C("attach-orientation-unknown-key", CHECK, (S, "attach[0].orientation.angle",
                                                "did you mean"),
      base('free_axes = ["z"]', 'free_axes = ["z"]\norientation = { angle = [0, 0, 0] }')),
    C("attach-free-and-driven", CHECK, (S, "attach[0].driven_axes", "both free and driven"),
      base('free_axes = ["z"]', 'free_axes = ["z"]\ndriven_axes = ["z"]')),
    C("attach-node-not-integer", CHECK, (S, "attach[0].node", "integer"),
      base("node = 1\nfree", 'node = "1"\nfree')),
    C("attach-unknown-key", CHECK, (S, "attach[0].nodes", "did you mean"),
      base("node = 1\nfree", "node = 1\nnodes = 1\nfree")),
    C("attach-name-bad-chars", CHECK, (S, "attach[0].name", "letters"),
      base('name = "arm1"', 'name = "arm 1"')),
    # --- payloads ---
    C("payload-unknown-instance", CHECK, (S, "payload[0].instance", "'arm2'"),
      base('instance = "arm1"', 'instance = "arm2"')),
    C("payload-node-99", CHECK, (S, "payload[0].node", "node 99"),
      base("node = 3\nmass", "node = 99\nmass")),
    C("payload-mass-negative", CHECK, (S, "payload[0].mass", "positive"),
      base("mass = 1.0", "mass = -1.0")),
    C("payload-mass-zero", CHECK, (S, "payload[0].mass", "positive"),
      base("mass = 1.0", "mass = 0.0")),
    C("payload-mass-nan", CHECK, (S, "payload[0].mass", "finite"),
      base("mass = 1.0", "mass = nan")),
    C("payload-mass-inf", CHECK, (S, "payload[0].mass", "finite"),
      base("mass = 1.0", "mass = inf")),
    C("payload-mass-string", CHECK, (S, "payload[0].mass", "number"),
      base("mass = 1.0", 'mass = "1"')),
    C("payload-mass-huge", CHECK, (S, "payload[0].mass", "above"),
      base("mass = 1.0", "mass = 1e300")),
    C("payload-inertia-asymmetric", CHECK, (S, "payload[0].inertia", "symmetric"),
      base("mass = 1.0", "mass = 1.0\ninertia = [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]")),
    C("payload-inertia-negative", CHECK, (S, "payload[0].inertia", "positive semi-definite"),
      base("mass = 1.0", "mass = 1.0\ninertia = [-1, 1, 1]")),
    C("payload-inertia-triangle", CHECK, (S, "payload[0].inertia", "triangle"),
      base("mass = 1.0", "mass = 1.0\ninertia = [1, 1, 5]")),
    C("payload-inertia-shape", CHECK, (S, "payload[0].inertia", "3 finite numbers"),
      base("mass = 1.0", "mass = 1.0\ninertia = [1, 1]")),
    C("payload-inertia-nan", CHECK, (S, "payload[0].inertia", "finite"),
      base("mass = 1.0", "mass = 1.0\ninertia = [1, nan, 1]")),
    C("payload-offset-short", CHECK, (S, "payload[0].offset", "3 finite numbers"),
      base("mass = 1.0", "mass = 1.0\noffset = [0, 0]")),
    C("payload-offset-huge", CHECK, (S, "payload[0].offset", "above"),
      base("mass = 1.0", "mass = 1.0\noffset = [1e200, 0, 0]")),
    C("payload-not-array", CHECK, (S, "payload", "array of tables"),
      {S: BASE.split("[material.al]")[0] + 'payload = 3\n[material.al]'
       + BASE.split("[material.al]")[1].split("[[payload]]")[0]}),
    # --- loads, outputs, damping ---
    C("load-dof-no-dof", CHECK, (S, "load[0].dof", "INSTANCE:NODE:DOF"),
      base('dof = "arm1:3:uz"\n\n[[output]]', 'dof = "arm1:3"\n\n[[output]]')),
    C("load-dof-unknown-dof", CHECK, (S, "load[0].dof", "unknown DOF 'uw'"),
      base('dof = "arm1:3:uz"\n\n[[output]]', 'dof = "arm1:3:uw"\n\n[[output]]')),
    C("load-dof-unknown-instance", CHECK, (S, "load[0].dof", "unknown instance 'arm9'"),
      base('dof = "arm1:3:uz"\n\n[[output]]', 'dof = "arm9:3:uz"\n\n[[output]]')),
    C("load-dof-node-99", CHECK, (S, "load[0].dof", "node 99"),
      base('dof = "arm1:3:uz"\n\n[[output]]', 'dof = "arm1:99:uz"\n\n[[output]]')),
    C("load-dof-node-text", CHECK, (S, "load[0].dof", "node must be an integer", "'x'"),
      base('dof = "arm1:3:uz"\n\n[[output]]', 'dof = "arm1:x:uz"\n\n[[output]]')),
    C("load-amplitude-nan", CHECK, (S, "load[0].amplitude", "finite"),
      base('dof = "arm1:3:uz"\n\n[[output]]',
           'dof = "arm1:3:uz"\namplitude = nan\n\n[[output]]')),
    C("load-dof-number", CHECK, (S, "load[0].dof", "expected a string"),
      base('dof = "arm1:3:uz"\n\n[[output]]', 'dof = 3\n\n[[output]]')),
    C("output-quantity-unknown", CHECK, (S, "output[0].quantity", "'jerk'"),
      base(extra='quantity = "jerk"\n')),
    C("output-dof-unknown-dof", CHECK, (S, "output[0].dof", "unknown DOF"),
      {S: BASE[: BASE.rindex('dof = "arm1:3:uz"')] + 'dof = "arm1:3:q"\n'}),
    C("damping-structural-negative", CHECK, (S, "component.hub.damping.structural",
                                             "negative"),
      base("normal = 6 }", "normal = 6 }\ndamping = { structural = -0.1 }")),
    C("damping-structural-nan", CHECK, (S, "component.hub.damping.structural", "finite"),
      base("normal = 6 }", "normal = 6 }\ndamping = { structural = nan }")),
    C("damping-structural-1e300", FRF, (S, "component.hub.damping.structural", "above 200"),
      base("normal = 6 }", "normal = 6 }\ndamping = { structural = 1e300 }")),
    C("damping-structural-zeta-150", SS, (S, "component.hub.damping.structural", "ζ = g/2"),
      base("normal = 6 }", "normal = 6 }\ndamping = { structural = 300 }")),
    C("damper-c-1e300", FRF, (S, "component.hub.damping.dampers[0].c", "above 1e+15"),
      base("normal = 6 }", 'normal = 6 }\ndamping = { dampers = [{ node_a = 2, dof = "uz",'
                           ' c = 1e300 }] }')),
    C("damper-c-zero", CHECK, (S, "component.hub.damping.dampers[0].c", "positive"),
      base("normal = 6 }", 'normal = 6 }\ndamping = { dampers = [{ node_a = 2, dof = "uz",'
                           ' c = 0.0 }] }')),
    C("damper-dof-unknown", CHECK, (S, "component.hub.damping.dampers[0].dof", "'uq'"),
      base("normal = 6 }", 'normal = 6 }\ndamping = { dampers = [{ node_a = 2, dof = "uq",'
                           ' c = 1.0 }] }')),
    C("damper-node-99", CHECK, (S, "component.hub.damping.dampers[0]", "node 99"),
      base("normal = 6 }", 'normal = 6 }\ndamping = { dampers = [{ node_a = 99, dof = "uz",'
                           ' c = 1.0 }] }')),
    C("continuous-missing-type", CHECK, (S, "component.hub.continuous.type", "required"),
      base(HUB_FE, 'continuous = { length = 2.0, material = "al", section = "tube" }')),
    C("continuous-functions-huge", CHECK, (S, "component.hub.continuous.functions"),
      base(HUB_FE, 'continuous = { type = "beam", length = 2.0, material = "al", '
                   'section = "tube", functions = 1_000_000_000 }')),
    C("continuous-method-iii", ("eig", S, "--modes", "3"),
      (S, "component.hub.continuous", "method III needs FE matrices"),
      base(HUB_FE, 'continuous = { type = "beam", length = 2.0, material = "al", '
                   'section = "tube" }')),
    C("eig-cache-empty", ("eig", S, "--cache", ""), ("--cache", "is not a folder name"),
      base()),
    # a component's description of the wrong type was accepted (the top level's was not)
    C("component-description-number", CHECK, (S, "component.arm.description",
                                               "expected a string"),
      base("[component.arm]", "[component.arm]\ndescription = 1")),
    # a payload on a clamped node was dropped from every model, exit 0
    C("payload-on-clamped-node", CHECK, (S, "payload[0].node", "hub:1", "clamped",
                                         "sits on the support"),
      base('instance = "arm1"\nnode = 3', 'instance = "hub"\nnode = 1')),
    C("payload-point-mass-on-child-of-clamped-node", ("eig", S),
      (S, "payload[0].node", "arm1:1", "joined to the clamped node 1", "sits on the support"),
      {S: base("parent_node = 5", "parent_node = 1")[S].replace(
          'instance = "arm1"\nnode = 3', 'instance = "arm1"\nnode = 1')}),
    C("description-number", CHECK, (S, "description", "expected a string"),
      base('root = "hub"', 'root = "hub"\ndescription = 3')),
    # --- imported matrices ---
    C("imp-stiffness-missing", CHECK, ("K.mtx", "component.frame.fe.stiffness", "not found"),
      {k: v for k, v in imported().items() if k != "K.mtx"}),
    C("imp-nodes-missing", CHECK, ("n.csv", "component.frame.fe.nodes", "not found"),
      {k: v for k, v in imported().items() if k != "n.csv"}),
    C("imp-stiffness-folder", CHECK, ("K.mtx", "component.frame.fe.stiffness",
                                      "is a directory"),
      imported(K_mtx=None), absent=("not found",)),
    C("imp-nodes-empty-name", CHECK, (S, "component.frame.fe.nodes", "empty string"),
      imported(IMP_TOML.replace('nodes = "n.csv"', 'nodes = ""')),
      absent=("directory",)),
    C("imp-mass-key-missing", CHECK, (S, "component.frame.fe.mass", "required"),
      imported(IMP_TOML.replace('mass = "M.mtx", ', ""))),
    C("imp-units-unknown-name", CHECK, (S, "component.frame.fe.units", "'lbf-ft'", "N-mm"),
      imported(IMP_TOML.replace("fe = {", 'fe = { units = "lbf-ft",'))),
    C("imp-units-negative-length", CHECK,
      (S, "component.frame.fe.units.length", "positive finite", "-0.0254"),
      imported(IMP_TOML.replace("fe = {", 'fe = { units = { length = -0.0254 },'))),
    C("imp-format-unknown", CHECK, (S, "component.frame.fe.format", "'abaqus'"),
      imported(IMP_TOML.replace("fe = {", 'fe = { format = "abaqus",'))),
    C("imp-K-empty", CHECK, ("K.mtx", "component.frame.fe.stiffness", "not a Matrix Market"),
      imported(K_mtx="")),
    C("imp-K-garbage", CHECK, ("K.mtx", "component.frame.fe.stiffness", "not a Matrix Market"),
      imported(K_mtx=GARBAGE)),
    C("imp-K-header-3e9", CHECK, ("K.mtx", "component.frame.fe.stiffness", "memory",
                                  "available"),
      imported(K_mtx=mtx("real symmetric", "3000000000 3000000000 1", "1 1 1.0"))),
    C("imp-M-scale-1e-310", ("eig", S), ("M.mtx", "component.frame.fe.mass", "below 1e-100"),
      imported(M_mtx=mtx("real general", "18 18 1", "1 1 3e-310"))),
    C("imp-K-scale-1e-200", CHECK, ("K.mtx", "component.frame.fe.stiffness", "below 1e-100"),
      imported(K_mtx=mtx("real general", "18 18 1", "1 1 1e-200"))),
    C("imp-K-entries-huge", CHECK, ("K.mtx", "component.frame.fe.stiffness", "memory"),
      imported(K_mtx=mtx("real general", "18 18 100000000000", "1 1 1.0"))),
    C("section-rect-thickness-over-half", CHECK,
      (S, "component.hub.fe.section.thickness", "half the smaller"),
      hub_fe(section='{ type = "rectangular_tube", width = 0.1, height = 0.05, '
                     'thickness = 1.0 }')),
    C("modes-imaginary-not-constraint", CHECK, (S, "component.hub.modes.imaginary",
                                                "constraint set"),
      base('modes = { set = "fixed", normal = 6 }',
           'modes = { set = "fixed", normal = 6, imaginary = [3] }')),
    C("modes-imaginary-twice", CHECK, (S, "component.hub.modes.imaginary", "twice"),
      base('modes = { set = "fixed", normal = 6 }',
           'modes = { set = "constraint", normal = 6, imaginary = [3, 3] }')),
    C("damper-node-to-itself", CHECK, (S, "dampers[0].node_b", "itself"),
      base('modes = { set = "fixed", normal = 6 }',
           'modes = { set = "fixed", normal = 6 }\ndamping = { dampers = [{ node_a = 3, '
           'node_b = 3, dof = "uz", c = 1.0 }] }')),
    C("frf-force-on-clamped-node", frf(force="hub:1:uz"), ("--force", "hub:1:uz", "clamped")),
    # a response there was a column of zeros, exit 0
    C("frf-response-on-clamped-node", frf(response="hub:1:uz"),
      ("--response", "hub:1:uz", "clamped", "its response is zero whatever the model")),
    *(C(f"frf-response-on-child-of-clamped-node-{dof}", frf(response=f"arm1:1:{dof}"),
        ("--response", f"arm1:1:{dof}", "joined to the clamped node 1", held, "zero"),
        base("parent_node = 5", "parent_node = 1"))
      for dof, held in (("uz", "its translations"), ("rx", "its rotation rx (a locked axis)"))),
    # a driven axis stays at its angle in the frequency response: held as a locked one
    *(C(f"frf-{flag[2:]}-on-driven-axis-of-child-of-clamped-node", frf(**{flag[2:]: "arm1:1:rz"}),
        (flag, "arm1:1:rz", "joined to the clamped node 1", "a driven axis", why),
        base("parent_node = 5\nnode = 1\nfree_axes", "parent_node = 1\nnode = 1\ndriven_axes"))
      for flag, why in (("--response", "zero"), ("--force", "acts on the support"))),
    C("ss-input-on-clamped-node", with_opt(SS, "--input", "hub:1:ry"),
      ("--input", "hub:1:ry", "clamped")),
    # [[output]] and [[load]] tables there: check accepted them, codegen and fmu blamed
    # --output / --input, options never given
    C("output-table-on-clamped-node", CHECK, (S, "output[0].dof", "hub:1:uz", "clamped"),
      base('[[output]]\ndof = "arm1:3:uz"', '[[output]]\ndof = "hub:1:uz"')),
    C("load-table-on-clamped-node", CHECK, (S, "load[0].dof", "hub:1:uz", "clamped"),
      base('[[load]]\ndof = "arm1:3:uz"', '[[load]]\ndof = "hub:1:uz"')),
    # a damper to ground on the clamped node (was: dropped, results bit-identical, exit 0)
    *(C(f"damper-on-clamped-node-{cmd[0]}", cmd,
        (S, "component.hub.damping.dampers[0].node_a", "hub:1:uz", "clamped",
         "acts on the support"),
        base("normal = 6 }", 'normal = 6 }\ndamping = { dampers = [{ node_a = 1, dof = "uz",'
                             ' c = 10.0 }] }')) for cmd in (CHECK, FRF, SS)),
    C("damper-on-child-of-clamped-node", CHECK,
      (S, "component.arm.damping.dampers[0].node_a", "arm1:1:ux", "joined to the clamped node 1"),
      {S: base("parent_node = 5", "parent_node = 1")[S].replace(
          'normal = 4 }', 'normal = 4 }\ndamping = { dampers = [{ node_a = 1, dof = "ux", '
          'c = 10.0 }] }')}),
    C("output-table-on-child-of-clamped-node", CHECK,
      (S, "output[0].dof", "arm1:1:uz", "joined to the clamped node 1"),
      {S: base("parent_node = 5", "parent_node = 1")[S].replace(
          '[[output]]\ndof = "arm1:3:uz"', '[[output]]\ndof = "arm1:1:uz"')}),
    # an output there was a zero row of C
    C("ss-output-on-clamped-node", with_opt(SS, "--output", "hub:1:uz:velocity"),
      ("--output", "hub:1:uz", "clamped", "zero whatever the model")),
    # the node of a child joined there: its translations and locked rotations are held too
    *(C(f"ss-output-on-child-of-clamped-node-{dof}", with_opt(SS, "--output", f"arm1:1:{dof}"),
        ("--output", f"arm1:1:{dof}", "joined to the clamped node 1", held),
        base("parent_node = 5", "parent_node = 1"))
      for dof, held in (("uy", "its translations"), ("rx", "its rotation rx (a locked axis)"))),
    C("spaceframe-cross-members-not-built", CHECK,
      (S, "component.hub.fe.cross_member_stiffness", "centre_nodes"),
      base(HUB_FE, 'fe = { generator = "spaceframe", length = 6.0, width = 1.5, height = 1.5, '
                   'bays = 4, material = "al", section = "tube", '
                   'cross_member_stiffness = 2.0 }')),
    C("component-name-colon", CHECK, (S, "component.h:ub", "letters, digits"),
      base("[component.hub]", "[component.\"h:ub\"]")),
    C("component-name-equals", CHECK, (S, "component.a=rm", "letters, digits"),
      base("[component.arm]", "[component.\"a=rm\"]")),
    C("component-unused-missing-files", CHECK, ("none.csv", "component.spare.fe.nodes",
                                                 "not found"),
      base(extra='\n[component.spare]\nfe = { stiffness = "none.mtx", mass = "none.mtx", '
                 'nodes = "none.csv" }\n')),
    C("imp-K-entry-1e250", CHECK, ("K.mtx", "component.frame.fe.stiffness", "5e+250",
                                   "node 2:uy", "units"),
      imported(K_mtx=mtx("real general", "18 18 2", "1 1 1.0", "8 8 5e250"))),
    C("imp-M-entry-1e300", CHECK, ("M.mtx", "component.frame.fe.mass", "above 1e+100"),
      imported(M_mtx=mtx("real general", "18 18 1", "1 1 1e300"))),
    C("imp-K-wrong-size", CHECK, ("K.mtx", "component.frame.fe.stiffness", "must be 18 × 18"),
      imported(K_mtx=mtx("real general", "6 6 1", "1 1 1.0"))),
    C("imp-K-not-square", CHECK, ("K.mtx", "component.frame.fe.stiffness", "not square"),
      imported(K_mtx=mtx("real general", "18 12 1", "1 1 1.0"))),
    C("imp-K-complex", CHECK, ("K.mtx", "component.frame.fe.stiffness", "'complex'"),
      imported(K_mtx=mtx("complex general", "18 18 1", "1 1 1.0 0.0"))),
    C("imp-K-pattern", CHECK, ("K.mtx", "component.frame.fe.stiffness", "'pattern'"),
      imported(K_mtx=mtx("pattern general", "18 18 1", "1 1"))),
    C("imp-K-nan", CHECK, ("K.mtx", "component.frame.fe.stiffness", "non-finite"),
      imported(K_mtx=mtx("real general", "18 18 1", "1 1 nan"))),
    C("imp-K-truncated", CHECK, ("K.mtx", "component.frame.fe.stiffness", "truncated"),
      imported(K_mtx=mtx("real general", "18 18 3", "1 1 1.0"))),
    C("imp-K-out-of-bounds", CHECK, ("K.mtx", "component.frame.fe.stiffness", "out of bounds"),
      imported(K_mtx=mtx("real general", "18 18 1", "19 1 1.0"))),
    C("imp-K-bad-number", CHECK, ("K.mtx", "component.frame.fe.stiffness", "line 3"),
      imported(K_mtx=mtx("real general", "18 18 1", "1 1 SECRETVALUE")),
      absent=("SECRETVALUE",)),
    C("imp-K-not-symmetric", CHECK, ("K.mtx", "component.frame.fe.stiffness", "not symmetric"),
      imported(K_mtx=mtx("real general", "18 18 2", "1 2 1.0", "2 1 5.0"))),
    C("imp-M-size-mismatch", CHECK, ("M.mtx", "component.frame.fe.mass", "must be 18 × 18"),
      imported(M_mtx=mtx("real symmetric", "12 12 1", "1 1 1.0"))),
    C("imp-M-not-utf8", CHECK, ("M.mtx", "component.frame.fe.mass"),
      imported(M_mtx=b"%%MatrixMarket matrix coordinate real general\n18 18 1\n1 1 \xff\n")),
    C("imp-nodes-empty", CHECK, ("n.csv", "component.frame.fe.nodes", "empty"),
      imported(n_csv="")),
    C("imp-nodes-garbage", CHECK, ("n.csv", "component.frame.fe.nodes", "UTF-8"),
      imported(n_csv=GARBAGE)),
    C("imp-nodes-bad-header", CHECK, ("n.csv", "component.frame.fe.nodes", "header"),
      imported(n_csv="SECRETHEADER,a,b,c\n1,0,0,0\n"), absent=("SECRETHEADER",)),
    C("imp-nodes-too-few-rows", CHECK, ("K.mtx", "component.frame.fe.stiffness",
                                        "node table has 2 rows"),
      imported(n_csv="id,x,y,z\n1,0,0,0\n2,0.5,0,0\n")),
    C("imp-nodes-too-many-rows", CHECK, ("K.mtx", "node table has 4 rows"),
      imported(n_csv="id,x,y,z\n1,0,0,0\n2,0.5,0,0\n3,1,0,0\n4,2,0,0\n")),
    C("imp-given-not-reduced", CHECK, (S, "component.frame.modes", "instance 'frame'",
                                       'modes.set = "given" needs a reduced component'),
      imported(IMP_TOML.replace('{ set = "free", normal = 4 }', '{ set = "given" }'))),
    C("imp-nodes-id-above-2-53", CHECK, ("n.csv", "component.frame.fe.nodes", "line 2",
                                         "2^53 − 1 = 9007199254740991"),
      imported(n_csv="id,x,y,z\n4611686018427387897,0,0,0\n2,0.5,0,0\n3,1,0,0\n")),
    C("imp-nodes-id-not-integer", CHECK, ("n.csv", "line 3", "must be an integer"),
      imported(n_csv="id,x,y,z\n1,0,0,0\n2.5,0.5,0,0\n3,1,0,0\n")),
    C("imp-nodes-header-only", CHECK, ("n.csv", "component.frame.fe.nodes", "no node"),
      imported(n_csv="id,x,y,z\n")),
    C("imp-nodes-five-columns", CHECK, ("n.csv", "line 2", "4 comma-separated"),
      imported(n_csv="id,x,y,z\n1,0,0,0,9\n2,0.5,0,0\n3,1,0,0\n")),
    C("imp-nodes-duplicate-id", CHECK, ("n.csv", "duplicate node id 1"),
      imported(n_csv="id,x,y,z\n1,0,0,0\n1,0.5,0,0\n3,1,0,0\n")),
    C("imp-nodes-float-id", CHECK, ("n.csv", "line 3", "integer"),
      imported(n_csv="id,x,y,z\n1,0,0,0\n2.5,0.5,0,0\n3,1,0,0\n")),
    C("imp-nodes-nan", CHECK, ("n.csv", "line 4", "non-finite"),
      imported(n_csv="id,x,y,z\n1,0,0,0\n2,0.5,0,0\n3,nan,0,0\n")),
    C("imp-nodes-huge-coordinate", CHECK, ("n.csv", "line 3", "above"),
      imported(n_csv="id,x,y,z\n1,0,0,0\n2,1e300,0,0\n3,1,0,0\n")),
    C("imp-K-entry-1e308", CHECK, ("K.mtx", "component.frame.fe.stiffness", "above 1e+100"),
      imported(K_mtx=mtx("real general", "18 18 2", "1 2 1e308", "2 1 1e308"))),
    # malformed numbers: scipy's reader took "1.0e" for 1.0 and crashed on a file ending "2.4e"
    C("imp-K-ends-in-exponent", CHECK, ("K.mtx", "component.frame.fe.stiffness", "line 4",
                                        "malformed number"),
      imported(K_mtx=mtx("real symmetric", "18 18 2", "1 1 1.0", "2 2 2.4e")[:-1])),
    C("imp-K-ends-in-exponent-sign", CHECK, ("K.mtx", "line 4", "malformed number"),
      imported(K_mtx=mtx("real symmetric", "18 18 2", "1 1 1.0", "2 2 2.4e+")[:-1])),
    C("imp-K-exponent-missing", CHECK, ("K.mtx", "component.frame.fe.stiffness", "line 3",
                                        "malformed number"),
      imported(K_mtx=mtx("real symmetric", "18 18 2", "1 1 2.7165020163832080e",
                         "2 2 2.0"))),
    C("imp-M-trailing-letter", CHECK, ("M.mtx", "component.frame.fe.mass", "line 4",
                                       "malformed number"),
      imported(M_mtx=mtx("real symmetric", "18 18 2", "1 1 1.0", "2 2 2.7165020163832080x"))),
    C("imp-K-entry-missing-value", CHECK, ("K.mtx", "line 4", "wrong number of fields"),
      imported(K_mtx=mtx("real general", "18 18 2", "1 1 1.0", "2 2"))),
    C("imp-K-too-many-entries", CHECK, ("K.mtx", "line 4", "more entries than the 1"),
      imported(K_mtx=mtx("real general", "18 18 1", "1 1 1.0", "2 2 1.0"))),
    # symmetric storage holds the lower triangle: both triangles would double the couplings
    C("imp-K-symmetric-both-triangles", CHECK,
      ("K.mtx", "component.frame.fe.stiffness", "line 5", "entry (1, 2)", "above the diagonal"),
      imported(K_mtx=mtx("real symmetric", "18 18 3", "1 1 2.0", "2 1 -1.0", "1 2 -1.0"))),
    # a mass with a negative diagonal entry, refused on import by every command
    *(C(f"imp-M-negative-diagonal-{cmd}", (cmd, S),
        ("M.mtx", "component.frame.fe.mass", "1 negative diagonal entry", "node 1:uy"),
        imported(M_mtx=mtx("real symmetric", "18 18 2", "1 1 1.0", "2 2 -1.0")))
      for cmd in ("check", "eig", "fe-eig")),
    # an indefinite mass (positive diagonal; lowest eigenvalue < 0): refused on import by every
    # command, naming the file, the key and the row where its Cholesky factorisation fails
    # (eig and frf accepted it when the negative-mass direction missed their kept modes;
    # fe-eig named neither M.mtx nor the key: 'global FE model: … fails at DOF 6')
    *(C(f"imp-M-indefinite-{cmd}", (cmd, S, *extra),
        ("M.mtx", "component.frame.fe.mass", "M is not positive semi-definite",
         "1 negative pivot", "fails at row 6 = node 2:ux"),
        imported(M_mtx=INDEFINITE_M), absent=("LinAlgError",))
      for cmd, extra in (("check", ()), ("eig", ()), ("fe-eig", ("--modes", "6")),
                         ("frf", ("--force", "frame:3:uz", "--response", "frame:3:uz",
                                  "--fmin", "1", "--fmax", "10", "--points", "5",
                                  "--compare-fe")))),
    *(C(f"imp-M-mildly-indefinite-{cmd}", (cmd, S, *extra),
        ("M.mtx", "component.frame.fe.mass", "fails at row 6 = node 2:ux"),
        imported(M_mtx=INDEFINITE_M_MILD))
      for cmd, extra in (("eig", ("--modes", "4")),
                         ("frf", ("--force", "frame:3:uz", "--response", "frame:3:uz",
                                  "--fmin", "1", "--fmax", "10", "--points", "5",
                                  "--compare-fe")))),
    # the same beyond the dense limits (1806 DOFs: a sparse factorisation)
    *(C(f"imp-M-indefinite-long-{cmd}", (cmd, S, *extra),
        ("M.mtx", "component.frame.fe.mass", "1 negative pivot", "fails at row 6 = node 2:ux"),
        {**imported(), **IMPORTED_LONG, "M.mtx": INDEFINITE_M_LONG})
      for cmd, extra in (("eig", ()), ("fe-eig", ("--modes", "6")))),
    # a massless DOF (zero diagonal) coupled through M: indefinite, whatever the rest
    C("imp-M-massless-coupled", ("eig", S),
      ("M.mtx", "component.frame.fe.mass", "row 1 = node 1:uy has no mass", "couples"),
      imported(M_mtx=mtx("real symmetric", "18 18 3", "1 1 1.0", "2 1 0.5", "3 3 1.0"))),
    # a mass of zeros: no DOF has mass (it blamed s.toml: 'modes.normal: … (M zero?)')
    C("imp-M-zero", ("eig", S), ("M.mtx", "component.frame.fe.mass", "M is zero"),
      imported(M_mtx=mtx("real symmetric", "18 18 1", "1 1 0.0"))),
    # an indefinite imported K, refused by every command that reduces it, naming the DOF
    *(C(f"imp-K-indefinite-{name}", argv,
        (S, "component.frame.fe", "K is not positive semi-definite", "1 eigenvalue(s)",
         "most negative strain energy at frame:1:ux"), imported(K_mtx=INDEFINITE_K))
      for name, argv in (("eig", ("eig", S)), ("eig-method-II", ("eig", S, "--method", "II")),
                         ("modes", ("modes", S, "--component", "frame")), ("frf", IMP_FRF),
                         ("ss", ("ss", S, "-o", "o.npz", "--input", "frame:3:uz", "--output",
                                 "frame:3:uz")), ("codegen", ("codegen", S, "-o", "gen")))),
    # a warning before the error (here: 18 modes, not the default 20) made it two lines
    C("imp-K-indefinite-fe-eig", ("fe-eig", S),
      (S, "global FE model", "not positive semi-definite"), imported(K_mtx=INDEFINITE_K)),
    C("modes-all-too-big", CHECK, (S, "component.hub.modes.normal", "dense solve"),
      {S: hub_fe(elements="1200")[S].replace('normal = 6', 'normal = "all"')}),
    C("modes-many-normal-memory", CHECK, (S, "component.hub.modes.normal", "memory"),
      {S: hub_fe(elements="30000")[S].replace('normal = 6', 'normal = 100000')}),
    C("imp-nodes-text", CHECK, ("n.csv", "line 3", "not a number"),
      imported(n_csv="id,x,y,z\n1,0,0,0\n2,SECRETTEXT,0,0\n3,1,0,0\n"),
      absent=("SECRETTEXT",)),
    C("imp-nodes-outside-folder", ("check", "model/s.toml"),
      ("secret.csv", "component.frame.fe.nodes", "header"),
      {"secret.csv": "TOPSECRET password line\n1,2,3,4\n",
       "model/s.toml": IMP_TOML.replace('"n.csv"', '"../secret.csv"'),
       "model/K.mtx": IMPORTED["K.mtx"], "model/M.mtx": IMPORTED["M.mtx"]},
      absent=("TOPSECRET", "password")),
    C("imp-nodes-folder", CHECK, ("n.csv", "component.frame.fe.nodes", "is a directory"),
      imported(n_csv=None), absent=("not found",)),
    C("imp-op4-garbage", CHECK, ("m.op4", "component.frame.fe.file", "OP4"),
      imported('name = "imp"\nroot = "frame"\n[component.frame]\nfe = { format = "op4", '
               'file = "m.op4", nodes = "n.csv" }\n', m_op4=GARBAGE)),
    C("imp-dmig-garbage", CHECK, ("m.bdf", "component.frame.fe.file"),
      imported('name = "imp"\nroot = "frame"\n[component.frame]\nfe = { format = "dmig", '
               'file = "m.bdf", nodes = "n.csv" }\n', m_bdf=GARBAGE)),
    # nodes and bdf: the bdf's CD frames were silently ignored (mass 1.647 for 1.858 kg)
    C("imp-dmig-nodes-and-bdf", CHECK, (S, "component.frame.fe.nodes", "not both"),
      imported('name = "imp"\nroot = "frame"\n[component.frame]\nfe = { format = "dmig", '
               'file = "m.bdf", nodes = "n.csv", bdf = "m.bdf" }\n', m_bdf=GARBAGE)),
    C("imp-ansys-garbage", CHECK, ("m.full", "component.frame.fe.file", "ANSYS"),
      imported('name = "imp"\nroot = "frame"\n[component.frame]\nfe = { format = "ansys", '
               'file = "m.full", nodes = "n.csv" }\n', m_full=GARBAGE)),
    C("imp-ansys-no-nodes", CHECK, (S, "component.frame.fe.nodes"),
      imported('name = "imp"\nroot = "frame"\n[component.frame]\nfe = { format = "ansys", '
               'file = "m.full" }\n', m_full=GARBAGE)),
    C("imp-op4-missing-nodes-key", CHECK,
      (S, "component.frame.fe.nodes", "give exactly one of nodes"),
      imported('name = "imp"\nroot = "frame"\n[component.frame]\nfe = { format = "op4", '
               'file = "m.op4" }\n', m_op4=GARBAGE)),
    # an empty bdf: pyNastran's message named '<_io.StringIO object at 0x7f…>'
    C("imp-op4-bdf-empty", CHECK, ("m.bdf", "component.frame.fe.bdf", "no bulk data", "empty"),
      {S: 'name = "imp"\nroot = "frame"\n[component.frame]\nfe = { format = "op4", '
          'file = "m.op4", stiffness = "KAA", mass = "MAA", bdf = "m.bdf" }\n'
          'modes = { set = "given" }\n', "m.op4": SE_OP4, "m.bdf": "$ comment only\n"},
      absent=("object at",)),
    # a .full cut short: the reader's C code aborted the process (std::bad_alloc, SIGABRT)
    *(C(f"imp-ansys-full-truncated-{cut}", CHECK,
        ("m.full", "component.frame.fe.file", "truncated", "partial copy"),
        {S: 'name = "imp"\nroot = "frame"\n[component.frame]\nfe = { format = "ansys", '
            'file = "m.full", result = "m.rst" }\n', "m.full": ANSYS_FULL[:cut],
         "m.rst": ANSYS_RST})
      for cut in ((2000, len(ANSYS_FULL or b"") // 2) if ANSYS_FULL else ())),
    # --- command-line options: eig, fe-eig ---
    C("eig-modes-zero", ("eig", S, "--modes", "0"), ("--modes", "between 1 and")),
    C("eig-modes-negative", ("eig", S, "--modes", "-1"), ("--modes",)),
    C("eig-modes-huge", ("eig", S, "--modes", "100000"), ("--modes",)),
    C("eig-modes-text", ("eig", S, "--modes", "abc"), ("--modes", "invalid int")),
    C("eig-method-unknown", ("eig", S, "--method", "IV"), ("--method", "'IV'")),
    C("eig-at-bad-form", ("eig", S, "--at", "arm1"), ("--at", "NAME:AXIS=DEG")),
    C("eig-at-unknown-instance", ("eig", S, "--at", "arm9:z=10"), ("--at", "arm9")),
    C("eig-at-not-free-axis", ("eig", S, "--at", "arm1:x=10"), ("--at", "free")),
    C("eig-at-nan", ("eig", S, "--at", "arm1:z=nan"), ("--at", "finite")),
    C("eig-at-1e300", ("eig", S, "--at", "arm1:z=1e300"), ("--at", "1e+300 deg", "±1e+06")),
    C("eig-at-minus-1e7", ("eig", S, "--at", "arm1:z=-1e7"), ("--at", "-1e+07 deg")),
    C("eig-rigid-cutoff-1e300", ("eig", S, "--rigid-cutoff", "1e300"),
      ("--rigid-cutoff", "1e+300 Hz", "above 1e+09 Hz")),
    C("fe-eig-rigid-cutoff-2e9", ("fe-eig", S, "--rigid-cutoff", "2e9"),
      ("--rigid-cutoff", "above 1e+09 Hz")),
    C("check-rigid-cutoff-1e300", ("check", S, "--rigid-cutoff", "1e300"),
      ("--rigid-cutoff", "above")),
    C("eig-cache-onto-file", ("eig", S, "--cache", "c"), ("--cache", "it is a file"),
      {**base(), "c": "x"}),
    C("eig-cache-under-file", ("eig", S, "--cache", "c/sub"), ("--cache", "is a file"),
      {**base(), "c": "x"}),
    C("eig-cache-read-only", ("eig", S, "--cache", "ro/c"), ("--cache", "cannot write"),
      {**base(), "ro": None}, root_skip=True),
    C("eig-cache-empty-name", ("eig", S, "--cache", ""), ("--cache", "not a folder name")),
    # a file the structure reads, named as an entry of the cache folder (rebuilt over)
    C("eig-cache-onto-structure-file", ("eig", CACHE_ENTRY, "--cache", "."),
      ("--cache", f"{CACHE_ENTRY} is the structure file FILE"), {CACHE_ENTRY: BASE}),
    C("eig-bad-file", ("eig", "none.toml"), ("none.toml", "not found")),
    C("eig-workers-zero", ("eig", S, "--workers", "0"), ("--workers", "integer >= 1", "'0'")),
    # 100,000 local workers hung the run (a LocalCluster of that many processes)
    C("attach-name-trailing-newline", CHECK, (S, "attach[0].name", "a letter or _ first"),
      base('name = "arm1"', 'name = "arm1\\n"')),
    C("attach-name-digit-first", CHECK, (S, "attach[0].name", "'1b'", "a letter or _ first"),
      base('name = "arm1"', 'name = "1b"')),
    # str.isdigit() takes '²': int() then raised, exit 1 (also at 6a965a0)
    C("eig-workers-superscript", ("eig", S, "--workers", "²"), ("--workers", "'²'")),
    C("eig-set-count-superscript", ("eig", S, "--set", "hub=free:²"), ("--set", "'²'")),
    C("eig-workers-huge", ("eig", S, "--workers", "100000"),
      ("--workers", "must be at most", "cores this process may use", "got 100000")),
    C("sweep-workers-text", ("sweep", S, "--attach", "arm1", "--axis", "z", "--angles",
                             "0:90:45", "--workers", "two"), ("--workers", "'two'")),
    C("frf-workers-and-scheduler", ("frf", S, "--force", "arm1:3:uz", "--response",
                                    "arm1:3:uz", "--fmin", "0", "--fmax", "10", "--points",
                                    "3", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"),
      ("--workers", "not both")),
    C("modes-scheduler-no-port", ("modes", S, "--component", "hub", "--scheduler",
                                  "tcp://nohost"), ("--scheduler", "tcp://HOST:PORT")),
    C("eig-scheduler-refused", ("eig", S, "--scheduler", "tcp://127.0.0.1:1"),
      ("--scheduler", "cannot reach the Dask scheduler")),
    C("eig-scheduler-word", ("eig", S, "--scheduler", "bogus"),
      ("--scheduler", "'bogus'", "tcp://HOST:PORT", "no port")),
    C("eig-scheduler-udp", ("eig", S, "--scheduler", "udp://127.0.0.1:1"),
      ("--scheduler", "unknown scheme 'udp'")),
    C("frf-scheduler-port-too-big", frf(scheduler="tcp://127.0.0.1:70000"),
      ("--scheduler", "1 … 65535")),
    C("sweep-scheduler-inproc", (*SWEEP, "--scheduler", "inproc://1.2.3.4/5/6"),
      ("--scheduler", "inside one process")),
    C("ss-scheduler-ipv6-unbracketed", (*SS, "--scheduler", "::1:8786"),
      ("--scheduler", "brackets")),
    C("cost-scheduler-no-host", ("cost", S, "--scheduler", "tcp://:8786"),
      ("--scheduler", "bad host")),
    # clamped, no free joint axis and no mode kept: a model of no coordinates (IndexError,
    # ZeroDivisionError in cost: exit 1)
    *(C(f"no-coordinates-{'-'.join(a for a in argv[:3] if a != S)}", argv,
        (S, "component.hub.modes.normal", "no generalised coordinates"), NO_COORDINATES)
      for argv in (("eig", S), FRF, SS, ("cost", S), ("cost", S, "--json"), ("check", S),
                   ("check", S, "--json"))),
    C("no-coordinates-set", ("eig", S, "--set", "hub=fixed:0"),
      ("--set", "hub=fixed:0", "no generalised coordinates"),
      {S: NO_COORDINATES[S].replace("normal = 0 }", "normal = 6 }", 1)}),
    C("fe-eig-modes-zero", ("fe-eig", S, "--modes", "0"), ("--modes",)),
    C("fe-eig-modes-huge", ("fe-eig", S, "--modes", "10000"), ("--modes",)),
    C("fe-eig-modes-float", ("fe-eig", S, "--modes", "2.5"), ("--modes", "invalid int")),
    C("fe-eig-elements-1e9", ("fe-eig", S), ("component.hub.fe.elements", "memory"),
      hub_fe(elements="1_000_000_000")),
    C("criterion-bad-root", ("criterion", S), (S, "root"), base('root = "hub"', 'root = 1')),
    # --- frf ---
    C("frf-force-bad-form", frf(force="arm1:3"), ("--force", "INSTANCE:NODE:DOF")),
    C("frf-force-unknown-dof", frf(force="arm1:3:uw"), ("--force", "'uw'")),
    C("frf-force-unknown-instance", frf(force="arm9:3:uz"), ("--force", "arm9")),
    C("frf-force-node-99", frf(force="arm1:99:uz"), ("--force", "node 99")),
    C("frf-force-amp-nan", frf(force="arm1:3:uz:nan"), ("--force", "finite")),
    C("frf-force-amp-1e13", frf(force="arm1:3:uz:1e13"), ("--force", "amplitude 1e+13",
                                                           "±1e+12")),
    C("frf-force-amp-minus-1e300", frf(force="arm1:3:uz:-1e300"), ("--force", "amplitude")),
    C("frf-force-phase-1e300", frf(force="arm1:3:uz:-1:1e300"), ("--force", "phase",
                                                                  "±1e+06")),
    C("frf-fmax-1e300", frf(fmax="1e300"), ("--fmax", "1e+300 Hz", "above 1e+09 Hz")),
    C("frf-fmax-2e9", frf(fmax="2e9"), ("--fmax", "above 1e+09 Hz")),
    C("frf-fmin-and-fmax-1e300", frf(fmin="1e300", fmax="1e301"), ("--fmin", "above")),
    C("frf-fmin-negative-spaced", frf(fmin="-1e3"), ("--fmin", "at least 0", "-1000")),
    C("load-amplitude-1e300", CHECK, (S, "load[0].amplitude", "above"),
      base('dof = "arm1:3:uz"\n', 'dof = "arm1:3:uz"\namplitude = 1e300\n')),
    C("load-phase-1e7", CHECK, (S, "load[0].phase", "above"),
      base('dof = "arm1:3:uz"\n', 'dof = "arm1:3:uz"\nphase = 1e7\n')),
    C("frf-force-amp-text", frf(force="arm1:3:uz:big"), ("--force", "numbers")),
    # forces of amplitude 0 only: a response of zeros, exit 0
    C("frf-force-amp-zero", frf(force="arm1:3:uz:0"), ("--force", "every force has amplitude 0",
                                                       "zero whatever the model")),
    C("frf-response-bad", frf(response="arm1"), ("--response",)),
    C("frf-force-node-float", frf(force="arm1:3.0:uz"),
      ("--force", "'arm1:3.0:uz'", "node must be an integer", "'3.0'"),
      absent=("is not of the form",)),
    # a superscript digit (str.isdigit) and a doubled minus (lstrip) were int() crashes, exit 1
    C("frf-force-node-superscript", frf(force="arm1:²:uz"),
      ("--force", "node must be an integer", "'²'")),
    C("frf-force-node-two-minus", frf(force="arm1:--5:uz"),
      ("--force", "node must be an integer", "'--5'")),
    C("frf-response-node-arabic-digit", frf(response="arm1:٣:uz"),
      ("--response", "node must be an integer")),
    C("frf-response-node-5000-digits", frf(response="arm1:" + "9" * 5000 + ":uz"),
      ("--response", "node must be an integer")),
    C("frf-response-node-99", frf(response="arm1:99:uz"), ("--response", "node 99")),
    C("frf-fmin-negative", frf(fmin="-1"), ("--fmin",)),
    C("frf-fmin-above-fmax", frf(fmin="20"), ("--fmax",)),
    C("frf-fmin-nan", frf(fmin="nan"), ("--fmin",)),
    # the arm's free joint axis: a rigid-body mode, ω² of 1e-170 Hz underflowed (NaN, exit 0)
    C("frf-fmin-tiny-with-rigid-mode", frf(fmin="1e-170"), ("--fmin", "1e-170 Hz",
                                                            "rigid-body", "1e-100 Hz")),
    C("frf-fmax-inf", frf(fmax="inf"), ("--fmax",)),
    C("frf-fmin-text", frf(fmin="one"), ("--fmin", "invalid float")),
    C("frf-points-zero", frf(points="0"), ("--points",)),
    # one point is one frequency: --fmax was ignored
    C("frf-points-one-fmax-above", frf(points="1"), ("--fmax", "one point is one frequency",
                                                     "(1.0)", "10.0")),
    C("frf-points-negative", frf(points="-5"), ("--points",)),
    C("frf-points-1e12", frf(points="1000000000000"), ("--points", "memory")),
    C("frf-modal-zero", frf(modal="0"), ("--modal",)),
    C("frf-modal-huge", frf(modal="1000000"), ("--modal",)),
    C("frf-csv-onto-folder", frf(csv="out"), ("--csv", "folder"), {**base(), "out": None}),
    C("frf-csv-under-file", frf(csv="f/out.csv"), ("--csv", "is a file"), {**base(), "f": "x"}),
    C("frf-csv-read-only", frf(csv="ro/out.csv"), ("--csv", "cannot write"),
      {**base(), "ro": None}, root_skip=True),
    C("frf-csv-dot", frf(csv="."), ("--csv",)),
    C("frf-csv-empty-name", frf(csv=""), ("--csv", "not a file name")),
    C("frf-plot-empty-name", frf(plot=""), ("--plot", "not a file name")),
    C("frf-plot-unknown-format", frf(plot="out.xyz"), ("--plot", "'xyz'", "supported")),
    # an output onto the structure file read (was: --csv replaced the TOML by CSV, exit 0)
    C("frf-csv-onto-structure-file", frf(csv=S), ("--csv", "s.toml is the structure file FILE"),
      base()),
    C("frf-csv-onto-structure-file-other-spelling", frf(csv="./sub/../s.toml"),
      ("--csv", "structure file FILE"), {**base(), "sub": None}),
    C("frf-plot-onto-structure-file", frf(plot=S), ("--plot", "structure file FILE"), base()),
    C("frf-csv-and-plot-one-file", frf(csv="out.png", plot="out.png"),
      ("--plot", "out.png is the --csv file")),
    C("ss-out-onto-structure-file", ("ss", "s.npz", "-o", "s.npz", "--input", "arm1:3:uz",
                                     "--output", "arm1:3:uz"), ("-o", "structure file FILE"),
      {"s.npz": BASE}),
    C("fmu-out-onto-structure-file", ("fmu", "s.fmu", "-o", "s.fmu"),
      ("-o", "structure file FILE"), {"s.fmu": BASE}),
    C("export-out-onto-structure-file", ("export-component", "s.op4", "--component", "arm",
                                         "-o", "s.op4"), ("-o", "structure file FILE"),
      {"s.op4": BASE.replace(FIXED_ARM, "")}),
    C("export-bdf-onto-structure-file", ("export-component", "s.bdf", "--component", "arm",
                                         "-o", "s.op4"), ("-o", "s.bdf is the structure file"),
      {"s.bdf": BASE.replace(FIXED_ARM, "")}),
    C("equations-out-onto-structure-file", ("equations", S, "--latex", "-o", S),
      ("-o", "structure file FILE"), base()),
    # an output onto a file the structure imports (was: frf --csv K.mtx replaced the Matrix
    # Market K by CSV, export-component -o . its own frame_K.mtx, ... ; exit 0)
    C("frf-csv-onto-imported-stiffness", (*IMP_FRF, "--csv", "K.mtx"),
      ("--csv", "K.mtx is component.frame.fe.stiffness", "destroy"), imported()),
    C("frf-plot-onto-imported-nodes", (*IMP_FRF, "--plot", "./n.csv"),
      ("--plot", "n.csv is component.frame.fe.nodes"), imported()),
    C("equations-out-onto-imported-mass", ("equations", S, "--latex", "-o", "M.mtx"),
      ("-o", "M.mtx is component.frame.fe.mass"), imported()),
    C("export-folder-onto-imported-files", with_opt(EXPORT, "-o", "."),
      ("-o", "arm_K.mtx is component.arm.fe.stiffness"), EXPORTED_ARM),
    C("frf-plot-onto-folder", frf(plot="out.png"), ("--plot", "folder"),
      {**base(), "out.png": None}),
    C("frf-plot-under-file", frf(plot="f/out.png"), ("--plot", "is a file"),
      {**base(), "f": "x"}),
    C("frf-quantity-unknown", frf(quantity="jerk"), ("--quantity", "invalid choice")),
    C("frf-missing-force", ("frf", S, "--response", "arm1:3:uz", "--fmin", "1", "--fmax", "2",
                            "--points", "2"), ("--force", "required")),
    # --- sweep ---
    C("sweep-attach-unknown", with_opt(SWEEP, "--attach", "arm9"), ("--attach", "arm9")),
    C("sweep-attach-root", with_opt(SWEEP, "--attach", "hub"), ("--attach", "hub")),
    C("sweep-angles-bad-form", with_opt(SWEEP, "--angles", "0:90"), ("--angles",)),
    C("sweep-angles-step-zero", with_opt(SWEEP, "--angles", "0:90:0"), ("--angles", "STEP")),
    C("sweep-angles-wrong-way", with_opt(SWEEP, "--angles", "90:0:10"), ("--angles", "STEP")),
    C("sweep-angles-nan", with_opt(SWEEP, "--angles", "0:nan:10"), ("--angles",)),
    C("sweep-angles-too-many", with_opt(SWEEP, "--angles", "0:1e5:1e-3"),
      ("--angles", "too many")),
    C("sweep-angles-step-misses-stop", with_opt(SWEEP, "--angles", "0:10:3"),
      ("--angles", "does not land on STOP 10", "end at 9", "STOP is included")),
    C("sweep-angles-negative-step-misses-stop", with_opt(SWEEP, "--angles", "-90:90:100"),
      ("--angles", "does not land on STOP 90")),
    C("sweep-angles-start-1e300", with_opt(SWEEP, "--angles", "-1e300:0:1e299"),
      ("--angles", "-1e+300 deg", "beyond ±1e+06")),
    C("sweep-angles-stop-1e7", with_opt(SWEEP, "--angles", "0:1e7:1e5"),
      ("--angles", "1e+07 deg", "beyond ±1e+06")),
    C("sweep-angles-overflowing-span", with_opt(SWEEP, "--angles", "-1.7e308:1.7e308:1e308"),
      ("--angles", "beyond ±1e+06")),
    C("sweep-modes-zero", with_opt(SWEEP, "--modes", "0"), ("--modes",)),
    C("sweep-axis-unknown", with_opt(SWEEP, "--axis", "w"), ("--axis", "invalid choice")),
    C("sweep-explicit-modes-too-many", with_opt(SWEEP, "--modes", "20"),
      ("--modes", "between 1 and 11")),
    C("eig-explicit-modes-too-many", ("eig", S, "--modes", "20"),
      ("--modes", "between 1 and 11")),
    C("eig-compare-fe-explicit-modes-too-many", ("eig", S, "--modes", "20", "--compare-fe"),
      ("--modes", "between 1 and 11")),
    C("eig-method-II-explicit-modes-too-many", ("eig", S, "--modes", "20", "--method", "II"),
      ("--modes", "between 1 and")),
    C("cost-explicit-modes-too-many", ("cost", S, "--modes", "30"), ("--modes", "at most",
                                                                   "predicted order")),
    # cost refuses what eig refuses: arm1's fixed set has 13 DOFs (its free z axis), one of
    # them the zero-frequency joint rotation, so 12 normal modes at most
    C("cost-normal-beyond-free-axis-capacity", ("cost", S),
      ("s.toml", "component.arm.modes.normal", "13 normal modes", "at most 12"),
      base('set = "fixed", normal = 4', 'set = "fixed", normal = 13')),
    C("cost-redundant-set-on-determinate", ("cost", S),
      ("s.toml", "component.arm.modes", "redundant-constraint modes are not defined"),
      base('set = "fixed", normal = 4', 'set = "redundant", normal = 4')),
    # --- ss ---
    C("ss-out-wrong-suffix", with_opt(SS, "-o", "out.txt"), ("-o", "NAME.npz or NAME.mat")),
    # a file named '.npz' has no suffix: refused after the computation before
    C("ss-out-suffix-alone", with_opt(SS, "-o", ".npz"), ("-o", "NAME.npz or NAME.mat")),
    C("ss-out-onto-folder", with_opt(SS, "-o", "o.npz"), ("-o", "folder"),
      {**base(), "o.npz": None}),
    C("ss-out-under-file", with_opt(SS, "-o", "f/o.npz"), ("-o", "is a file"),
      {**base(), "f": "x"}),
    C("ss-out-read-only", with_opt(SS, "-o", "ro/o.npz"), ("-o", "cannot write"),
      {**base(), "ro": None}, root_skip=True),
    C("ss-modal-damping-negative", with_opt(SS, "--modal-damping", "-0.5"),
      ("--modal-damping", ">= 0")),
    C("ss-modal-damping-nan", with_opt(SS, "--modal-damping", "nan"),
      ("--modal-damping", "finite")),
    C("ss-modal-damping-inf", with_opt(SS, "--modal-damping", "inf"),
      ("--modal-damping", "finite")),
    C("ss-modal-damping-text", with_opt(SS, "--modal-damping", "lots"),
      ("--modal-damping", "invalid float")),
    C("ss-modal-damping-1e307", with_opt(SS, "--modal-damping", "1e307"),
      ("--modal-damping", "<= 100")),
    C("ss-modal-damping-101", with_opt(SS, "--modal-damping", "101"),
      ("--modal-damping", "<= 100")),
    C("ss-at-1e300", (*SS, "--at", "arm1:z=1e300"), ("--at", "±1e+06")),
    C("ss-truncate-zero", with_opt(SS, "--truncate", "0"), ("--truncate", "rigid-body modes")),
    C("ss-truncate-huge", with_opt(SS, "--truncate", "100000"), ("--truncate",)),
    C("ss-input-bad", with_opt(SS, "--input", "arm1:3:uw"), ("--input", "uw")),
    C("ss-input-unknown-instance", with_opt(SS, "--input", "arm9:3:uz"), ("--input", "arm9")),
    C("ss-output-bad-quantity", with_opt(SS, "--output", "arm1:3:uz:jerk"),
      ("--output", "jerk")),
    C("ss-output-node-99", with_opt(SS, "--output", "arm1:99:uz"), ("--output", "99")),
    C("ss-at-bad", with_opt(SS, "--at", "arm1:z"), ("--at",)),
    C("ss-bad-file", ("ss", "none.toml", *SS[2:]),
      ("none.toml", "not found")),
    # --- equations ---
    C("equations-digits-zero", ("equations", S, "--latex", "--digits", "0"), ("--digits",)),
    C("equations-digits-huge", ("equations", S, "--latex", "--digits", "99"), ("--digits",)),
    C("equations-max-coordinates-zero", ("equations", S, "--latex", "--max-coordinates", "0"),
      ("--max-coordinates",)),
    C("equations-out-onto-folder", ("equations", S, "--latex", "-o", "t.tex"), ("-o", "folder"),
      {**base(), "t.tex": None}),
    C("equations-out-under-file", ("equations", S, "--latex", "-o", "f/t.tex"),
      ("-o", "is a file"), {**base(), "f": "x"}),
    C("equations-out-empty-name", ("equations", S, "--latex", "-o", "/"), ("-o",)),
    C("equations-no-latex", ("equations", S), ("--latex", "required")),
    # --- codegen ---
    C("codegen-out-onto-file", CODEGEN, ("-o", "it is a file"), {**base(), "gen": "x"}),
    # a file of the library onto a file the structure reads (was: codegen -o . replaced the
    # structure file demo.json by the library's JSON, imp.h, the node table, by a header)
    C("codegen-out-onto-structure-file", ("codegen", "demo.json", "-o", "."),
      ("-o", "demo.json is the structure file FILE", "destroy"), {"demo.json": BASE}),
    C("codegen-out-onto-structure-file-in-subfolder", ("codegen", "sub/demo.json", "-o", "sub"),
      ("-o", "demo.json is the structure file FILE"), {"sub": None, "sub/demo.json": BASE}),
    C("codegen-out-onto-imported-nodes", ("codegen", S, "-o", "."),
      ("-o", "imp.h is component.frame.fe.nodes", "destroy"),
      imported(IMP_TOML.replace('nodes = "n.csv"', 'nodes = "imp.h"'), imp_h=IMPORTED["n.csv"])),
    C("codegen-out-under-file", with_opt(CODEGEN, "-o", "f/gen"), ("-o", "is a file"),
      {**base(), "f": "x"}),
    C("codegen-out-read-only", with_opt(CODEGEN, "-o", "ro/gen"), ("-o", "cannot write"),
      {**base(), "ro": None}, root_skip=True),
    C("codegen-cflags-bad", (*CODEGEN, "--cflags=-fno-such-flag-x"),
      ("--cflags", "-fno-such-flag-x")),
    # flags the probe accepts but the generated code does not build with (CasADi's generated
    # code itself compiles cleanly with -Werror=all since no text is edited)
    C("codegen-cflags-break-code", (*CODEGEN, "--cflags=-O2 -fPIC -Dcasadi_real=void"),
      ("--cflags", "error")),
    C("codegen-cflags-no-pic", (*CODEGEN, "--cflags=-O2 -fno-PIC -Wl,--no-such-linker-flag"),
      ("--cflags",)),
    C("codegen-cc-missing", with_opt(CODEGEN, "--cc", "no-such-cc-x"), ("--cc", "no-such-cc-x")),
    C("codegen-input-twice", (*CODEGEN, "--input", "arm1:3:uz", "--input", "arm1:3:uz"),
      ("--input", "twice")),
    C("codegen-input-unknown", (*CODEGEN, "--input", "arm1:3:uw"), ("--input", "uw")),
    C("codegen-bad-file", ("codegen", "none.toml", "-o", "gen"), ("none.toml", "not found")),
    C("codegen-out-file-is-folder", CODEGEN, ("-o", "gen/demo.json", "is a folder"),
      {**base(), "gen/demo.json": None, "gen/keep.txt": "x"}),
    C("codegen-cc-fails", with_opt(CODEGEN, "--cc", "false"), ("--cc", "'false'"),
      absent=("--cflags",)),
    C("codegen-cc-fails-own-flags", (*with_opt(CODEGEN, "--cc", "false"), "--cflags=-O3"),
      ("--cc", "'false'"), absent=("--cflags",)),
    # --- fmu ---
    C("fmu-start-nan", (*FMU, "--start", "arm1:z=nan"), ("--start", "finite", "nan")),
    C("fmu-start-inf", (*FMU, "--start", "arm1:z=-inf"), ("--start", "finite", "inf")),
    C("fmu-start-overflow", (*FMU, "--start", "arm1:z=1e999"), ("--start", "finite")),
    C("fmu-start-twice", (*FMU, "--start", "arm1:z=1", "--start", "arm1:z=2"),
      ("--start", "'arm1:z' is given twice")),
    C("fmu-nominal-twice", (*FMU, "--nominal", "arm1:z=1", "--nominal", "arm1:z=2"),
      ("--nominal", "given twice")),
    C("fmu-cc-fails", (*FMU, "--cc", "false"), ("--cc", "'false'"), absent=("cflags",)),
    # --- export-component ---
    C("export-out-onto-input-file", with_opt(EXPORT, "-o", S), ("-o", "'.toml'", ".op4"),
      base(FIXED_ARM)),
    C("export-out-unknown-suffix", with_opt(EXPORT, "-o", "arm.xyz"),
      ("-o", "'.xyz'", "OUT.op4", "folder"), base(FIXED_ARM)),
    C("export-out-mtx-file", with_opt(EXPORT, "-o", "arm.mtx"), ("-o", "arm.mtx", "folder"),
      base(FIXED_ARM)),
    C("export-out-op4-is-folder", with_opt(EXPORT, "-o", "d.op4"), ("-o", "d.op4", "folder"),
      {**base(FIXED_ARM), "d.op4": None}),
    C("export-out-under-file", with_opt(EXPORT, "-o", "f/x"), ("-o", "f is a file"),
      {**base(FIXED_ARM), "f": "x"}),
    C("export-out-op4-under-file", with_opt(EXPORT, "-o", "f/x.op4"), ("-o", "f is a file"),
      {**base(FIXED_ARM), "f": "x"}),
    C("export-out-is-file", with_opt(EXPORT, "-o", "f"), ("-o", "f is a file"),
      {**base(FIXED_ARM), "f": "x"}),
    C("export-out-proc", with_opt(EXPORT, "-o", "/proc/x.op4"), ("-o", "/proc")),
    C("export-out-read-only", with_opt(EXPORT, "-o", "ro/x.op4"), ("-o", "cannot write"),
      {**base(FIXED_ARM), "ro": None}, root_skip=True),
    C("export-table-is-folder", with_opt(EXPORT, "-o", "p/p.op4"),
      ("-o", "p_component.toml", "is a folder"),
      {**base(FIXED_ARM), "p/p_component.toml": None}),
    C("export-bdf-is-folder", with_opt(EXPORT, "-o", "p/p.op4"), ("-o", "p.bdf", "is a folder"),
      {**base(FIXED_ARM), "p/p.bdf": None}),
    C("export-mtx-file-is-folder", with_opt(EXPORT, "-o", "p"), ("-o", "arm_M.mtx", "folder"),
      {**base(FIXED_ARM), "p/arm_M.mtx": None, "p/keep.txt": "x"}),
    # a component no instance uses: a warning about it, then an error blaming its joint
    C("export-unused-component", with_opt(EXPORT, "--component", "spare"),
      ("--component", "'spare' is not used by any instance"), absent=("warning",),
      files=base(FIXED_ARM, extra='\n[component.spare]\nfe = { generator = "beam", length = '
                 '1.0, elements = 2, material = "al", section = "tube" }\n')),
    # any error after a warning was two lines (here the unused component's warning)
    C("frf-bad-force-after-warning", frf(force="nosuch:1:ux"), ("--force", "nosuch"),
      absent=("warning",), files=base(extra='\n[component.spare]\nfe = { generator = "beam", '
                                      'length = 1.0, elements = 2, material = "al", '
                                      'section = "tube" }\n')),
    C("export-binary-folder", (*with_opt(EXPORT, "-o", "p"), "--binary"),
      ("--binary", "no effect", "Matrix Market")),
    # pyNastran 1.4.1's binary OP4 writer crashed ("pack expected 4 items", exit 1)
    C("export-binary-op4", (*EXPORT, "--binary"),
      ("--binary", "binary OP4 cannot be written", "ASCII OP4"), base(FIXED_ARM)),
    # names too long for the file system (255 bytes): OSError 'File name too long', exit 1,
    # from a stat of the path or from the temporary it is written through, after the work
    *(C(f"name-too-long-{cid}", argv, (opt, "a name of", "above the 255 bytes"))
      for cid, opt, argv in (
        ("ss-o", "-o", with_opt(SS, "-o", "a" * 300 + ".npz")),
        # a legal name is written through a shortened temporary; only a suffix too long
        # for any temporary is refused
        ("frf-csv-temporary", "--csv", frf(csv="a." + "b" * 240)),
        ("ss-o-folder", "-o", with_opt(SS, "-o", "a" * 300 + "/o.npz")),
        ("frf-csv", "--csv", frf(csv="a" * 300 + ".csv")),
        ("frf-plot", "--plot", frf(plot="a" * 300 + ".png")),
        ("codegen-o", "-o", with_opt(CODEGEN, "-o", "a" * 300)),
        ("eig-cache", "--cache", ("eig", S, "--cache", "a" * 300)),
        ("fmu-o", "-o", with_opt(FMU, "-o", "a" * 300 + ".fmu")),
        ("export-o", "-o", with_opt(EXPORT, "-o", "a" * 300 + ".op4")),
        ("export-folder", "-o", with_opt(EXPORT, "-o", "a" * 300)))),
    C("name-too-long-export-component-files",
      with_opt(with_opt(EXPORT, "-o", "p"), "--component", "b" * 250),
      ("-o", "_K.mtx", "a name of 256 bytes"),
      {S: BASE.replace(FIXED_ARM, "").replace("[component.arm]", f"[component.{'b' * 250}]")
       .replace('component = "arm"', f'component = "{"b" * 250}"')}),
    C("name-too-long-structure-file", ("check", "a" * 300 + ".toml"),
      ("aaaa…aaaa", ".toml: cannot read: File name too long")),
    C("name-too-long-imported-stiffness", CHECK,
      ("component.frame.fe.stiffness", "cannot read: File name too long"),
      imported(IMP_TOML.replace('"K.mtx"', f'"{"k" * 300}.mtx"'))),
    # a folder on the way that is a link to nothing: 'Symlink loop from …' (ss, codegen,
    # export-component, fmu) or 'FileExistsError' when it was made (a dangling link), exit 1
    *(C(f"link-to-nothing-{cid}", argv, (opt, "is a symbolic link to nothing"),
        setup=lambda d, target=target: (d / "ld").symlink_to(target))
      for cid, opt, argv, target in (
          ("ss-o-loop", "-o", with_opt(SS, "-o", "ld/o.npz"), "ld"),
          ("ss-o-dangling", "-o", with_opt(SS, "-o", "ld/o.npz"), "nowhere/deeper"),
          ("codegen-o", "-o", with_opt(CODEGEN, "-o", "ld"), "ld"),
          ("codegen-o-under", "-o", with_opt(CODEGEN, "-o", "ld/gen"), "ld"),
          ("eig-cache", "--cache", ("eig", S, "--cache", "ld"), "ld"),
          ("fmu-o", "-o", with_opt(FMU, "-o", "ld/m.fmu"), "ld"),
          ("frf-csv", "--csv", frf(csv="ld/o.csv"), "ld"))),
    C("link-to-nothing-export-folder", with_opt(EXPORT, "-o", "ld"),
      ("-o", "is a symbolic link to nothing"), base(FIXED_ARM),
      setup=lambda d: (d / "ld").symlink_to("ld")),
    # an RBE2 whose centre is 100 km from its nodes: the message named collinear, coincident
    # or too few nodes only
    C("spider-centre-far", CHECK, (S, "attach[0].node", "the centre is far from them"),
      {S: BASE.replace('fe = { generator = "beam", length = 1.0, elements = 2, material = "al", '
                       'section = "tube" }',
                       'fe = { generator = "solid_block", size = [0.2, 0.2, 0.2], elements = '
                       '[2, 2, 2], material = { E = 7e10, rho = 2700.0, nu = 0.3 } }')
       .replace("node = 1\nfree", 'node = { spider = "rbe2", id = 100, centre = [1e5, 0.1, '
                '0.1], nodes = [1, 4, 7, 10, 13, 16, 19, 22, 25] }\nfree')
       .replace('instance = "arm1"\nnode = 3', 'instance = "hub"\nnode = 3')
       .replace('dof = "arm1:3:uz"', 'dof = "hub:3:uz"')}),
    # a structure name of 300 characters named files CasADi could not open (exit 1)
    C("name-over-100-codegen", CODEGEN, (S, "name", "300 characters, above 100"),
      base('name = "demo"', f'name = "{"d" * 300}"')),
    # --- the command line itself ---
    C("cli-no-command", (), ("required",)),
    C("cli-unknown-command", ("eigen", S), ("invalid choice", "'eigen'")),
    C("cli-unknown-option", ("check", S, "--fast"), ("unrecognized", "--fast")),
    C("cli-check-missing-file-argument", ("check",), ("file",)),
]


def _write(folder: Path, files: dict) -> None:
    for name, content in files.items():
        p = folder / name
        p.parent.mkdir(parents=True, exist_ok=True)
        if content is None:
            p.mkdir()
        elif isinstance(content, bytes):
            p.write_bytes(content)
        else:
            p.write_text(content)


def _snapshot(folder: Path) -> dict[str, tuple[int, int]]:
    """Every file under ``folder`` (temporaries included) with its size and mtime."""
    out = {}
    for root, _, names in os.walk(folder):
        for n in names:
            st = os.lstat(os.path.join(root, n))
            out[os.path.relpath(os.path.join(root, n), folder)] = (st.st_size, st.st_mtime_ns)
    return out


def _run(argv) -> int:
    try:
        return main(list(argv))
    except SystemExit as exc:      # argparse's own errors
        return int(exc.code)


def test_corpus_is_large_and_ids_unique():
    ids = [c.id for c in CASES]
    assert len(ids) == len(set(ids))
    assert len(CASES) >= 150


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_exits_2_with_one_line(case: Case, tmp_path: Path, capsys, monkeypatch):
    if case.root_skip and os.geteuid() == 0:
        pytest.skip("root writes into read-only folders")
    _write(tmp_path, case.files or base())
    if case.setup is not None:
        case.setup(tmp_path)
    for name, content in case.files.items():
        if name in ("ro",) and content is None:
            os.chmod(tmp_path / name, 0o555)
    monkeypatch.chdir(tmp_path)
    before = _snapshot(tmp_path)
    code = _run(case.argv)
    out, err = capsys.readouterr()
    assert code == 2, err
    assert out == ""
    assert err.endswith("\n") and err.count("\n") == 1, err
    assert "Traceback" not in err and "internal error" not in err
    for s in case.expect:
        assert s in err, err
    for s in case.absent:
        assert s not in err, err
    assert _snapshot(tmp_path) == before      # nothing created, nothing half-written


# --- closed pipes and Ctrl-C: cmsgen in a child process ---

#: The child says "go" when ``main`` has entered its ``try`` (the first call of ``_run``), so
#: that a signal sent then always falls inside it, however the child is scheduled.
CHILD = ("import sys\nfrom cmsgen.cli import main as m\n"
         "def go(frame, event, arg):\n"
         "    if event == 'call' and frame.f_code is m._run.__code__:\n"
         "        sys.setprofile(None)\n"
         "        print('go', flush=True)\n"
         "sys.setprofile(go)\n"
         "sys.exit(m.main(sys.argv[1:]))\n")
#: A structure whose global FE eigen-analysis takes many seconds: interrupted long before.
SLOW = BASE.replace("elements = 4,", "elements = 20000,")


def _child(argv, cwd: Path, env: dict | None = None) -> subprocess.Popen:
    p = subprocess.Popen([sys.executable, "-c", CHILD, *argv], cwd=cwd, text=True,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         env={**os.environ, **(env or {})})
    assert p.stdout.readline() == "go\n"          # the interpreter runs main from here on
    return p


def _wait_for(path: Path, p: subprocess.Popen) -> None:
    while not path.exists():
        assert p.poll() is None, p.stderr.read()
        try:
            p.wait(timeout=0.05)
        except subprocess.TimeoutExpired:
            pass


@pytest.mark.parametrize("delay", [0.0, 0.5, 2.0], ids=["start-up", "loading", "solving"])
def test_ctrl_c_exits_130_with_one_line(tmp_path: Path, delay: float):
    (tmp_path / S).write_text(SLOW)
    p = _child(["fe-eig", S, "--modes", "60"], tmp_path)
    if delay:
        try:
            p.wait(timeout=delay)        # the child must still be working afterwards
        except subprocess.TimeoutExpired:
            pass
    assert p.poll() is None
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=300)
    assert p.returncode == EXIT_INTERRUPTED
    assert err == "cmsgen: interrupted\n" and out == ""


def _children(pid: int) -> list[int]:
    """Process ids whose parent is ``pid`` (Linux /proc)."""
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(entry.name))
    return out


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux /proc")
def test_ctrl_c_with_two_workers_ends_every_process(tmp_path: Path):
    # A terminal's Ctrl-C reaches the whole process group: cmsgen and its two Dask workers.
    (tmp_path / S).write_text(SLOW)
    p = subprocess.Popen([sys.executable, "-c", CHILD, "eig", S, "--modes", "5", "--workers",
                          "2"], cwd=tmp_path, text=True, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, start_new_session=True)
    try:
        assert p.stdout.readline() == "go\n"
        while len(_children(p.pid)) < 3:          # the resource tracker and two workers
            assert p.poll() is None, p.stderr.read()
            try:
                p.wait(timeout=0.05)
            except subprocess.TimeoutExpired:
                pass
        os.killpg(p.pid, signal.SIGINT)
        out, err = p.communicate(timeout=120)
        assert p.returncode == EXIT_INTERRUPTED
        assert err == "cmsgen: interrupted\n" and out == ""
        for _ in range(600):                      # the workers end with it (their nanny, 5 s)
            if not _group_alive(p.pid):
                break
            time.sleep(0.05)
        assert not _group_alive(p.pid)
    finally:
        if _group_alive(p.pid):
            os.killpg(p.pid, signal.SIGKILL)


def test_ctrl_c_during_compilation(tmp_path: Path):
    _write(tmp_path, base())
    cc = tmp_path / "slowcc"
    cc.write_text('#!/bin/sh\ntouch "$CMSGEN_TEST_MARK"\nexec sleep 300\n')
    cc.chmod(0o755)
    mark = tmp_path / "compiling"
    p = _child(["codegen", S, "-o", "gen", "--cc", str(cc)], tmp_path,
               {"CMSGEN_TEST_MARK": str(mark)})
    _wait_for(mark, p)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=300)
    assert p.returncode == EXIT_INTERRUPTED
    assert err == "cmsgen: interrupted\n" and out == ""
    assert not (tmp_path / "gen").exists()


@pytest.mark.parametrize("argv", [("eig", S, "--modes", "5"), ("fe-eig", S, "--modes", "5"),
                                  ("check", S, "--json")], ids=["eig", "fe-eig", "check"])
def test_closed_pipe_exits_quietly(tmp_path: Path, argv):
    _write(tmp_path, base())
    p = _child(argv, tmp_path)
    p.stdout.close()                               # as `cmsgen … | head -1` does
    err = p.stderr.read()
    p.wait(timeout=300)
    assert p.returncode == EXIT_PIPE
    assert err == ""


# --- damaged caches and the temporaries of killed runs: rebuilt or removed, never a crash ---

DEAD_PID = 999_999_999          # above any pid_max: no such process


def _eig(capsys, *extra: str) -> tuple[int, str, str]:
    code = _run(("eig", S, "--modes", "5", "--json", *extra))
    out, err = capsys.readouterr()
    return code, out, err


def _damage_folder(entry: Path) -> None:
    entry.unlink()
    entry.mkdir()
    (entry / "x").write_text("not a mode set")


def _damage_rows(entry: Path) -> None:
    with np.load(entry, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    arrays["vectors"] = arrays["vectors"][:-1]           # one row short of the model
    with open(entry, "wb") as f:
        np.savez(f, **arrays)


def _damage_garbage(entry: Path) -> None:
    entry.write_bytes(GARBAGE)


@pytest.mark.parametrize("damage", [_damage_folder, _damage_rows, _damage_garbage],
                         ids=["folder", "wrong-row-count", "garbage"])
def test_damaged_cache_entry_is_rebuilt_with_a_warning(tmp_path: Path, capsys, monkeypatch,
                                                       damage):
    _write(tmp_path, base())
    monkeypatch.chdir(tmp_path)
    code, first, err = _eig(capsys, "--cache", "c")
    assert code == 0 and err == ""
    entries = sorted((tmp_path / "c").glob("*.npz"))
    assert len(entries) == 2                  # hub and arm1
    damage(entries[0])
    code, again, err = _eig(capsys, "--cache", "c")
    assert code == 0
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("cmsgen: warning: mode-set cache entry")
    assert entries[0].name in lines[0] and "rebuilt" in lines[0]
    assert json.loads(again)["cms_hz"] == json.loads(first)["cms_hz"]
    assert entries[0].is_file()               # rewritten as a good entry
    code, third, err = _eig(capsys, "--cache", "c")
    assert code == 0 and err == "" and json.loads(third)["reductions"]["reused"] == 2


def test_stale_temporaries_of_killed_runs_are_removed(tmp_path: Path, capsys, monkeypatch):
    _write(tmp_path, base())
    (tmp_path / "c").mkdir()
    live_pid = os.getpid()                    # this test process: alive while cmsgen runs
    dead = [tmp_path / "c" / f".0123456789abcdef.{DEAD_PID}.cmsgen-x1.tmp",
            tmp_path / f".out.csv.{DEAD_PID}.cmsgen-x2.csv"]
    live = [tmp_path / "c" / f".fedcba9876543210.{live_pid}.cmsgen-y1.tmp",
            tmp_path / f".out.csv.{live_pid}.cmsgen-y2.csv"]
    for p in dead + live:
        p.write_text("half-written")
    other = tmp_path / ".unrelated.123.txt"   # not a cmsgen temporary: never touched
    other.write_text("keep")
    monkeypatch.chdir(tmp_path)
    # in-process, the "live" pid is cmsgen's own: its own temporaries are never removed
    code, _, err = _eig(capsys, "--cache", "c")
    assert code == 0 and err == ""
    code = _run((*FRF, "--csv", "out.csv"))
    capsys.readouterr()
    assert code == 0
    assert not any(p.exists() for p in dead)
    assert all(p.exists() for p in live) and other.exists()
    assert (tmp_path / "out.csv").is_file()


def test_modal_damping_at_least_one_is_allowed(tmp_path: Path, capsys, monkeypatch):
    """ζ ≥ 1 is overdamped but legal: every pole real and in the left half-plane."""
    _write(tmp_path, base())
    monkeypatch.chdir(tmp_path)
    code = _run(with_opt(SS, "--modal-damping", "1.5"))
    err = capsys.readouterr().err
    assert code == 0, err
    a = np.load(tmp_path / "out.npz")["A"]
    # the free axis's rigid-body poles are 0 to round-off, eps·|A| times their condition
    # (a defective double pole: about sqrt(eps)·|A|); 1e-6·|A| bounds that with margin
    assert np.all(np.linalg.eigvals(a).real <= 1e-6 * np.abs(a).max())
