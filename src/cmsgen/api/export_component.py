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
Matrix Market (``OUT`` a folder: one that exists, or a new name without an extension):
``NAME_K.mtx``, ``NAME_M.mtx``, ``NAME_nodes.csv``. Both write the ``[component.NAME]`` table
that reads them back: ``OUT_component.toml`` beside ``OUT.op4``, ``NAME_component.toml`` in
the folder. Any other ``OUT`` is refused, as is a
destination that cannot be written, before any work; the files are written all or none.
"""

from __future__ import annotations

import contextlib
import io
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from cmsgen.api.arguments import path as path_argument
from cmsgen.api.common import _structure
from cmsgen.assembly.placement import place_instances
from cmsgen.errors import InputError
from cmsgen.fe.io import write_matrix_market, write_nodes
from cmsgen.fe.rigid import rigid_body_modes
from cmsgen.geometry.rotations import check_rotation
from cmsgen.model.components import build_components, instance_models
from cmsgen.model.inputs import input_files
from cmsgen.model.structure import Structure
from cmsgen.pathnames import check_name_lengths, existing_ancestor, refuse_broken_links
from cmsgen.runtime.cluster import Runner, open_runner
from cmsgen.synthesis.modesets import instance_mode_sets
from cmsgen.tempfiles import atomic_write_all, check_not_input, check_target

__all__ = ["ExportReport", "export_component", "export_targets", "reduced_component"]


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

    K_r's rigid rows and columns (K Φ_r = 0 for a free component) are written as exact
    zeros where they are round-off, so that a check of the file reads no false residual.
    As in the synthesis, the mode set is that of the model the modes see
    (:func:`~cmsgen.model.components.modes_fe`: a payload with ``in_modes = false`` left
    out) and K_r, M_r are projected from the instance model with every payload, so that the
    result does not depend on where the reductions ran.

    Examples
    --------
    >>> from pathlib import Path
    >>> from cmsgen.model.loader import load_structure
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> inst, j, k, m, x = reduced_component(s, "panel")
    >>> inst, j, k.shape, bool(np.allclose(k[:6], 0.0, atol=1e-6 * abs(k).max()))
    ('panel_left', 1, (18, 18), True)
    """
    if component not in structure.components:
        raise InputError(f"no component {component!r} (have: "
                         f"{', '.join(sorted(structure.components))})", key="component")
    atts = [a for a in structure.attachments if a.component == component]
    if not atts and component != structure.root:
        raise InputError(f"component {component!r} is not used by any instance (neither the "
                         "root nor any [[attach]] names it): there is no reduced model of it "
                         "to export", key="component")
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
    models, eigen = instance_models(structure, fes)     # payloads in_modes = false: not in eigen
    sets = instance_mode_sets(structure, models, place_instances(structure, fes),
                              eigen_models=eigen, runner=runner)
    fe, ms = models[att.name], sets[att.name]
    x_j = fe.coords[fe.node_index(att.node)]
    rigid = rigid_body_modes(fe.coords, x_j)
    rigid[fe.absent] = 0.0
    z = np.hstack([rigid, np.asarray(ms.vectors[:, ms.n_rigid:])])
    k, m = z.T @ (fe.stiffness @ z), z.T @ (fe.mass @ z)
    k = 0.5 * (k + k.T)       # K Φ_r = 0: entries of its rows within 10 ε |Φ_r|ᵀ|K||Z| are 0
    noise = np.abs(k[:6]) <= 10 * np.finfo(float).eps * (abs(fe.stiffness) @ abs(rigid)).T @ abs(z)
    k[:6][noise], k[:, :6][noise.T] = 0.0, 0.0
    return att.name, int(att.node), k, 0.5 * (m + m.T), x_j


def _toml_table(name: str, fe: str, structure: Structure) -> str:
    damping = structure.components[name].damping
    text = f"[component.{name}]\nfe = {{ {fe} }}\nmodes = {{ set = \"given\" }}\n"
    if damping.structural:
        text += f"damping = {{ structural = {damping.structural!r} }}\n"
    return text


