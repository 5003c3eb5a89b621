"""``cmsgen.api.frf``'s arguments of the wrong type: an InputError keyed by the argument (they
raised a raw TypeError, and True was taken as 1); one point is one frequency."""

from __future__ import annotations

import numpy as np
import pytest

from cli.test_bad_input import BASE
from cmsgen.api.frf import frf
from cmsgen.errors import InputError


@pytest.fixture
def base(tmp_path):
    p = tmp_path / "s.toml"
    p.write_text(BASE)
    return p


@pytest.mark.parametrize(("changes", "key", "expect"), [
    ({"points": 2.5}, "points", "must be a whole number, got 2.5"),
    ({"points": True}, "points", "must be a whole number, got True"),
    ({"points": "3"}, "points", "must be a whole number, got '3'"),
    ({"modal": 2.5}, "modal", "must be a whole number, got 2.5"),
    ({"modal": True}, "modal", "must be a whole number, got True"),
    ({"fmin": "1"}, "fmin", "must be a finite number, got '1'"),
    ({"fmax": None}, "fmax", "must be a finite number, got None"),
    ({"fmin": False}, "fmin", "must be a finite number, got False"),
    # the API's own checks (api.arguments), as every other function's count and number
    ({"fmin": float("nan")}, "fmin", "must be a finite number, got nan"),
    ({"fmax": float("inf")}, "fmax", "must be a finite number, got inf"),
    ({"fmin": -1.0}, "fmin", "must be at least 0, got -1"),
    ({"points": 0}, "points", "must be at least 1, got 0"),
    ({"fmax": 0.5}, "fmax", r"must be a frequency above the lowest one \(1.0\), got 0.5"),
    ({"points": 1}, "fmax", r"one point is one frequency: it must equal the lowest one \(1.0\)"),
], ids=["points-float", "points-bool", "points-str", "modal-float", "modal-bool", "fmin-str",
        "fmax-none", "fmin-bool", "fmin-nan", "fmax-inf", "fmin-negative", "points-zero",
        "fmax-below-fmin", "one-point-two-frequencies"])
def test_bad_argument_is_an_input_error(base, changes, key, expect):
    args = {"fmin": 1.0, "fmax": 2.0, "points": 2, **changes}
    with pytest.raises(InputError, match=expect) as info:
        frf(base, ["arm1:3:uz"], ["arm1:3:uz"], **args)
    assert info.value.key == key


@pytest.mark.parametrize("points", [1, np.int64(1)], ids=["int", "numpy-int"])
def test_one_point_at_one_frequency(base, points):
    rep = frf(base, ["arm1:3:uz"], ["arm1:3:uz"], 1.5, 1.5, points, modal=np.int64(2))
    assert rep.freq_hz.tolist() == [1.5] and rep.modal == 2


@pytest.mark.parametrize("fmin", [np.array(1.0), np.float32(1.0), np.array(1), np.int64(1)],
                         ids=["0d-float-array", "numpy-float32", "0d-int-array", "numpy-int"])
def test_numpy_scalar_frequency_is_a_number(base, fmin):
    # np.array(1.0) was "fmin: must be a number, got array(1.)" (it worked before fc36098)
    rep = frf(base, ["arm1:3:uz"], ["arm1:3:uz"], fmin, 2.0, 2)
    assert rep.freq_hz.tolist() == [1.0, 2.0]


@pytest.mark.parametrize("fmin", [np.array(True), np.array([1.0]), np.bool_(True)],
                         ids=["0d-bool-array", "1d-array", "numpy-bool"])
def test_numpy_non_number_frequency_is_refused(base, fmin):
    with pytest.raises(InputError, match="must be a finite number") as info:
        frf(base, ["arm1:3:uz"], ["arm1:3:uz"], fmin, 2.0, 2)
    assert info.value.key == "fmin"
