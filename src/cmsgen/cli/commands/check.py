"""``cmsgen check FILE``: validate a structure file and every matrix; one-screen summary.

Exit status 2 (one line naming the file, the component and the fault) on an indefinite
stiffness, more zero-energy modes than the supports and free joint axes allow, a total mass
≤ 0 or a negative mass diagonal entry; ``--allow-indefinite`` and ``--allow-mechanism``
accept the first two on purpose (they are then listed as accepted). Modes below
``--rigid-cutoff`` (default 1e-3 Hz) are zero-energy modes.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

from cmsgen import api
from cmsgen.cli.common import add_runtime_options
from cmsgen.cli.flags import flag_keys
from cmsgen.cli.output import emit_json
from cmsgen.fe.condense import component_massless, describe_massless, massless_dofs
from cmsgen.model.spiders import dofs_per_node, spider_summary
from cmsgen.modes.given import ReducedFE

__all__ = ["FLAGS", "register", "run"]

#: The flag of each parameter of :func:`cmsgen.api.check` (keys of its input errors).
FLAGS = {"rigid_hz": "--rigid-cutoff"}
#: How the API's messages name the switches that accept a fault.
SWITCHES = {"allow_mechanism": "--allow-mechanism", "allow_indefinite": "--allow-indefinite"}


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``check`` sub-command."""
    p = sub.add_parser("check", help="validate a structure file and its matrices")
    p.add_argument("file", help="structure file (TOML)")
    p.add_argument("--json", action="store_true", help="one JSON object on standard output")
    p.add_argument("--strict", action="store_true",
                   help="exit with status 2 when a matrix check gives a warning")
    p.add_argument("--rigid-cutoff", type=float, default=api.RIGID_HZ, metavar="HZ",
                   help="frequency below which a mode counts as a zero-energy (rigid-body) mode "
                        f"(default {api.RIGID_HZ:g} Hz)")
    p.add_argument("--allow-mechanism", action="store_true",
                   help="accept more zero-energy modes than the supports and free joint axes "
                        "allow (a mechanism or disconnected parts) instead of exit status 2")
    p.add_argument("--allow-indefinite", action="store_true",
                   help="accept a stiffness that is not positive semi-definite instead of "
                        "exit status 2")
    add_runtime_options(p)
    p.set_defaults(run=run)


def _nodes(fe) -> int:
    """The nodes of ``fe``: a reduced component's boundary nodes, not the pseudo-nodes that
    hold its modal coordinates in the 6-per-node layout (exp/arm: 1, not 3)."""
    return int(fe.n_boundary) if isinstance(fe, ReducedFE) else int(fe.n_nodes)


def _summary(rep: api.CheckReport) -> dict:
    s = rep.structure
    comps = {}
    for name, fe in rep.components.items():
        chk = rep.checks[name]
        comps[name] = {"source": fe.source, "nodes": _nodes(fe), "dof": int(fe.active_dofs.size),
                       "dofs_per_node": dofs_per_node(fe),
                       "modes": {"set": s.components[name].modes.set,
                                 "normal": s.components[name].modes.normal},
                       "check": {k: v for k, v in dataclasses.asdict(chk).items()},
                       "massless": int(component_massless(fe).size),
                       **({"reduced": {"boundary_nodes": [int(v) for v in fe.boundary_nodes],
                                       "boundary_dof": int(6 * fe.n_boundary - fe.absent[
                                           : 6 * fe.n_boundary].sum()),
                                       "modal": fe.n_modal}}
                          if isinstance(fe, ReducedFE) else {}),
                       "used": name not in rep.unused, "ok": chk.ok}
    insts = [{"name": s.root, "component": s.root, "parent": None}]
    for a in s.attachments:
        insts.append({"name": a.name, "component": a.component, "parent": a.parent,
                      "parent_node": a.parent_node, "node": a.node,
                      "free_axes": list(a.free_axes), "driven_axes": list(a.driven_axes)})
    return {"name": s.name, "file": str(s.path), "free": s.free, "clamped": list(s.clamped),
            "components": comps, "instances": insts,
            "payloads": [{"instance": p.instance, "node": p.node, "mass": p.mass,
                          "in_modes": p.in_modes} for p in s.payloads],
            "spiders": spider_summary(s, rep.components),
            "dof": {"fe": rep.global_fe.n_dof,
                    "massless": int(massless_dofs(rep.global_fe.mass).size)},
            "global": dataclasses.asdict(rep.global_check),
            "rigid_cutoff_hz": rep.rigid_hz, "accepted": list(rep.accepted),
            "advice": list(rep.advice),
            "ok": all(c.ok for c in rep.checks.values()) and not rep.accepted,
            "timing_s": rep.timing_s}


