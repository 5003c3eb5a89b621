"""``cmsgen export-component``: a component's reduced K and M, as OP4 + BDF or Matrix Market.

The component's first attached instance J (its joint node the boundary) is reduced as cmsgen
does in the synthesis: its mode set Φ (non-rigid columns, zero at J for a fixed or
constraint set of a child without free axes) and the rigid-body modes about J, Φ_r(J),

    Z = [Φ_r(J) | Φ],     K_r = Zᵀ K Z,   M_r = Zᵀ M Z      (6 + m, 6 + m)

so the first six coordinates are the six DOFs of J (component frame: u_J = u_b since Φ is
zero at J) and the rest the modal coordinates — the Craig–Bampton form that
``modes = { set = "given" }`` reads back (:mod:`cmsgen.modes.given`), giving the same
synthesis. OP4 (``OUT.op4``): KAA, MAA and a bulk-data file ``OUT.bdf`` beside it with the
GRID of J (in a CD frame if one is asked), ASET, SPOINTs and QSET1 of the modal coordinates.
Matrix Market (any other ``OUT``, a folder): ``NAME_K.mtx``, ``NAME_M.mtx``,
``NAME_nodes.csv``. Both write ``NAME_component.toml``, the ``[component.NAME]`` table that
reads the files back.
"""

from __future__ import annotations

import contextlib
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from cmsgen.assembly.placement import place_instances
from cmsgen.errors import InputError
from cmsgen.fe.io import write_matrix_market, write_nodes
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.model.components import build_components, instance_fe
from cmsgen.model.loader import load_structure
from cmsgen.model.structure import Structure
from cmsgen.runtime.cluster import Runner, open_runner
from cmsgen.synthesis.modesets import instance_mode_sets

__all__ = ["ExportReport", "export_component", "reduced_component"]


@dataclass(frozen=True)
class ExportReport:
    """What ``export-component`` wrote."""

    component: str
    instance: str
    boundary_node: int
    n_modal: int
    files: tuple[Path, ...]


def reduced_component(structure: Structure, component: str, runner: Runner | None = None
                      ) -> tuple[str, int, np.ndarray, np.ndarray, np.ndarray]:
    """(instance, J, K_r, M_r, position of J) of ``component`` (module docstring); the
    reductions are tasks of ``runner`` (here when None).

    Examples
    --------
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> inst, j, k, m, x = reduced_component(s, "panel")
    >>> inst, j, k.shape, bool(np.allclose(k[:6], 0.0, atol=1e-6 * abs(k).max()))
    ('panel_left', 1, (18, 18), True)
    """
    if component not in structure.components:
        raise InputError(f"no component {component!r} (have: "
                         f"{', '.join(sorted(structure.components))})", key="component")
    atts = [a for a in structure.attachments if a.component == component]
    if not atts:
        raise InputError(f"component {component!r} is not attached to a parent: its joint node "
                         "is the boundary of the exported form", key="component")
    att = atts[0]
    if structure.children(att.name):
        raise InputError(f"instance {att.name!r} of {component!r} carries children: their "
                         "joint nodes would be boundary nodes too (only one is supported)",
                         key="component")
    if att.free_axes or att.driven_axes:
        raise InputError(f"instance {att.name!r} has free or driven joint axes: its rigid "
                         "joint rotations are not boundary DOFs", key="component")
    fes = build_components(structure)
    models = {i: instance_fe(structure, fes, i) for i in structure.instances}
    sets = instance_mode_sets(structure, models, place_instances(structure, fes),
                              runner=runner)
    fe, ms = models[att.name], sets[att.name]
    x_j = fe.coords[fe.node_index(att.node)]
    rigid = rigid_body_modes(fe.coords, x_j)
    rigid[fe.absent] = 0.0
    z = np.hstack([rigid, np.asarray(ms.vectors[:, ms.n_rigid:])])
    k, m = z.T @ (fe.stiffness @ z), z.T @ (fe.mass @ z)
    return att.name, int(att.node), 0.5 * (k + k.T), 0.5 * (m + m.T), x_j


def _toml_table(name: str, fe: str, structure: Structure) -> str:
    damping = structure.components[name].damping
    text = f"[component.{name}]\nfe = {{ {fe} }}\nmodes = {{ set = \"given\" }}\n"
    if damping.structural:
        text += f"damping = {{ structural = {damping.structural!r} }}\n"
    return text


