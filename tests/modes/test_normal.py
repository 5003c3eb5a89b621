"""Normal modes (:mod:`cmsgen.modes.normal`): a count that ends inside a repeated root is
told, on the dense and on the Lanczos path; a count that holds the whole root is not."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.sparse as sp

from cmsgen.errors import NumericalWarning
from cmsgen.fe.generators import build_generated
from cmsgen.modes.modeset import reduce_component
from cmsgen.modes.normal import DENSE_LIMIT, SPLIT_RTOL, normal_modes


def _beam(elements: int):
    """A free tube (Iy = Iz): its bending modes come in pairs of one frequency."""
    return build_generated({"generator": "beam", "length": 4.0, "elements": elements,
                            "material": {"E": 7e10, "rho": 2700.0},
                            "section": {"type": "circular_tube", "outer_diameter": 0.05,
                                        "thickness": 0.002}}, "component.boom.fe")


def _split_warnings(fn) -> list[str]:
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        fn()
    return [str(w.message) for w in seen if issubclass(w.category, NumericalWarning)
            and "repeated root" in str(w.message)]


@pytest.mark.parametrize(("elements", "normal", "split"), [
    (8, 1, True), (8, 2, False), (8, 3, True),           # 54 DOFs: dense
    (80, 1, True), (80, 2, False), (80, 3, True),        # 486 DOFs: shift-invert Lanczos
], ids=["dense-1", "dense-2", "dense-3", "lanczos-1", "lanczos-2", "lanczos-3"])
def test_a_split_bending_pair_is_told(elements, normal, split):
    """Oracle: the tube's bending pairs are equal to round-off (its section is round), so 1
    and 3 modes split a pair, 2 keeps the first pair whole."""
    fe = _beam(elements)
    assert (fe.n_dof > DENSE_LIMIT) == (elements == 80)
    got = _split_warnings(lambda: reduce_component(fe, [], [], "free", normal))
    assert bool(got) == split
    if split:
        assert got[0].startswith("component.boom.fe (beam generator): free set: the "
                                 f"{normal} normal modes kept end inside a repeated root")
        assert f"keep {normal - 1} normal modes" in got[0]


def test_a_close_but_distinct_pair_is_not_a_repeated_root():
    """Eigenvalues 4 and 4 (1 + 2 SPLIT_RTOL) are two roots: no warning; 4 and 4 (1 +
    SPLIT_RTOL / 2) are one."""
    for gap, split in ((2 * SPLIT_RTOL, False), (SPLIT_RTOL / 2, True)):
        k = sp.diags([1.0, 4.0, 4.0 * (1 + gap), 9.0])
        got = _split_warnings(lambda k=k: normal_modes(k, sp.identity(4), 2))
        assert bool(got) == split, gap


def test_the_kept_modes_do_not_change_for_the_extra_eigenvalue():
    """The one eigenvalue computed past the count is not kept: the same λ as asked for
    exactly that many, on the Lanczos path (oracle: the dense solve of the same pencil)."""
    fe = _beam(80)
    k, m = fe.stiffness, fe.mass
    lam, phi = normal_modes(k, m, 4, n_zero=6, shift=-1.0)      # two whole pairs
    dense = np.linalg.eigvalsh(np.linalg.solve(np.linalg.cholesky(m.toarray()),
                                               np.linalg.solve(np.linalg.cholesky(
                                                   m.toarray()), k.toarray()).T))
    assert lam.shape == (4,) and phi.shape == (fe.n_dof, 4)
    # both solves err by ~ε cond(M) ‖λ‖ (cond M of this mesh ~1e4): 1e-8 is far above
    np.testing.assert_allclose(lam, np.sort(dense)[6:10], rtol=1e-8)
