"""``modelDescription.xml`` of the FMI 2.0 Model Exchange FMU of :mod:`cmsgen.export.fmu.archive`.

One ``ScalarVariable`` (Real) per value reference, in the order of
:class:`~cmsgen.export.fmu.archive.FmuVariables`: the states (local, continuous, ``initial="exact"``
with their start values, the initial state), their derivatives ``der(NAME)`` (calculated,
``derivative`` = the state's 1-based index), the inputs u and r (input, with start values) and
the outputs (calculated); ``ModelStructure`` lists the outputs, the derivatives and, as the
initial unknowns, both (every dependency implied). No events, no FMU state, no directional
derivatives; variable names are ``flat`` (the names of ``<name>.json``, colons included).
"""

from __future__ import annotations

from collections.abc import Sequence
from datetime import UTC, datetime
from typing import TYPE_CHECKING
from xml.etree import ElementTree as ET

if TYPE_CHECKING:
    from cmsgen.export.fmu.archive import FmuVariables

__all__ = ["describe", "model_description"]


def describe(kind: str, name: str) -> str:
    """A one-line description of variable ``name`` of ``kind`` (state, input, driven, output).

    Examples
    --------
    >>> describe("input", "panel:z"), describe("driven", "panel:rot_z:rate")
    ('joint torque about a free axis [N m]', 'prescribed joint rate [rad/s]')
    """
    if kind == "state":
        return ("generalised velocity" if name.endswith("_dot") else "generalised coordinate")
    if kind == "input":
        return ("joint torque about a free axis [N m]" if len(name.split(":")) == 2
                else "nodal force [N] or torque [N m]")
    if kind == "driven":
        what = {"rate": "rate [rad/s]", "acc": "acceleration [rad/s2]"}
        return "prescribed joint " + what.get(name.rsplit(":", 1)[-1], "angle [rad]")
    return "output of " + name.rsplit(":", 1)[-1] if name.count(":") >= 3 else "output"


def model_description(name: str, guid: str, v: FmuVariables, start: Sequence[float],
                      sources: Sequence[str], nominal: Sequence[float] | None = None) -> str:
    """The ``modelDescription.xml`` text of the FMU (module docstring for the layout).

    Examples
    --------
    >>> from cmsgen.export.fmu.archive import FmuVariables
    >>> v = FmuVariables(("th", "th_dot"), ("tau",), (), ("th_acc",))
    >>> xml = model_description("demo", "{0}", v, [0.0] * 6, ["demo.c"])
    >>> root = ET.fromstring(xml)
    >>> [s.get("name") for s in root.iter("ScalarVariable")]
    ['th', 'th_dot', 'der(th)', 'der(th_dot)', 'tau', 'th_acc']
    >>> [u.get("index") for u in root.find("ModelStructure/Derivatives")]
    ['3', '4']
    """
    off = v.offsets
    nx = len(v.states)
    nominal = [1.0] * nx if nominal is None else nominal
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": name, "guid": guid,
        "description": f"cmsgen nonlinear dynamics of structure {name} (method III)",
        "generationTool": "cmsgen",
        "generationDateAndTime": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "variableNamingConvention": "flat", "numberOfEventIndicators": "0"})
    me = ET.SubElement(root, "ModelExchange", {
        "modelIdentifier": name, "completedIntegratorStepNotNeeded": "true",
        "canNotUseMemoryManagementFunctions": "false", "canGetAndSetFMUstate": "false",
        "canSerializeFMUstate": "false", "providesDirectionalDerivative": "false"})
    files = ET.SubElement(me, "SourceFiles")
    for s in sources:
        ET.SubElement(files, "File", {"name": s})
    mv = ET.SubElement(root, "ModelVariables")

    def var(vname: str, vr: int, desc: str, attrs: dict[str, str], real: dict[str, str]):
        e = ET.SubElement(mv, "ScalarVariable", {"name": vname, "valueReference": str(vr),
                                                 "description": desc, **attrs})
        ET.SubElement(e, "Real", real)

    for k, s in enumerate(v.states):
        var(s, off["x"] + k, describe("state", s),
            {"causality": "local", "variability": "continuous", "initial": "exact"},
            {"start": repr(float(start[off["x"] + k])),
             **({"nominal": repr(float(nominal[k]))} if nominal[k] != 1.0 else {})})
    for k, s in enumerate(v.states):
        var(f"der({s})", off["dx"] + k, f"time derivative of {s}",
            {"causality": "local", "variability": "continuous", "initial": "calculated"},
            {"derivative": str(k + 1)})
    for k, s in enumerate(v.inputs):
        var(s, off["u"] + k, describe("input", s),
            {"causality": "input", "variability": "continuous"},
            {"start": repr(float(start[off["u"] + k]))})
    for k, s in enumerate(v.driven):
        var(s, off["r"] + k, describe("driven", s),
            {"causality": "input", "variability": "continuous"},
            {"start": repr(float(start[off["r"] + k]))})
    for k, s in enumerate(v.outputs):
        var(s, off["y"] + k, describe("output", s),
            {"causality": "output", "variability": "continuous", "initial": "calculated"}, {})
    ms = ET.SubElement(root, "ModelStructure")
    y_index = [off["y"] + k + 1 for k in range(len(v.outputs))]    # 1-based, vr order
    dx_index = [nx + k + 1 for k in range(nx)]
    if y_index:                                   # the schema wants no empty <Outputs>
        outs = ET.SubElement(ms, "Outputs")
        for i in y_index:
            ET.SubElement(outs, "Unknown", {"index": str(i)})
    ders = ET.SubElement(ms, "Derivatives")
    for i in dx_index:
        ET.SubElement(ders, "Unknown", {"index": str(i)})
    init = ET.SubElement(ms, "InitialUnknowns")
    for i in sorted(dx_index + y_index):
        ET.SubElement(init, "Unknown", {"index": str(i)})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, "unicode") + "\n"
