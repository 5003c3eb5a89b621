"""Physical DOFs from the generalised coordinates: outputs, generalised forces, mode shapes.

DOF d of instance j (own frame) is ``u_d = Z_j[d] E_j q`` (see :mod:`cmsgen.synthesis.reduced`),
so the output row of an address is ``c_d = Z_j[d] E_j`` (1, n_q) and, by virtual work, a
harmonic nodal force ``f = a e^{iφ}`` on that DOF gives the generalised force

    Q = G f,   G = [c_d1ᵀ … c_dkᵀ]  (n_q, k)                       (V-73, V-74)

and the physical motion of a whole instance is ``u_j = Z_j (E_j q)`` (6n_j, k).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cmsgen.errors import InputError
from cmsgen.model.clamps import clamp_refusal
from cmsgen.model.node_items import DofAddress, Load
from cmsgen.model.structure import Structure
from cmsgen.synthesis.reduced import ReducedModel

__all__ = ["check_not_clamped", "dof_rows", "force_matrix", "physical_shapes"]


def _row_index(model: ReducedModel, address: DofAddress, where: str) -> int:
    block = model.blocks.get(address.instance)
    if block is None:
        raise InputError(f"{address}: unknown instance {address.instance!r}",
                         key=where or None)
    if not block.fe.has_node(address.node):
        raise InputError(f"{address}: node {address.node} is not a node of "
                         f"{address.instance!r}", key=where or None)
    if address.dof is None:
        raise InputError(f"{address}: a DOF (ux uy uz rx ry rz) is needed", key=where or None)
    from cmsgen.model.references import check_dof

    return check_dof(block.fe, address, where)


def dof_rows(model: ReducedModel, addresses: Sequence[DofAddress], where: str = ""
             ) -> np.ndarray:
    """Output matrix (k, n_q): row i gives DOF ``addresses[i]`` from q.

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure, parse_dof_address
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> rm = synthesise(s)
    >>> dof_rows(rm, [parse_dof_address("panel_left:25:uz")]).shape
    (1, 84)
    """
    rows = np.zeros((len(addresses), model.n_dof))
    for i, a in enumerate(addresses):
        d = _row_index(model, a, where)
        rows[i] = model.blocks[a.instance].rows(np.array([d]))[0] @ model.expansion[a.instance]
    return rows


def check_not_clamped(structure: Structure, address: DofAddress, where: str = "",
                      what: str = "force", *, driven: bool = False) -> None:
    """Refuse a force or input (``what = "force"``) or an output (``"output"``) at a clamped
    node of the root, or at the node of a child joined to one (its translations, and its
    rotations about locked axes): a force would act on the support, never on the structure,
    an output would be zero whatever the model. ``driven``: a driven axis holds its rotation
    as a locked one (:func:`~cmsgen.model.clamps.held_by_clamp`).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure, parse_dof_address
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "timoshenko_beam.toml")
    >>> check_not_clamped(s, parse_dof_address(f"{s.root}:{s.clamped[0]}:uz"), "forces")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: forces: beam:1:uz: node 1 is clamped (boundary.clamped): a force \
there acts on the support, not on the structure
    """
    refusal = clamp_refusal(structure, address, what, driven=driven)
    if refusal is not None:
        raise InputError(refusal, key=where or None)


def force_matrix(model: ReducedModel, loads: Sequence[Load], where: str = "") -> np.ndarray:
    """Generalised force (n_q,) complex of harmonic nodal loads ``a e^{iφ}`` (V-73, V-74).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure, parse_dof_address
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> rm = synthesise(s)
    >>> f = force_matrix(rm, [Load(parse_dof_address("panel_left:25:uz"), 2.0, 90.0)])
    >>> bool(np.allclose(f, 2j * dof_rows(rm, [parse_dof_address("panel_left:25:uz")])[0]))
    True
    """
    if not loads:
        return np.zeros(model.n_dof, dtype=complex)
    for ld in loads:
        check_not_clamped(model.structure, ld.dof, where)
    g = dof_rows(model, [ld.dof for ld in loads], where).T
    amp = np.array([ld.amplitude * np.exp(1j * np.deg2rad(ld.phase_deg)) for ld in loads])
    return g @ amp


def physical_shapes(model: ReducedModel, instance: str, q: np.ndarray) -> np.ndarray:
    """Nodal DOFs (6n_j, k) of ``instance`` in its own frame for coordinates q (n_q, k).

    Examples
    --------
    >>> from cmsgen.model.loader import load_structure
    >>> from cmsgen.synthesis.reduced import synthesise
    >>> from pathlib import Path
    >>> s = load_structure(Path(__file__).parents[3] / "models" / "platform_with_panels.toml")
    >>> rm = synthesise(s)
    >>> physical_shapes(rm, "panel_right", np.eye(rm.n_dof)[:, :3]).shape
    (150, 3)
    """
    if instance not in model.blocks:
        raise InputError(f"unknown instance {instance!r}")
    b = model.blocks[instance]
    return b.basis @ (model.expansion[instance] @ q)