#: Why ``binary`` is refused for OP4: pyNastran 1.4.1 (the OP4 writer) has no working binary
#: form — its dense writer packs wrong records ("pack expected 4 items for packing (got 5)"),
#: or writes a file its own reader cannot read back, and its sparse writer is not
#: implemented. ASCII OP4 (the default) holds the same matrices to 17 significant digits.
BINARY_OP4 = ("binary OP4 cannot be written: pyNastran's binary OP4 writer is broken (its "
              "dense form packs wrong records or writes a file it cannot read back; its sparse "
              "form is not implemented); leave it out to write ASCII OP4, which Nastran reads "
              "as well")


def export_targets(out: str | Path, component: str, *, binary: bool = False,
                   cd_frame: np.ndarray | None = None, source: str | Path | None = None,
                   keep: Mapping[str, str | Path | None] | None = None) -> list[Path]:
    """The files ``export_component`` would write for ``out``, checked before any work.

    ``OUT.op4`` (any case) writes ``OUT.op4``, ``OUT.bdf`` and ``OUT_component.toml``
    beside them; a folder (one that exists, or a new name without an extension) writes
    ``NAME_K.mtx``, ``NAME_M.mtx``, ``NAME_nodes.csv`` and ``NAME_component.toml`` in it.
    Any other ``out`` (another extension, an existing file), a destination that cannot be
    written (a folder, under a file, in a read-only folder, the structure file ``source``, a
    file ``keep`` names: label → path, the files the structure reads,
    :func:`~cmsgen.model.inputs.input_files`),
    ``binary`` or ``cd_frame`` with Matrix Market, ``binary`` with OP4 (:data:`BINARY_OP4`),
    a ``binary`` that is not a bool, a ``cd_frame`` that is not a finite 3 × 3 proper rotation
    (T = diag(A, A, I) keeps K, M only then: :func:`~cmsgen.geometry.rotations.check_rotation`):
    :class:`InputError` keyed ``out``, ``binary`` or ``cd_frame``.

    Examples
    --------
    >>> import tempfile
    >>> d = Path(tempfile.mkdtemp())
    >>> [p.name for p in export_targets(d / "arm.op4", "arm")]
    ['arm.op4', 'arm.bdf', 'arm_component.toml']
    >>> [p.name for p in export_targets(d / "e3.op4", "arm")][-1]
    'e3_component.toml'
    >>> [p.relative_to(d).as_posix() for p in export_targets(d / "arm", "arm")][:2]
    ['arm/arm_K.mtx', 'arm/arm_M.mtx']
    >>> export_targets(d / "arm.mtx", "arm")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: out: .../arm.mtx: Matrix Market output is a folder ...
    """
    if str(out).strip() == "":
        raise InputError(f"{str(out)!r} is not a file or folder name", key="out")
    if not isinstance(binary, (bool, np.bool_)):
        raise InputError(f"binary must be true or false, got {binary!r}", key="binary")
    if cd_frame is not None:
        check_rotation(cd_frame, "cd_frame")
    out = path_argument(out, "out")
    check_name_lengths(out, existing_ancestor(out), "out", extra=0)   # before is_dir fails
    refuse_broken_links(out, "out", itself=out.suffix.lower() != ".op4")
    suffix = out.suffix.lower()
    if suffix == ".op4":
        if binary:
            raise InputError(BINARY_OP4, key="binary")
        files = [out, out.with_suffix(".bdf"), out.with_name(f"{out.stem}_component.toml")]
    elif out.is_dir() or (suffix == "" and not out.exists()):
        if binary:
            raise InputError(f"binary is an OP4 form: it has no effect on Matrix Market "
                             f"output ({out}, a folder); give OUT.op4, or leave it out",
                             key="binary")
        if cd_frame is not None:
            raise InputError("a CD frame is an OP4/BDF notion; Matrix Market rows are in the "
                             "component frame", key="cd_frame")
        files = [out / f"{component}_{s}" for s in ("K.mtx", "M.mtx", "nodes.csv",
                                                    "component.toml")]
    elif suffix == "":
        raise InputError(f"{out} is a file: Matrix Market output is a folder (NAME_K.mtx, "
                         "NAME_M.mtx, …); give a new or existing folder, or OUT.op4",
                         key="out")
    elif suffix == ".mtx":
        raise InputError(f"{out}: Matrix Market output is a folder of several files "
                         "(NAME_K.mtx, NAME_M.mtx, NAME_nodes.csv): give a folder name without "
                         "an extension, or OUT.op4 for Nastran OP4", key="out")
    else:
        raise InputError(f"{out}: unknown output form {suffix!r}: give OUT.op4 (Nastran OP4, "
                         "with OUT.bdf beside it) or a folder (a name without an extension) for "
                         "Matrix Market", key="out")
    keep = {**({} if source is None else {"the structure file": source}), **(keep or {})}
    for f in files:
        check_not_input(check_target(f, key="out"), keep, key="out")
    return files