def _write_op4(out: Path, name: str, node: int, x: np.ndarray, k: np.ndarray, m: np.ndarray,
               cd_frame: np.ndarray | None, binary: bool) -> list[Path]:
    from pyNastran.bdf.bdf import BDF

    from cmsgen.fe.io.nastran import write_op4_matrices

    q = k.shape[0] - 6
    spoints = node + 1 + np.arange(q)
    a = np.eye(3) if cd_frame is None else np.asarray(cd_frame, float)
    t = sp.block_diag([a, a, sp.identity(q)]).toarray()        # K_cd = Tᵀ K T (bdf.py)
    mats = {"KAA": t.T @ k @ t, "MAA": t.T @ m @ t}
    write_op4_matrices(out, mats, binary=binary)
    if binary:                     # pyNastran's binary writer is checked by reading back
        from cmsgen.fe.io.nastran import read_op4_matrices

        try:
            back = read_op4_matrices(out, {"stiffness": "KAA", "mass": "MAA"})
            ok = all(np.allclose(back[n].toarray(), mats[c], rtol=0, atol=1e-14 * abs(
                mats[c]).max()) for n, c in (("stiffness", "KAA"), ("mass", "MAA")))
        except InputError:
            ok = False
        if not ok:
            out.unlink()
            raise InputError("pyNastran's binary OP4 writer produced a file that does not read "
                             "back (its reader refuses it or gets other values); write ASCII "
                             "OP4 instead", key="binary")
    model = BDF(debug=None)
    cd = 0
    if cd_frame is not None:
        cd = 1
        model.add_cord2r(cd, origin=[0.0, 0.0, 0.0], zaxis=a[:, 2], xzplane=a[:, 0])
    model.add_grid(node, [float(v) for v in x], cp=0, cd=cd)
    model.add_aset([node], ["123456"])
    if q:
        model.add_spoint([int(v) for v in spoints])
        model.add_qset1([int(v) for v in spoints], "0")
    bdf = out.with_suffix(".bdf")
    with contextlib.redirect_stdout(io.StringIO()):
        model.write_bdf(str(bdf), size=16, is_double=True, enddata=True)
    return [out, bdf]


def export_component(path: str | Path | Structure, component: str, out: str | Path, *,
                     cd_frame: np.ndarray | None = None, binary: bool = False,
                     workers: int | Runner | None = None, scheduler: str | None = None
                     ) -> ExportReport:
    """Write ``component``'s reduced K and M (module docstring); ``OUT.op4`` or a folder.

    ``cd_frame`` (3, 3): axes (columns, component frame) of the CD frame the boundary grid's
    DOFs are written in (OP4 only); ``binary``: pyNastran's binary OP4 writer. The
    reductions run on ``workers`` processes or the Dask ``scheduler``
    (:mod:`cmsgen.runtime.cluster`).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> f = Path(__file__).parents[3] / "models" / "platform_with_panels.toml"
    >>> rep = export_component(f, "panel", Path(tempfile.mkdtemp()) / "panel")
    >>> rep.boundary_node, rep.n_modal, sorted(p.name for p in rep.files)[:2]
    (1, 12, ['panel_K.mtx', 'panel_M.mtx'])
    """
    structure = path if isinstance(path, Structure) else load_structure(path)
    with open_runner(workers, scheduler) as run:
        inst, node, k, m, x = reduced_component(structure, component, run)
    out = Path(out)
    if out.suffix.lower() == ".op4":
        out.parent.mkdir(parents=True, exist_ok=True)
        files = _write_op4(out, component, node, x, k, m, cd_frame, binary)
        fe = f'format = "op4", file = "{out.name}", bdf = "{out.with_suffix(".bdf").name}"'
        folder = out.parent
    else:
        if cd_frame is not None:
            raise InputError("a CD frame is an OP4/BDF notion; Matrix Market rows are in the "
                             "component frame", key="out")
        folder = out.with_suffix("") if out.suffix.lower() == ".mtx" else out
        folder.mkdir(parents=True, exist_ok=True)
        files = [folder / f"{component}_{s}" for s in ("K.mtx", "M.mtx", "nodes.csv")]
        write_matrix_market(files[0], k)
        write_matrix_market(files[1], m)
        write_nodes(files[2], np.array([node]), x[None, :])
        fe = (f'stiffness = "{files[0].name}", mass = "{files[1].name}", '
              f'nodes = "{files[2].name}", boundary = [{node}]')
    table = folder / f"{component}_component.toml"
    table.write_text(_toml_table(component, fe, structure), encoding="utf-8")
    return ExportReport(component, inst, node, k.shape[0] - 6, (*files, table))
