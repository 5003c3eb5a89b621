"""Reorientation sweeps and the local-deformation criterion (``sweep``, ``criterion``)."""

from __future__ import annotations

import dataclasses
import numbers
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cmsgen.api.arguments import count, names
from cmsgen.api.common import _mode_count, _round, _structure, _with_sets
from cmsgen.errors import InputError, ModelError
from cmsgen.fe.model import FEModel
from cmsgen.model.joints import AXES, Attachment
from cmsgen.model.structure import Structure
from cmsgen.modes import ModeSetCache
from cmsgen.runtime import threads
from cmsgen.runtime.cluster import REDUCTION_WORK, Runner, open_runner
from cmsgen.runtime.progress import stage
from cmsgen.spec import MAX_ANGLE_DEG, check_item_maximum
from cmsgen.synthesis.criterion import local_deformation
from cmsgen.synthesis.deformation import LocalDeformation
from cmsgen.synthesis.reduced import ReducedModel, reorient, synthesise
from cmsgen.synthesis.reorientation import dependent_mode_sets, resynthesise
from cmsgen.synthesis.solve import reduced_eigen

__all__ = ['ANGLE_BLOCK', 'SweepReport', 'criterion', 'parse_angles', 'sweep']

ANGLE_BLOCK = 8     # angles per task: a re-synthesis takes milliseconds, a task's round trip more


def parse_angles(text: str, where: str = "angles") -> np.ndarray:
    """``START:STOP:STEP`` in degrees, STOP included (``0:350:10`` → 36 angles): STEP must
    lead from START to STOP in a whole number of steps (``0:10:3`` is refused, not cut
    short at 9), and every angle lie within ±:data:`~cmsgen.spec.MAX_ANGLE_DEG`.

    Examples
    --------
    >>> parse_angles("0:350:10").size, parse_angles("0:90:45").tolist()
    (36, [0.0, 45.0, 90.0])
    >>> parse_angles("-90:90:90").tolist(), parse_angles("30:30:5").tolist()
    ([-90.0, 0.0, 90.0], [30.0])
    >>> parse_angles("0:10:3")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: angles: '0:10:3': STEP 3 does not land on STOP 10 (the angles \
would end at 9, and STOP is included); give a STEP that divides STOP - START
    """
    try:
        start, stop, step = (float(v) for v in text.split(":"))
    except ValueError:
        raise InputError(f"{text!r} is not of the form START:STOP:STEP", key=where) from None
    if not np.all(np.isfinite([start, stop, step])):
        raise InputError(f"{text!r}: START, STOP and STEP must be finite", key=where)
    for value in (start, stop):
        check_item_maximum(text, "angle", value, MAX_ANGLE_DEG, where, " deg")
    if step == 0 or (stop - start) * step < 0:
        raise InputError(f"{text!r}: STEP must be non-zero and lead from START to STOP",
                         key=where)
    steps = (stop - start) / step if stop != start else 0.0
    whole = round(steps)
    if whole + 1 > 100000:
        raise InputError(f"{text!r}: too many angles ({whole + 1})", key=where)
    if abs(steps - whole) > 1e-9 * max(1.0, abs(steps)):
        last = start + step * np.floor(steps)
        raise InputError(f"{text!r}: STEP {step:g} does not land on STOP {stop:g} (the angles "
                         f"would end at {last:g}, and STOP is included); give a STEP that "
                         "divides STOP - START", key=where)
    angles = start + step * np.arange(whole + 1)
    angles[-1] = stop                  # exactly, whatever the round-off of the steps
    return angles


@dataclass(frozen=True)
class SweepReport:
    """Frequencies of the synthesised model at every angle of a reorientation sweep."""

    attach: str
    axis: str
    angles: np.ndarray
    cms_hz: np.ndarray          # (n_angles, n_modes)
    timing_s: dict[str, float]
    #: Instances whose mode set was recomputed at some angle (it depends on the orientation).
    recomputed: tuple[str, ...] = ()

    def to_json(self) -> dict:
        """The contract's JSON object."""
        return {"attach": self.attach, "axis": self.axis, "angles": self.angles.tolist(),
                "cms_hz": self.cms_hz.tolist(), "timing_s": self.timing_s}


