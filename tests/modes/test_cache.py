"""Identical-component reuse and the on-disk cache (round trip, corruption)."""

from __future__ import annotations

import json
import warnings

import numpy as np
import pytest

from cmsgen.errors import NumericalWarning
from cmsgen.fe.model import FEModel
from cmsgen.modes import Interface, ModeSetCache, compute_mode_set, mode_set_key

CL = (True, True, True)


def joints(frame=None):
    return [Interface(1, np.eye(3) if frame is None else frame, CL, inboard=True)]


def test_identical_components_reduced_once(make_ladder):
    fe = make_ladder(3)
    twin = FEModel(fe.stiffness.copy(), fe.mass.copy(), fe.node_ids, fe.coords,
                   source="other_file")
    cache = ModeSetCache()
    a = compute_mode_set(fe, joints(), [], "fixed", 4, cache=cache)
    b = compute_mode_set(twin, joints(), [], "fixed", 4, cache=cache)
    c = compute_mode_set(fe, joints(), [], "fixed", 3, cache=cache)       # other count
    d = compute_mode_set(fe, joints(), [], "free", 4, cache=cache)        # other set
    assert a is b and c is not a and d is not a
    assert (cache.reductions, cache.reused) == (3, 1)
    assert cache.summary() == "3 reduction(s) done, 1 reused"


@pytest.mark.parametrize("change", ["stiffness", "interface", "boundary", "imaginary"])
def test_key_depends_on_content(make_ladder, change):
    fe = make_ladder(3)
    base = mode_set_key(fe, joints(), [], "constraint", 2, None)
    if change == "stiffness":
        fe = fe.with_matrices(stiffness=fe.stiffness * 1.01)
        key = mode_set_key(fe, joints(), [], "constraint", 2, None)
    elif change == "interface":
        key = mode_set_key(fe, joints(np.eye(3)[[1, 2, 0]]), [], "constraint", 2, None)
    elif change == "boundary":
        key = mode_set_key(fe, joints(), [2], "constraint", 2, None)
    else:
        key = mode_set_key(fe, joints(), [], "constraint", 2, [4])
    assert key != base


def _same(a, b):
    assert a.kinds == b.kinds and a.set == b.set and a.n_rigid == b.n_rigid
    assert a.characterisation == b.characterisation
    np.testing.assert_array_equal(a.vectors, b.vectors)
    np.testing.assert_array_equal(a.frequencies_hz, b.frequencies_hz)
    np.testing.assert_array_equal(a.dof_sets.interface, b.dof_sets.interface)
    np.testing.assert_array_equal(a.dof_sets.transform.toarray(), b.dof_sets.transform.toarray())


def test_disk_round_trip_and_corruption(make_ladder, tmp_path):
    fe = make_ladder(3)
    first = ModeSetCache(tmp_path)
    a = compute_mode_set(fe, joints(), [], "constraint", 3, cache=first)
    assert (first.reductions, first.reused) == (1, 0)
    files = list(tmp_path.glob("*.npz"))
    assert len(files) == 1 and not list(tmp_path.glob("*.tmp"))

    second = ModeSetCache(tmp_path)                 # a second run: nothing reduced
    b = compute_mode_set(fe, joints(), [], "constraint", 3, cache=second)
    assert (second.reductions, second.reused, second.rebuilt) == (0, 1, 0)
    _same(a, b)

    files[0].write_bytes(files[0].read_bytes()[:100])   # truncated by a crash
    third = ModeSetCache(tmp_path)
    with pytest.warns(NumericalWarning, match="unusable .* rebuilt"):    # visible, not silent
        c = compute_mode_set(fe, joints(), [], "constraint", 3, cache=third)
    assert (third.reductions, third.reused, third.rebuilt) == (1, 0, 1)
    _same(a, c)

    fourth = ModeSetCache(tmp_path)                  # the rebuilt file is good again
    compute_mode_set(fe, joints(), [], "constraint", 3, cache=fourth)
    assert (fourth.reductions, fourth.reused) == (0, 1)