def _op4_writes(out: Path, node: int, x: np.ndarray, k: np.ndarray, m: np.ndarray,
                cd_frame: np.ndarray | None) -> list[tuple[Path, Callable[[Path], None]]]:
    """(path, writer) of ``OUT.op4`` (KAA, MAA) and ``OUT.bdf`` (module docstring)."""
    from pyNastran.bdf.bdf import BDF

    from cmsgen.fe.io.nastran import write_op4_matrices

    q = k.shape[0] - 6
    spoints = node + 1 + np.arange(q)
    a = np.eye(3) if cd_frame is None else check_rotation(cd_frame, "cd_frame")
    t = sp.block_diag([a, a, sp.identity(q)]).toarray()        # K_cd = Tᵀ K T (bdf.py)
    mats = {"KAA": t.T @ k @ t, "MAA": t.T @ m @ t}

    def op4(tmp: Path) -> None:
        write_op4_matrices(tmp, mats)

    def bdf(tmp: Path) -> None:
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
        with contextlib.redirect_stdout(io.StringIO()):
            model.write_bdf(str(tmp), size=16, is_double=True, enddata=True)

    return [(out, op4), (out.with_suffix(".bdf"), bdf)]


def export_component(path: str | Path | Structure, component: str, out: str | Path, *,
                     cd_frame: np.ndarray | None = None, binary: bool = False,
                     workers: int | Runner | None = None, scheduler: str | None = None
                     ) -> ExportReport:
    """Write ``component``'s reduced K and M (module docstring); ``OUT.op4`` or a folder.

    ``cd_frame`` (3, 3): axes (columns, component frame) of the CD frame the boundary grid's
    DOFs are written in (OP4 only); ``binary``: refused (:data:`BINARY_OP4`, kept so the
    request is answered, not ignored).
    The reductions run on ``workers`` processes or the Dask ``scheduler``
    (:mod:`cmsgen.runtime.cluster`). Every destination is checked before any work
    (:func:`export_targets`) and the files are written all or none, each through a
    temporary renamed into place once all were written
    (:func:`cmsgen.tempfiles.atomic_write_all`).

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> f = Path(__file__).parents[3] / "models" / "platform_with_panels.toml"
    >>> rep = export_component(f, "panel", Path(tempfile.mkdtemp()) / "panel")
    >>> rep.boundary_node, rep.n_modal, sorted(p.name for p in rep.files)[:2]
    (1, 12, ['panel_K.mtx', 'panel_M.mtx'])
    """
    structure = _structure(path)
    source = structure.path if isinstance(path, Structure) else path
    targets = export_targets(out, component, binary=binary, cd_frame=cd_frame, source=source,
                             keep=input_files(structure))
    with open_runner(workers, scheduler) as run:
        inst, node, k, m, x = reduced_component(structure, component, run)
    table = targets[-1]
    if targets[0].suffix.lower() == ".op4":
        op4 = targets[0]
        writes = _op4_writes(op4, node, x, k, m, cd_frame)
        fe = f'format = "op4", file = "{op4.name}", bdf = "{targets[1].name}"'
    else:
        kf, mf, nf = targets[:3]
        writes = [(kf, lambda t: write_matrix_market(t, k)),
                  (mf, lambda t: write_matrix_market(t, m)),
                  (nf, lambda t: write_nodes(t, np.array([node]), x[None, :]))]
        fe = (f'stiffness = "{kf.name}", mass = "{mf.name}", '
              f'nodes = "{nf.name}", boundary = [{node}]')
    text = _toml_table(component, fe, structure)
    writes.append((table, lambda t: t.write_text(text, encoding="utf-8")))
    files = atomic_write_all(writes)
    return ExportReport(component, inst, node, k.shape[0] - 6, tuple(files))