def run(args: argparse.Namespace) -> int:
    """Validate ``args.file`` and print the summary."""
    with flag_keys(FLAGS):
        rep = api.check(args.file, rigid_hz=args.rigid_cutoff,
                        allow_mechanism=args.allow_mechanism,
                        allow_indefinite=args.allow_indefinite, switch_names=SWITCHES)
    summary = _summary(rep)
    status = 2 if args.strict and not summary["ok"] else 0
    if args.json:
        emit_json(summary)
        return status
    from cmsgen.fe.checks import format_check

    s = rep.structure
    n_massless = int(massless_dofs(rep.global_fe.mass).size)
    print(f"{s.name}: {s.path}")
    print(f"  {'clamped at root nodes ' + str(list(s.clamped)) if s.clamped else 'free in space'}"
          f"; {len(s.instances)} instance(s), global FE {rep.global_fe.n_dof} DOFs"
          + (f" ({n_massless} massless, condensed statically)" if n_massless else ""))
    for name, fe in rep.components.items():
        m = s.components[name].modes
        nodes = (f"{fe.n_boundary} node(s) + {fe.n_modal} modal coordinates"
                 if isinstance(fe, ReducedFE) else f"{fe.n_nodes} nodes")
        print(f"  component {name}: {fe.source}, {nodes}, {fe.active_dofs.size} DOFs,"
              f" modes {m.set}" + ("" if m.set == "given" else
                                    f"/{'all' if m.normal is None else m.normal}")
              + ("; no instance uses it (checked, not assembled)" if name in rep.unused
                 else ""))
        print(f"    DOFs per node: {summary['components'][name]['dofs_per_node']}")
        for line in format_check(rep.checks[name]):
            print(f"    {line}")
        if isinstance(fe, ReducedFE):
            nb = 6 * fe.n_boundary - int(fe.absent[: 6 * fe.n_boundary].sum())
            print(f"    reduced: {fe.n_boundary} boundary node(s) ({nb} DOFs) + "
                  f"{fe.n_modal} modal coordinates")
        if component_massless(fe).size:
            print(f"    {describe_massless(fe)}")
    for item in summary["instances"]:
        if item["parent"] is None:
            print(f"  instance {item['name']} (root)")
            continue
        axes = ",".join(item["free_axes"]) or "none"
        driven = ",".join(item["driven_axes"])
        print(f"  instance {item['name']}: {item['component']} node {item['node']} on "
              f"{item['parent']}:{item['parent_node']}, free axes {axes}"
              + (f", driven axes {driven}" if driven else ""))
    for sp_ in summary["spiders"]:
        print(f"  spider {sp_['kind']} {sp_['instance']}:{sp_['id']} ({sp_['key']}): centre "
              f"{sp_['centre']}, {sp_['nodes']} nodes; {sp_['note']}")
    for p in s.payloads:
        where = "in its modes" if p.in_modes else "appended in the synthesis only"
        print(f"  payload {p.name or '-'}: {p.mass:g} kg at {p.instance}:{p.node}, {where}")
    g = rep.global_check
    if g.n_zero < 0:                    # no mass, or no reliable factorisation of K ± δM
        print("  assembled: eigenvalue counts not computed (no reliable factorisation)")
    else:
        print(f"  assembled: {g.n_zero} zero-energy mode(s) (allowed {g.allowed}), "
              f"{g.n_negative} negative, |f| <= {np.sqrt(g.zero_threshold) / (2 * np.pi):.2g} Hz")
    for item in rep.accepted:
        print(f"  accepted: {item}")
    for item in rep.advice:
        print(f"  advice: {item}")
    n_warn = sum(len(c.warnings) for c in rep.checks.values()) + len(rep.accepted)
    print("  ok" if n_warn == 0 else f"  {n_warn} warning(s): see above")
    return status