def sweep(path: str | Path | Structure, attach: str, axis: str, angles: Sequence[float] | str,
          n_modes: int | None = None, *, mode_sets: Mapping[str, str] | None = None,
          workers: int | Runner | None = None, scheduler: str | None = None) -> SweepReport:
    """Turn attachment ``attach`` about its own ``axis`` by each angle (degrees, from its
    nominal orientation) and re-synthesise (VI-2-5-4); the lowest ``n_modes`` at each angle
    (None: :data:`~cmsgen.api.common.DEFAULT_MODES`, or all the model has if fewer, with a
    warning). Each angle gives the frequencies of a fresh ``eig`` of the turned structure.
    ``angles`` is ``"START:STOP:STEP"`` (:func:`parse_angles`) or a non-empty list of numbers;
    ``mode_sets`` overrides component mode sets as :func:`~cmsgen.api.eig` does (``--set``).

    The mode sets of the nominal synthesis are reused, except those that depend on the
    attachment's orientation, which are recomputed at every angle where they change
    (:mod:`cmsgen.synthesis.reorientation`): the parent's ``fixed``, ``constraint`` or
    ``redundant`` set when the joint's locked rotations turn with the child (a joint with
    free axes, turned about an axis that moves them), and the ``loaded`` set of the parent
    and of every ancestor, whose appended mass turns (section II-5). Those are listed in
    :attr:`SweepReport.recomputed`; with none (every other case) an angle costs the
    synthesis and a low-order eigen-solve only, with some a reduction of each of them.

    The reductions and the angles (in blocks of ``ANGLE_BLOCK``) are tasks of ``workers``
    processes or the Dask ``scheduler`` (:mod:`cmsgen.runtime.cluster`); a block that
    recomputes mode sets builds the components it needs where it runs (here, once for all
    the blocks).

    Examples
    --------
    >>> rep = sweep(Path(__file__).parents[3] / "models" / "platform_with_panels.toml",
    ...             "panel_left", "x", "0:90:90", 8)
    >>> rep.cms_hz.shape, rep.recomputed
    ((2, 8), ())
    """
    ang = parse_angles(angles) if isinstance(angles, str) else _angle_list(angles)
    if not (np.all(np.isfinite(ang)) and np.abs(ang).max() <= MAX_ANGLE_DEG):
        raise InputError(f"every angle must be finite and within ±{MAX_ANGLE_DEG:g} deg",
                         key="angles")
    n_modes = None if n_modes is None else count(n_modes, "n_modes", None)
    if axis not in AXES:
        raise InputError(f"must be one of x, y, z, got {axis!r}", key="axis")
    t0 = time.perf_counter()
    structure = _with_sets(_structure(path), mode_sets)
    att = structure.attachment_for_option(attach, "attach")
    with open_runner(workers, scheduler) as run:
        with stage("component reductions and synthesis"):
            model = synthesise(structure, runner=run)
        n_modes = _mode_count(n_modes, model.n_dof)
        t1 = time.perf_counter()
        changed = [dependent_mode_sets(model, _turned(att, axis, a)) for a in ang]
        recomputed = tuple(i for i in structure.instances if any(i in c for c in changed))
        per_angle = model.n_dof + sum(REDUCTION_WORK * model.blocks[i].fe.n_dof
                                      for i in recomputed)
        blocks = [ang[i:i + ANGLE_BLOCK] for i in range(0, ang.size, ANGLE_BLOCK)]
        fes: dict[str, FEModel] = {}            # built here for the blocks run here
        done = run.map(_angles, blocks, shared=(model, att, axis, n_modes),
                       work=[b.size * per_angle for b in blocks],
                       label=f"sweep angles (x{ANGLE_BLOCK})",
                       local=lambda b: _angles(model, att, axis, n_modes, b, fes))
    rows = [r for block in done for r in block]
    t2 = time.perf_counter()
    timing = {"reduction": t1 - t0, "sweep": t2 - t1, "per_angle": (t2 - t1) / max(ang.size, 1),
              "total": t2 - t0}
    return SweepReport(attach, axis, ang, np.array(rows).reshape(ang.size, n_modes),
                       _round(timing), recomputed)


def _angle_list(angles: object) -> np.ndarray:
    """``angles`` (a list of numbers, or an array) as a float array; none, or not numbers,
    is an :class:`InputError` keyed ``angles``."""
    if isinstance(angles, np.ndarray):
        angles = angles.tolist() if angles.ndim == 1 else angles
    values = names(angles, "angles", numbers.Real) if angles is not None else None
    if not values or any(isinstance(v, bool) for v in values):
        raise InputError(f"give START:STOP:STEP or a non-empty list of angles in degrees, got "
                         f"{angles!r}", key="angles")
    return np.asarray(values, float)


def _turned(att: Attachment, axis: str, degrees: float) -> Attachment:
    """``att`` turned about its own ``axis`` by ``degrees`` from its nominal orientation."""
    return dataclasses.replace(att, orientation=att.orientation.then(axis, float(degrees)))


def _angles(model: ReducedModel, att: Attachment, axis: str, n_modes: int,
            angles: np.ndarray, fes: dict[str, FEModel] | None = None) -> list[np.ndarray]:
    """The first ``n_modes`` frequencies of ``model`` with ``att`` turned by each angle, the
    mode sets that depend on its orientation recomputed (components built into ``fes``)."""
    rows = []
    fes = {} if fes is None else fes
    cache = ModeSetCache()
    for a in angles:
        turned = _turned(att, axis, a)
        with threads.small_dense():          # re-synthesis and eigh of the low-order model
            changed = dependent_mode_sets(model, turned)
            moved = None if changed else reorient(model, turned)
        if moved is None:                    # reductions: every thread
            moved = resynthesise(model, turned, fes=fes, cache=cache, dependent=changed)
        with threads.small_dense():
            freq = reduced_eigen(moved).frequencies_hz[:n_modes]
        if freq.size < n_modes:
            raise ModelError(f"{att.name} turned by {float(a):g} deg about {axis}: the "
                             f"re-synthesised model has {freq.size} modes, fewer than the "
                             f"{n_modes} asked (a recomputed mode set lost dependent columns)")
        rows.append(freq)
    return rows


def criterion(path: str | Path | Structure, n_modes: int = 12, *,
              workers: int | Runner | None = None, scheduler: str | None = None
              ) -> list[LocalDeformation]:
    """Local-deformation criterion (section VII-3-4) for every inboard component, with the
    first ``n_modes`` flexible frequencies of the loaded component and of its appendages
    (fixed interface) compared mode by mode (Tables VII-19…24). The component eigenproblems
    run on ``workers`` processes or the Dask ``scheduler`` (:mod:`cmsgen.runtime.cluster`),
    with the same result.

    Examples
    --------
    >>> out = criterion(Path(__file__).parents[3] / "models" / "platform_with_panels.toml", 4)
    >>> [(c.instance, c.level, len(c.comparison())) for c in out]
    [('platform', 'high', 4)]
    """
    n_modes = count(n_modes, "n_modes")
    with open_runner(workers, scheduler) as run:
        return local_deformation(_structure(path), n_modes=n_modes, runner=run)
