"""An FMI 2.0 (or 3.0) Model Exchange FMU of a generated library (``cmsgen fmu``).

The FMU integrates the generated nonlinear dynamics ``<name>_dynamics`` (x, u[, r]) → ẋ with
outputs ``<name>_output`` (x, u[, r]) → y (:mod:`cmsgen.export.dynamics.structure_codegen`). Its
real variables, in value-reference order, are

    x  (continuous states, local, start values x₀ = 0 unless given)     value refs 0 … n_x − 1
    ẋ  (their derivatives ``der(NAME)``, local, calculated)             n_x … 2 n_x − 1
    u  (inputs: nodal loads, joint torques)                              then n_u
    r  (inputs: driven angles, rates, accelerations)                     then n_r
    y  (outputs, calculated)                                             then n_y

all named exactly as in ``<name>.json`` (``x``, ``u``, ``r``, ``y``). The wrapper is the C file
``c/fmi2_wrapper.c`` of this package, configured by a generated header
``cmsgen_fmu_config.h`` of sizes, value-reference offsets, the GUID and the start values;
it is compiled with the generated sources and the vendored FMI 2.0 headers (``c/fmi2/``,
BSD-2-Clause) into ``binaries/linux64/<name>.so``, the one build of those sources (the
library need not have been compiled: ``codegen(compiled=False)``; cmsgen's kernels among them
with their own flags, warnings as errors, as in ``lib<name>.so``). The FMU also carries
``sources/`` (every C file and header it was built from), ``resources/<name>.json`` (the
library's description) and ``modelDescription.xml``. Damping is the structure file's, built
into the dynamics: it is not a parameter of the FMU. ``version="3.0"`` builds
the FMI 3.0 FMU instead: ``c/fmi3_wrapper.c`` with the same header and the vendored FMI 3.0
headers (``c/fmi3/``), the binary in ``binaries/x86_64-linux/``, the variable ``time`` added
(:mod:`cmsgen.export.fmu.fmi3_description`).
"""

from __future__ import annotations

import hashlib
import json
import shutil
import tempfile
import uuid
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from cmsgen.errors import InputError, ModelError
from cmsgen.export.fmu.fmi2_description import model_description

__all__ = ["FmuVariables", "build_fmu", "config_header"]

