"""Counts of modes that cut a spectrum inside a repeated root (the rigid-body modes one root)."""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen.analysis.mode_cut import check_mode_cut, root_of
from cmsgen.errors import InputError

LAM = np.array([0.0, 0.0, 0.0, 4.0, 4.0 * (1 + 1e-9), 9.0, 16.0, 16.0, 16.0])


@pytest.mark.parametrize(("count", "expect"), [
    pytest.param(1, r"k: 1 modes end inside the 3 rigid-body modes.*keep 3 modes or more",
                 id="in-rigid"),
    pytest.param(2, r"inside the 3 rigid-body modes", id="in-rigid-2"),
    pytest.param(3, None, id="rigid-whole"),
    pytest.param(4, r"k: 4 modes end inside a repeated root \(modes 4 to 5, 0\.3183 Hz, "
                 r"agree to 1\.0e-09\).*keep 3 or 5 modes", id="in-pair"),
    pytest.param(5, None, id="pair-whole"),
    pytest.param(6, None, id="single"),
    pytest.param(7, r"modes 7 to 9.*keep 6 or 9 modes", id="in-triple"),
    pytest.param(9, None, id="all"),
])
def test_check_mode_cut(count, expect):
    if expect is None:
        check_mode_cut(LAM, count, "k")
        return
    with pytest.raises(InputError, match=expect):
        check_mode_cut(LAM, count, "k")


@pytest.mark.parametrize(("index", "root"), [(0, (0, 3)), (2, (0, 3)), (3, (3, 5)),
                                             (5, (5, 6)), (8, (6, 9))],
                         ids=["rigid-first", "rigid-last", "pair", "single", "triple"])
def test_root_of(index, root):
    assert root_of(LAM, index) == root
