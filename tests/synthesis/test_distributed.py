"""On Dask workers (:mod:`cmsgen.synthesis.distributed`): every component is built, reduced
and projected on a worker, this process holds no FE model, and the synthesis is the one of
a single process (the same functions on the same numbers)."""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen.errors import InputError
from cmsgen.model.loader import load_structure, parse_structure
from cmsgen.modes import ModeSetCache
from cmsgen.synthesis import distributed, stream
from cmsgen.synthesis.reduced import synthesise

from structures import MODELS, ORDERS, tree

#: Same functions on the same numbers; only BLAS threads may split a sum otherwise.
RTOL = 1e-12

CASES = {
    "platform_with_panels": lambda: load_structure(MODELS / "platform_with_panels.toml"),
    "platform_two_panels": lambda: load_structure(MODELS / "platform_two_panels.toml"),
    "beam-tree": lambda: tree(ORDERS["written"]),
    "beam-tree-b-apart": lambda: tree(ORDERS["b-apart"]),
}


def _forbid_fe_here(monkeypatch) -> None:
    """No FE model may be built, nor an instance model formed, in this process."""
    def refuse(*_args, **_kw):
        raise AssertionError("an FE model was built in the main process")

    for mod in (stream, distributed):
        monkeypatch.setattr(mod, "build_component", refuse)
        monkeypatch.setattr(mod, "instance_model_pair", refuse)


@pytest.mark.parametrize("make", list(CASES.values()), ids=list(CASES))
def test_on_two_workers_equals_one_process(make, two_workers, monkeypatch) -> None:
    """M, K, D and the labels of model D on two workers equal the one-process synthesis's
    (RTOL), and no FE model was built here."""
    s = make()
    serial = synthesise(s)
    _forbid_fe_here(monkeypatch)
    para = synthesise(s, runner=two_workers)
    assert para.labels == serial.labels
    for name in ("mass", "stiffness", "structural", "viscous"):
        a, b = getattr(para, name), getattr(serial, name)
        np.testing.assert_allclose(a, b, rtol=0, atol=RTOL * max(np.abs(b).max(), 1e-300))
    for inst in s.instances:
        np.testing.assert_allclose(para.blocks[inst].mode_set.vectors,
                                   serial.blocks[inst].mode_set.vectors, rtol=0,
                                   atol=RTOL * np.abs(serial.blocks[inst].mode_set.vectors).max())


def test_identical_instances_share_one_task_and_the_cache(two_workers, tmp_path) -> None:
    """Four identical panels: 2 reductions and 3 reused, as in one process; a second run on
    the same on-disk cache reduces nothing and gives the same model."""
    s = load_structure(MODELS / "platform_with_panels.toml")
    serial = ModeSetCache()
    synthesise(s, cache=serial)
    cache = ModeSetCache(tmp_path)
    first = synthesise(s, cache=cache, runner=two_workers)
    assert cache.summary() == serial.summary() == "2 reduction(s) done, 3 reused"
    again = ModeSetCache(tmp_path)
    second = synthesise(s, cache=again, runner=two_workers)
    assert again.reductions == 0 and again.reused == 5
    np.testing.assert_array_equal(second.stiffness, first.stiffness)
    assert first.blocks["panel_left"] is first.blocks["panel_right"]


def test_a_bad_node_found_on_a_worker_names_the_file_and_key(two_workers) -> None:
    """A joint at a node its component does not have: the worker's check reaches the caller
    as the one-process error (file, key, message)."""
    beam = {"generator": "beam", "length": 2.0, "elements": 2,
            "material": {"E": 7e10, "rho": 1000.0},
            "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}
    s = parse_structure({"name": "bad", "root": "hub",
                         "component": {"hub": {"fe": beam}, "arm": {"fe": beam}},
                         "attach": [{"name": "a1", "component": "arm", "parent": "hub",
                                     "parent_node": 3, "node": 9}]}, MODELS / "bad.toml")
    with pytest.raises(InputError) as here:
        synthesise(s)
    with pytest.raises(InputError) as there:
        synthesise(s, runner=two_workers)
    assert str(there.value) == str(here.value)
    assert "attach[0].node" in str(there.value) and "node 9" in str(there.value)


@pytest.mark.parametrize(("scale", "imported", "distributed_"), [
    (1, False, False),            # bundled sizes: far below the automatic threshold
    (10**4, False, True),         # the same components, counted 10,000 times larger
    (10**4, True, False),         # one component's size unknown (read from files)
], ids=["small", "large", "large-but-one-unknown"])
def test_automatic_runner_distributes_large_reductions_only(monkeypatch, scale, imported,
                                                            distributed_) -> None:
    """Without a worker count, the synthesis goes to workers when the distinct components'
    reductions, known before they are built (generator layouts), besides the largest
    reach AUTO_WORK on two cores; otherwise, or when a size is unknown, it stays here."""
    from cmsgen.runtime import threads
    from cmsgen.runtime.cluster import Runner
    from cmsgen.synthesis import reduced

    s = load_structure(MODELS / "platform_with_panels.toml")
    calls = []
    real = reduced.estimated_dofs

    def estimate(structure, name):
        n = real(structure, name)
        return None if imported and name == "panel" else n * scale

    monkeypatch.setattr(reduced, "estimated_dofs", estimate)
    monkeypatch.setattr(threads, "cores", lambda: 2)
    monkeypatch.setattr(reduced, "distributed_reductions",
                        lambda *a, **k: calls.append(a) or stream.instance_reductions(s))
    synthesise(s, runner=Runner())
    assert bool(calls) == distributed_
