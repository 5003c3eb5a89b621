"""Component by component: each component's FE model is released once its instances are
reduced (memory follows the largest component), and the result is the all-at-once synthesis."""

from __future__ import annotations

import gc
import weakref

import numpy as np
import pytest

from cmsgen.assembly.placement import place_instances
from cmsgen.fe.nodes import NodeTable
from cmsgen.fe.rigid import rigid_body_mass
from cmsgen.model.components import build_components, instance_fe, instance_models
from cmsgen.synthesis import blocks as blocks_module
from cmsgen.synthesis import stream
from cmsgen.synthesis.blocks import instance_blocks
from cmsgen.synthesis.modesets import appended_mass, instance_mode_sets
from cmsgen.synthesis.reduced import _assemble, _layout, expansions, synthesise
from roundoff import EPS

from structures import ORDERS
from structures import tree as _tree


@pytest.mark.parametrize("order", list(ORDERS.values()), ids=list(ORDERS))
def test_fe_models_are_released_after_their_reductions(order, monkeypatch) -> None:
    """Weak references to every component's FE model and every instance model: when a
    component is built, all models but those of components with an instance still to reduce
    are gone, and none survives the synthesis (the model keeps node tables only)."""
    s = _tree(order)
    refs: dict[str, weakref.ref] = {}
    done: list[str] = []                        # instances reduced so far
    real_build, real_pair = stream.build_component, stream.instance_model_pair
    real_blocks = blocks_module.instance_blocks

    def leaked() -> set[str]:
        """Models alive other than those of components with an instance still to reduce (an
        instance without spiders or payloads has its component's model as its own)."""
        gc.collect()
        todo = [i for i in s.instances if i not in done]
        keep = {f"component {s.component_of(i).name}" for i in todo}
        kept = {id(refs[k]()) for k in keep if k in refs}
        return {k for k, r in refs.items() if r() is not None and id(r()) not in kept}

    def build(structure, name):
        assert leaked() == set()
        fe = real_build(structure, name)
        refs[f"component {name}"] = weakref.ref(fe)
        return fe

    def pair(structure, fes, inst):
        model, eigen = real_pair(structure, fes, inst)
        refs[f"instance {inst}"], refs[f"modes of {inst}"] = map(weakref.ref, (model, eigen))
        done.append(inst)                       # reduced before the next build
        return model, eigen

    def blocks(model, *args):
        assert model is refs[f"instance {done[-1]}"]()
        return real_blocks(model, *args)

    monkeypatch.setattr(stream, "build_component", build)
    monkeypatch.setattr(stream, "instance_model_pair", pair)
    monkeypatch.setattr(blocks_module, "instance_blocks", blocks)
    rm = synthesise(s)
    assert sorted(k for k in refs if k.startswith("component")) == [
        "component a", "component b", "component c", "component hub"]   # each built once
    assert done == list(reversed(s.instances))
    assert leaked() == set()                     # nothing left to reduce: nothing kept
    assert all(isinstance(b.fe, NodeTable) for b in rm.blocks.values())


def test_streamed_synthesis_is_the_all_at_once_one() -> None:
    """Oracle: every instance model held at once (the synthesis before it streamed), the mode
    sets of instance_mode_sets, the invariants and model D assembled from them. No loaded
    set here has a child (the only use of appended masses), so both do the same
    floating-point operations: equal bit for bit."""
    s = _tree(ORDERS["written"])
    fes = build_components(s)
    models, eigen = instance_models(s, fes)
    sets = instance_mode_sets(s, models, place_instances(s, fes), eigen_models=eigen)
    ref = {}
    for inst in s.instances:
        node = None if inst == s.root else s.attachment(inst).node
        ref[inst] = instance_blocks(models[inst], sets[inst], node,
                                    s.component_of(inst).damping)
    offsets, _ = _layout(s, ref)
    old = _assemble(s, ref, offsets, expansions(s, ref, offsets))
    for rm in (synthesise(s), synthesise(s, fes)):
        for name in ("mass", "stiffness", "structural"):
            np.testing.assert_array_equal(getattr(rm, name), getattr(old, name))
        assert rm.labels == old.labels


@pytest.mark.parametrize("x", [[0.0, 0.0, 0.0], [1.0, -2.0, 0.5], [30.0, 4.0, -7.0]],
                         ids=["origin", "near", "far"])
def test_appended_mass_from_origin_mass_is_formed_about_node(x) -> None:
    """Φ_r(x)ᵀ M Φ_r(x) = T(x)ᵀ M_0 T(x): the transported mass against the direct one, to the
    rounding of the direct product (entries ~ m |x|², relative ε)."""
    s = _tree(ORDERS["written"])
    fes = build_components(s)
    fe = instance_fe(s, fes, "c1")
    direct = rigid_body_mass(fe.mass, fe.coords, np.array(x))
    models = {i: instance_fe(s, fes, i) for i in s.instances}
    placements = place_instances(s, fes)
    rigid = {i: rigid_body_mass(m.mass, m.coords, np.zeros(3)) for i, m in models.items()}
    a = appended_mass(s, models, placements, "a1", "c1", rigid)
    b = appended_mass(s, models, placements, "a1", "c1")
    np.testing.assert_array_equal(a, b)              # same operations, either argument
    m0 = rigid["c1"]
    t = np.eye(6)
    t[0:3, 3:6] = [[0, -x[2], x[1]], [x[2], 0, -x[0]], [-x[1], x[0], 0]]
    scale = np.abs(direct).max()
    np.testing.assert_allclose(t.T @ m0 @ t, direct, rtol=0, atol=1e3 * EPS * scale)
