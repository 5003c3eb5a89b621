"""``modelDescription.xml`` of the FMI 3.0 Model Exchange FMU (``cmsgen fmu --fmi 3``).

The variables of :mod:`cmsgen.export.fmu.fmi2_description` as ``Float64`` elements (the
derivative's ``derivative`` attribute is the state's value reference), plus the independent
variable ``time`` at value reference n (after the outputs); ``ModelStructure`` lists
``Output``, ``ContinuousStateDerivative`` and ``InitialUnknown`` (derivatives and outputs).
"""

from __future__ import annotations

from collections.abc import Sequence
from datetime import UTC, datetime
from typing import TYPE_CHECKING
from xml.etree import ElementTree as ET

from cmsgen.export.fmu.fmi2_description import describe

if TYPE_CHECKING:
    from cmsgen.export.fmu.archive import FmuVariables

__all__ = ["model_description_fmi3"]


def model_description_fmi3(name: str, token: str, v: FmuVariables, start: Sequence[float],
                           nominal: Sequence[float] | None = None) -> str:
    """The FMI 3.0 ``modelDescription.xml`` text (module docstring).

    Examples
    --------
    >>> from cmsgen.export.fmu.archive import FmuVariables
    >>> v = FmuVariables(("th", "th_dot"), ("tau",), (), ("th_acc",))
    >>> root = ET.fromstring(model_description_fmi3("demo", "{0}", v, [0.0] * 6))
    >>> [(e.get("name"), e.get("valueReference")) for e in root.find("ModelVariables")][:3]
    [('time', '6'), ('th', '0'), ('th_dot', '1')]
    >>> [e.get("derivative") for e in root.find("ModelVariables") if e.get("derivative")]
    ['0', '1']
    """
    off = v.offsets
    nx = len(v.states)
    nominal = [1.0] * nx if nominal is None else nominal
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "3.0", "modelName": name, "instantiationToken": token,
        "description": f"cmsgen nonlinear dynamics of structure {name} (method III)",
        "generationTool": "cmsgen",
        "generationDateAndTime": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "variableNamingConvention": "flat"})
    ET.SubElement(root, "ModelExchange", {
        "modelIdentifier": name, "needsCompletedIntegratorStep": "false",
        "canGetAndSetFMUState": "false", "canSerializeFMUState": "false",
        "providesDirectionalDerivatives": "false", "providesAdjointDerivatives": "false"})
    mv = ET.SubElement(root, "ModelVariables")

    def var(vname: str, vr: int, desc: str, **attrs: str) -> None:
        ET.SubElement(mv, "Float64", {"name": vname, "valueReference": str(vr),
                                      "description": desc, **attrs})

    var("time", off["n"], "simulation time [s]", causality="independent",
        variability="continuous")
    for k, s in enumerate(v.states):
        extra = {"nominal": repr(float(nominal[k]))} if nominal[k] != 1.0 else {}
        var(s, off["x"] + k, describe("state", s), causality="local",
            variability="continuous", initial="exact", start=repr(float(start[off["x"] + k])),
            **extra)
    for k, s in enumerate(v.states):
        var(f"der({s})", off["dx"] + k, f"time derivative of {s}", causality="local",
            variability="continuous", initial="calculated", derivative=str(off["x"] + k))
    for kind, first, names in (("input", off["u"], v.inputs), ("driven", off["r"], v.driven)):
        for k, s in enumerate(names):
            var(s, first + k, describe(kind, s), causality="input", variability="continuous",
                start=repr(float(start[first + k])))
    for k, s in enumerate(v.outputs):
        var(s, off["y"] + k, describe("output", s), causality="output",
            variability="continuous", initial="calculated")
    ms = ET.SubElement(root, "ModelStructure")
    y_vr = [off["y"] + k for k in range(len(v.outputs))]
    dx_vr = [off["dx"] + k for k in range(nx)]
    for r in y_vr:
        ET.SubElement(ms, "Output", {"valueReference": str(r)})
    for r in dx_vr:
        ET.SubElement(ms, "ContinuousStateDerivative", {"valueReference": str(r)})
    for r in sorted(dx_vr + y_vr):
        ET.SubElement(ms, "InitialUnknown", {"valueReference": str(r)})
    ET.indent(root)
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, "unicode") + "\n"