def test_shared_results_are_read_only(make_ladder):
    ms = compute_mode_set(make_ladder(3), joints(), [], "fixed", 2, cache=ModeSetCache())
    with pytest.raises(ValueError):
        ms.vectors[0, 0] = 1.0


def _tube(source: str = "component.boom.fe") -> FEModel:
    """A free 8-element tube (Iy = Iz): its bending modes come in pairs of one frequency."""
    from cmsgen.fe.generators import build_generated

    return build_generated({"generator": "beam", "length": 4.0, "elements": 8,
                            "material": {"E": 7e10, "rho": 2700.0},
                            "section": {"type": "circular_tube", "outer_diameter": 0.05,
                                        "thickness": 0.002}}, source)


# the two warnings a reduction gives about its basis (oracles: test_modeset's II-3(b), six
# constraint modes dependent on the rigid columns; test_normal's split bending pair)
WARNED = {
    "rank": (lambda lad: (lad(4), [Interface(1, np.eye(3), (False,) * 3, True),
                                   Interface(4, np.eye(3), CL, False)], "constraint", 3, ()),
             "6 mode(s) removed from the constraint set"),
    "split-root": (lambda lad: (_tube(), [], "free", 1, None),
                   "the 1 normal modes kept end inside a repeated root"),
}


def _run(fe, js, set_, normal, imaginary, cache):
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        ms = compute_mode_set(fe, js, [], set_, normal, imaginary=imaginary, cache=cache)
    return ms, [(w.category, str(w.message)) for w in seen]


@pytest.mark.parametrize("case", list(WARNED), ids=list(WARNED))
def test_a_cache_hit_gives_the_warnings_of_the_reduction(make_ladder, tmp_path, case):
    make, text = WARNED[case]
    fe, js, set_, normal, imaginary = make(make_ladder)
    _, miss = _run(fe, js, set_, normal, imaginary, ModeSetCache(tmp_path))
    assert [c for c, _ in miss] == [NumericalWarning] and text in miss[0][1]
    hit_cache = ModeSetCache(tmp_path)                  # a second run: read from disk
    ms, hit = _run(fe, js, set_, normal, imaginary, hit_cache)
    assert (hit_cache.reductions, hit_cache.reused) == (0, 1)
    assert hit == miss                                  # same category, same text
    assert ms.notes == (("cmsgen.errors.NumericalWarning", miss[0][1]),)
    _, again = _run(fe, js, set_, normal, imaginary, hit_cache)    # from memory: said once
    assert again == []


def test_a_cache_hit_names_the_model_it_is_for(tmp_path):
    """Equal content under another name (another file or component) shares the entry; its
    warnings name the model of this run."""
    _run(_tube("a.toml: component.boom.fe"), [], "free", 1, None, ModeSetCache(tmp_path))
    _, hit = _run(_tube("b.toml: component.mast.fe"), [], "free", 1, None,
                  ModeSetCache(tmp_path))
    assert len(hit) == 1 and hit[0][1].startswith("b.toml: component.mast.fe (beam generator)")
    assert "a.toml" not in hit[0][1]


def test_an_entry_without_notes_is_rebuilt_visibly(tmp_path):
    """An entry written before the warnings were kept cannot say them: rebuilt, with a note."""
    fe = _tube()
    _run(fe, [], "free", 1, None, ModeSetCache(tmp_path))
    (path,) = tmp_path.glob("*.npz")
    with np.load(path) as data:
        arrays = dict(data)
    meta = json.loads(str(arrays["meta"]))
    del meta["notes"], meta["source"]                   # as cmsgen-modes-4 wrote it
    arrays["meta"] = np.array(json.dumps(meta))
    with open(path, "wb") as f:
        np.savez(f, **arrays)
    cache = ModeSetCache(tmp_path)
    _, got = _run(fe, [], "free", 1, None, cache)
    assert (cache.reductions, cache.reused, cache.rebuilt) == (1, 0, 1)
    assert "written by an older cmsgen" in got[0][1] and "rebuilt" in got[0][1]
    assert "repeated root" in got[1][1]                 # then computed: said again
    _, hit = _run(fe, [], "free", 1, None, ModeSetCache(tmp_path))
    assert [m for _, m in hit] == [got[1][1]]