C_DIR = Path(str(resources.files("cmsgen.export") / "c"))
# per FMI version: the wrapper, the vendored headers' folder and names, the binaries folder
VERSIONS = {
    "2.0": ("fmi2_wrapper.c", "fmi2",
            ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"), "linux64"),
    "3.0": ("fmi3_wrapper.c", "fmi3",
            ("fmi3Functions.h", "fmi3FunctionTypes.h", "fmi3PlatformTypes.h"), "x86_64-linux"),
}
CONFIG = "cmsgen_fmu_config.h"


@dataclass(frozen=True)
class FmuVariables:
    """The FMU's variables by kind, each in the order of ``<name>.json``.

    Examples
    --------
    >>> v = FmuVariables(("q", "q_dot"), ("f",), (), ("y",))
    >>> v.offsets
    {'x': 0, 'dx': 2, 'u': 4, 'r': 5, 'y': 5, 'n': 6}
    """

    states: tuple[str, ...]
    inputs: tuple[str, ...]
    driven: tuple[str, ...]
    outputs: tuple[str, ...]

    def __post_init__(self) -> None:
        names = [*self.states, *(f"der({s})" for s in self.states), *self.inputs,
                 *self.driven, *self.outputs]
        seen: set[str] = set()
        for n in names:
            if n in seen:
                raise ModelError(f"the FMU variable name {n!r} is used twice (states "
                                 f"{list(self.states)}, inputs {list(self.inputs)}, "
                                 f"{list(self.driven)}, outputs {list(self.outputs)})")
            seen.add(n)
        if not self.states:
            raise ModelError("an FMU needs at least one continuous state")

    @classmethod
    def from_metadata(cls, meta: Mapping) -> FmuVariables:
        """The variables of a generated library's ``<name>.json`` content."""
        return cls(tuple(meta["x"]), tuple(meta["u"]), tuple(meta.get("r", ())),
                   tuple(meta["y"]))

    @property
    def offsets(self) -> dict[str, int]:
        """First value reference of each kind, and the total ``n``."""
        nx = len(self.states)
        u = 2 * nx
        r = u + len(self.inputs)
        y = r + len(self.driven)
        return {"x": 0, "dx": nx, "u": u, "r": r, "y": y, "n": y + len(self.outputs)}


def _start_vector(v: FmuVariables, start: Mapping[str, float] | None) -> list[float]:
    """Start values of all variables by value reference (states and inputs; 0 elsewhere)."""
    off = v.offsets
    values = [0.0] * off["n"]
    index = {n: k for k, n in enumerate(v.states)}
    index.update({n: off["u"] + k for k, n in enumerate((*v.inputs, *v.driven))})
    for name, value in (start or {}).items():
        if name not in index:
            raise InputError(f"{name!r} is not a state or an input of the FMU (states: "
                             f"{', '.join(v.states)}; inputs: "
                             f"{', '.join((*v.inputs, *v.driven)) or 'none'})", key="start")
        if not np.isfinite(float(value)):         # it is written into the C source
            raise InputError(f"the start value of {name!r} must be a finite number, got "
                             f"{value!r}", key="start")
        values[index[name]] = float(value)
    return values


def _nominal_vector(v: FmuVariables, nominal: Mapping[str, float] | None) -> list[float]:
    """Nominal values of the states (1 unless given; positive)."""
    values = [1.0] * len(v.states)
    index = {n: k for k, n in enumerate(v.states)}
    for name, value in (nominal or {}).items():
        if name not in index:
            raise InputError(f"{name!r} is not a state of the FMU (states: "
                             f"{', '.join(v.states)})", key="nominal")
        if not float(value) > 0.0 or not np.isfinite(value):
            raise InputError(f"the nominal value of {name!r} must be positive and finite, "
                             f"got {value!r}", key="nominal")
        values[index[name]] = float(value)
    return values


def config_header(name: str, guid: str, v: FmuVariables, start: Sequence[float],
                  nominal: Sequence[float] | None = None) -> str:
    """``cmsgen_fmu_config.h``: the constants that configure ``fmi2_wrapper.c`` for ``name``.

    Examples
    --------
    >>> v = FmuVariables(("th", "th_dot"), ("tau",), (), ())
    >>> h = config_header("demo", "{0}", v, [0.0] * 5)
    >>> "#define CMSGEN_FMU_NV 5" in h, '#include "demo.h"' in h
    (True, True)
    """
    off = v.offsets
    nominal = [1.0] * len(v.states) if nominal is None else nominal
    consts = {"NX": len(v.states), "NU": len(v.inputs), "NR": len(v.driven),
              "NY": len(v.outputs), "NV": off["n"], "VR_X": off["x"], "VR_DX": off["dx"],
              "VR_U": off["u"], "VR_R": off["r"], "VR_Y": off["y"]}
    lines = [f"/* generated by cmsgen fmu: configures fmi2_wrapper.c for model {name} */",
             "#ifndef CMSGEN_FMU_CONFIG_H", "#define CMSGEN_FMU_CONFIG_H",
             f'#include "{name}.h"',
             f'#define CMSGEN_FMU_GUID "{guid}"',
             f"#define CMSGEN_FMU_DYNAMICS {name}_dynamics",
             f"#define CMSGEN_FMU_OUTPUT {name}_output",
             *(f"#define CMSGEN_FMU_{k} {n}" for k, n in consts.items()),
             "#define CMSGEN_FMU_START { " + ", ".join(f"{x!r}" for x in start) + " }",
             "#define CMSGEN_FMU_NOMINAL { " + ", ".join(f"{x!r}" for x in nominal) + " }",
             "#endif"]
    return "\n".join(lines) + "\n"


def _guid(paths: Sequence[Path], v: FmuVariables, start: Sequence[float]) -> str:
    h = hashlib.sha256()
    for p in sorted(paths, key=lambda p: p.name):
        h.update(p.name.encode() + b"\0" + p.read_bytes())
    h.update(json.dumps([v.states, v.inputs, v.driven, v.outputs, list(start)]).encode())
    return "{" + str(uuid.UUID(bytes=h.digest()[:16], version=4)) + "}"


def build_fmu(library_dir: str | Path, name: str, out: str | Path, *,
              start: Mapping[str, float] | None = None,
              nominal: Mapping[str, float] | None = None, version: str = "2.0",
              cc: str = "cc", cflags: Sequence[str] | None = None) -> FmuVariables:
    """Compile the generated library in ``library_dir`` with the FMI 2.0 (or, ``version="3.0"``,
    3.0) wrapper into the FMU file ``out`` (module docstring).

    ``start`` gives start values by name (states: the initial state x₀; inputs), ``nominal``
    the states' nominal magnitudes (default 1; an integrator's absolute tolerance is its
    relative tolerance times the nominal, fmi2GetNominalsOfContinuousStates); an FMI 3.0 FMU
    has its binary in ``binaries/x86_64-linux/`` and the variable ``time``; ``cflags``
    default to those the library was generated for (``<name>.json``).
    The C files of cmsgen's kernels (``compiler.kernels`` of ``<name>.json``) are compiled
    with :func:`~cmsgen.export.emit.kernels.kernel_flags` (warnings are errors); a failure
    with ``cflags`` given other than the defaults is an :class:`InputError` keyed ``cflags``
    (:func:`~cmsgen.export.emit.compiler.compile_sources`).

    Examples
    --------
    >>> import tempfile, casadi as ca
    >>> from cmsgen.export.emit.codegen import generate_library
    >>> x, u = ca.SX.sym("x", 2), ca.SX.sym("u", 1)
    >>> d = Path(tempfile.mkdtemp())
    >>> meta = {"x": ["th", "th_dot"], "u": ["tau"], "y": ["th_acc"]}
    >>> _ = generate_library({"dynamics": ca.Function("f", [x, u], [ca.vertcat(x[1], u)]),
    ...                       "output": ca.Function("g", [x, u], [u])}, "demo", d / "gen",
    ...                      metadata=meta)
    >>> build_fmu(d / "gen", "demo", d / "demo.fmu").states
    ('th', 'th_dot')
    >>> sorted(zipfile.ZipFile(d / "demo.fmu").namelist())[:2]
    ['binaries/linux64/demo.so', 'modelDescription.xml']
    """
    from cmsgen.export.emit.compiler import DEFAULT_CFLAGS, compile_sources
    from cmsgen.export.fmu.fmi3_description import model_description_fmi3

    if version not in VERSIONS:
        raise InputError(f"FMI version {version!r} is not one of {', '.join(VERSIONS)}",
                         key="version")
    wrapper, hdir, headers, platform = VERSIONS[version]
    library_dir = Path(library_dir)
    meta = json.loads((library_dir / f"{name}.json").read_text())
    v = FmuVariables.from_metadata(meta)
    values = _start_vector(v, start)
    nominals = _nominal_vector(v, nominal)
    built = meta.get("compiler", {})
    flags = list(built.get("cflags", ["-O2", "-fPIC"]) if cflags is None else cflags)
    kernels = set(built.get("kernels", ()))         # cmsgen's own C: compiled with its flags
    gen_c = sorted(library_dir.glob("*.c"))          # every C file the library was built from
    gen_h = sorted(library_dir.glob("*.h"))
    with tempfile.TemporaryDirectory(prefix="cmsgen-fmu-") as tmp_name:
        tmp = Path(tmp_name)
        src = tmp / "sources"
        src.mkdir()
        for p in (*gen_c, *gen_h):
            shutil.copy2(p, src / p.name)
        for h in headers:
            shutil.copy2(C_DIR / hdir / h, src / h)
        shutil.copy2(C_DIR / wrapper, src / wrapper)
        guid = _guid([*gen_c, *gen_h, C_DIR / wrapper], v, [*values, *nominals])
        (src / CONFIG).write_text(config_header(name, guid, v, values, nominals))
        c_files = [src / wrapper, *(src / p.name for p in gen_c)]
        so = tmp / f"{name}.so"
        # every #include is quoted, of a file beside the includer: no -I, so that an error
        # names the caller's flags only; those of the library's JSON are not the caller's
        compile_sources([p for p in c_files if p.name not in kernels], so, cc=cc,
                        cflags=flags, kernels=[p for p in c_files if p.name in kernels],
                        defaults=flags if cflags is None else DEFAULT_CFLAGS)
        xml = (model_description(name, guid, v, values, [p.name for p in c_files], nominals)
               if version == "2.0" else model_description_fmi3(name, guid, v, values, nominals))
        with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as z:
            z.writestr("modelDescription.xml", xml)
            z.write(so, f"binaries/{platform}/{name}.so")
            z.write(library_dir / f"{name}.json", f"resources/{name}.json")
            for p in sorted(src.iterdir()):
                z.write(p, f"sources/{p.name}")
    return v
