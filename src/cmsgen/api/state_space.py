"""The linear state-space model of a structure file: ``cmsgen ss`` (method III).

A structure file, its input and output items and the joint angles to linearise about give
A, B, C, D (:func:`cmsgen.export.statespace.structure_ss.linear_system`: the model, its inputs,
outputs, damping and the two forms are described there).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from cmsgen.api.arguments import count, names, number
from cmsgen.api.common import _structure, _with_sets
from cmsgen.model.structure import Structure
from cmsgen.runtime.cluster import Runner, open_runner

if TYPE_CHECKING:                   # python-control is loaded on the first call only
    import control

    from cmsgen.export.statespace.modal_ss import ModalSystem
    from cmsgen.modes import ModeSetCache
    from cmsgen.synthesis.reduced import ReducedModel

__all__ = ["SsReport", "state_space"]


@dataclass(frozen=True, eq=False)
class SsReport:
    """The exported model and what it was built from."""

    system: control.StateSpace
    model: ReducedModel
    at: dict[str, float]
    form: str = "physical"
    modal: ModalSystem | None = None
    truncate: int | None = None

    @property
    def form_label(self) -> str:
        """What the states are: ``"physical"`` (x = [q; q̇]), ``"modal"``, or ``"truncated"``
        (the physical form cut to its ``truncate`` lowest modes: x = [η; η̇], the mass-
        normalised modal coordinates ``mode:k``, no longer q)."""
        return "truncated" if self.form == "physical" and self.truncate is not None \
            else self.form

    def to_json(self, files: Sequence[str] = ()) -> dict:
        """The contract's JSON object (``form``: :attr:`form_label`); the modal form adds its
        rigid states and modes."""
        s = self.system
        out = {"states": s.nstates, "inputs": s.ninputs, "outputs": s.noutputs,
               "files": list(files), "form": self.form_label, "state_names": s.state_labels,
               "input_names": s.input_labels, "output_names": s.output_labels}
        if self.modal is not None:
            out["rigid_states"] = list(self.modal.basis.rigid_names)
            out["modes"] = self.modal.modes_json()
            out["damping_coupled"] = self.modal.coupled
        return out


def state_space(path: str | Path | Structure, inputs: Sequence[str], outputs: Sequence[str],
                *, at: Sequence[str] = (), modal_damping: float | None = None,
                structural: bool = True, truncate: int | None = None,
                form: str = "physical", cache: ModeSetCache | None = None,
                mode_sets: Mapping[str, str] | None = None,
                workers: int | Runner | None = None, scheduler: str | None = None) -> SsReport:
    """A, B, C, D of the linear model of a structure (module docstring) as a StateSpace.

    ``at`` holds ``"NAME:AXIS=DEG"`` items (:func:`cmsgen.symbolic.linear.parse_at`); an
    :class:`~cmsgen.errors.InputError` names the parameter at fault as its key
    (``inputs``, ``outputs``, ``at``, ``form``; ``inputs``, ``outputs`` and ``at`` are lists,
    a plain string is refused). ``mode_sets`` overrides component mode sets as
    :func:`~cmsgen.api.eig` does (``--set``). The component reductions run on ``workers``
    processes or the Dask ``scheduler`` (:mod:`cmsgen.runtime.cluster`).

    Examples
    --------
    >>> import numpy as np
    >>> panels = Path(__file__).parents[3] / "models" / "platform_with_panels.toml"
    >>> rep = state_space(panels, ["panel_left:25:uz"], ["panel_left:25:uz:acceleration"])
    >>> rep.system.A.shape == (2 * rep.model.n_dof,) * 2, rep.system.input_labels
    (True, ['panel_left:25:uz'])

    The modal form: a torque leaves the translations exactly alone, the rigid poles are
    exactly 0.

    >>> rep = state_space(panels, ["platform:1:rx"], ["platform:1:rx"], form="modal")
    >>> rep.system.state_labels[:2], rep.system.state_labels[12:14]
    (['rigid:tx', 'rigid:tx_dot'], ['mode:7', 'mode:7_dot'])
    >>> rep.system.B[:6, 0].tolist()
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    >>> bool(np.all(rep.system.A[:12, :12] == np.kron(np.eye(6), [[0, 1], [0, 0]])))
    True
    >>> state_space(panels, ["panel_left:25:uz"], [])
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: outputs: at least one output is needed
    """
    inputs, outputs = names(inputs, "inputs"), names(outputs, "outputs")
    at = names(at, "at")
    if modal_damping is not None:
        modal_damping = number(modal_damping, "modal_damping")
    truncate = None if truncate is None else count(truncate, "truncate", None)

    from cmsgen.export.statespace.structure_ss import linear_system
    from cmsgen.symbolic.linear import parse_at

    structure = _with_sets(_structure(path), mode_sets)
    angles = parse_at(list(at), structure)
    with open_runner(workers, scheduler) as run:
        sys, model, modal = linear_system(
            structure, list(inputs), list(outputs), angles, modal_damping=modal_damping,
            structural=structural, truncate=truncate, form=form, cache=cache, runner=run)
    return SsReport(sys, model, angles, form, modal, truncate)
