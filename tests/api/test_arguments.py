"""Arguments of the wrong type refused by every API function, keyed with its parameter."""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen import api
from cmsgen.api import arguments
from cmsgen.errors import InputError
from cmsgen.model.node_items import DofAddress, Load

from structures import two_beam_toml

IO = ["b1:5:uz"]


@pytest.fixture(scope="module")
def beams(tmp_path_factory):
    path = tmp_path_factory.mktemp("args") / "beams.toml"
    path.write_text(two_beam_toml(free_axes='["x"]'))
    return path


def _file(tmp, name="file"):
    (tmp / name).write_text("x")
    return tmp / name


# (id, call(path, tmp), key, fragment of the message)
REFUSED = [
    ("eig-count-bool", lambda p, t: api.eig(p, True), "n_modes", "whole number, got True"),
    ("eig-count-fraction", lambda p, t: api.eig(p, 3.5), "n_modes", "got 3.5"),
    ("eig-count-str", lambda p, t: api.eig(p, "3"), "n_modes", "got '3'"),
    ("eig-rigid-str", lambda p, t: api.eig(p, 3, rigid_hz="0.001"), "rigid_hz", "got '0.001'"),
    ("eig-rigid-none", lambda p, t: api.eig(p, 3, rigid_hz=None), "rigid_hz", "got None"),
    ("check-rigid-str", lambda p, t: api.check(p, rigid_hz="0.001"), "rigid_hz", "'0.001'"),
    ("eig-sets-list", lambda p, t: api.eig(p, 3, mode_sets=["a=free"]), "mode_sets",
     'give {COMPONENT: "SET[:NORMAL]"}'),
    ("eig-sets-str", lambda p, t: api.eig(p, 3, mode_sets="a=free"), "mode_sets", "'a=free'"),
    ("eig-sets-int", lambda p, t: api.eig(p, 3, mode_sets={"a": 4}), "mode_sets", "{'a': 4}"),
    ("eig-cache-int", lambda p, t: api.eig(p, 3, cache_dir=5), "cache_dir", "got 5"),
    ("eig-cache-empty", lambda p, t: api.eig(p, 3, cache_dir=""), "cache_dir",
     "'' is not a folder name"),
    ("eig-cache-file", lambda p, t: api.eig(p, 3, cache_dir=_file(t)), "cache_dir",
     "it is a file"),
    ("eig-path-none", lambda p, t: api.eig(None, 3), "path", "got None"),
    ("eig-path-int", lambda p, t: api.eig(5, 3), "path", "got 5"),
    ("eig-at-str", lambda p, t: api.eig(p, 3, at="b1:x=10"), "at",
     'give a list of items, not the string "b1:x=10"'),
    ("fe-eig-fraction", lambda p, t: api.fe_eig(p, 3.5), "n_modes", "got 3.5"),
    ("fe-eig-str", lambda p, t: api.fe_eig(p, "3"), "n_modes", "got '3'"),
    ("ss-damping-bool", lambda p, t: api.state_space(p, IO, IO, modal_damping=True),
     "modal_damping", "got True"),
    ("ss-damping-str", lambda p, t: api.state_space(p, IO, IO, modal_damping="0.01"),
     "modal_damping", "got '0.01'"),
    ("ss-truncate-str", lambda p, t: api.state_space(p, IO, IO, truncate="8"), "truncate",
     "got '8'"),
    ("ss-inputs-str", lambda p, t: api.state_space(p, "b1:5:uz", IO), "inputs",
     'not the string "b1:5:uz"'),
    ("ss-at-str", lambda p, t: api.state_space(p, IO, IO, at="b1:x=10"), "at", "string"),
    ("sweep-count-str", lambda p, t: api.sweep(p, "b1", "x", [0.0], "3"), "n_modes", "'3'"),
    ("sweep-angle-scalar", lambda p, t: api.sweep(p, "b1", "x", 30), "angles", "got int 30"),
    ("sweep-angle-dict", lambda p, t: api.sweep(p, "b1", "x", {"a": 1}), "angles", "dict"),
    ("sweep-angle-empty", lambda p, t: api.sweep(p, "b1", "x", []), "angles",
     "a non-empty list of angles"),
    ("sweep-angle-none", lambda p, t: api.sweep(p, "b1", "x", None), "angles",
     "a non-empty list of angles"),
    ("sweep-angle-bool", lambda p, t: api.sweep(p, "b1", "x", [True]), "angles", "non-empty"),
    ("modes-count-str", lambda p, t: api.component_modes(p, "b", "fixed", "3"), "n_modes",
     "'3'"),
    ("cost-count-fraction", lambda p, t: api.cost(p, n_modes=3.5), "n_modes", "got 3.5"),
    ("cost-count-bool", lambda p, t: api.cost(p, n_modes=True), "n_modes", "got True"),
    ("cost-count-str", lambda p, t: api.cost(p, n_modes="3"), "n_modes", "got '3'"),
    ("criterion-count-str", lambda p, t: api.criterion(p, "3"), "n_modes", "got '3'"),
    ("criterion-count-zero", lambda p, t: api.criterion(p, 0), "n_modes", "at least 1"),
    ("codegen-out-int", lambda p, t: api.codegen(p, 5), "out_dir", "folder name"),
    ("codegen-cflags-str", lambda p, t: api.codegen(p, t / "g", cflags="-O2 -fPIC"), "cflags",
     'not the string "-O2 -fPIC"'),
    ("fmu-start-list", lambda p, t: api.fmu(p, t / "a.fmu", start=[("a", 1)]), "start",
     "give {NAME: VALUE}"),
    ("frf-force-int", lambda p, t: api.frf(p, [5], IO, 1.0, 2.0, 2), "forces",
     "every item must be a str or Load, got 5"),
    ("frf-force-str", lambda p, t: api.frf(p, "b1:5:uz", IO, 1.0, 2.0, 2), "forces",
     'not the string "b1:5:uz"'),
    ("frf-response-str", lambda p, t: api.frf(p, IO, "b1:5:uz", 1.0, 2.0, 2), "responses",
     "string"),
    ("frf-load-dof", lambda p, t: api.frf(p, [Load(DofAddress("b1", 5, "uq"))], IO, 1.0, 2.0,
                                          2), "forces", "unknown DOF 'uq'"),
    ("frf-load-nan", lambda p, t: api.frf(p, [Load(DofAddress("b1", 5, "uz"), np.nan)], IO,
                                          1.0, 2.0, 2), "forces", "amplitude must be a finite"),
    ("frf-load-str", lambda p, t: api.frf(p, [Load(DofAddress("b1", 5, "uz"), "2")], IO, 1.0,
                                          2.0, 2), "forces", "got '2'"),
    ("frf-response-dof", lambda p, t: api.frf(p, IO, [DofAddress("b1", 5, "uq")], 1.0, 2.0,
                                              2), "responses", "unknown DOF 'uq'"),
    ("frf-load-no-dof", lambda p, t: api.frf(p, [Load(DofAddress("b1", 5))], IO, 1.0, 2.0, 2),
     "forces", "INSTANCE:NODE:DOF"),
]


@pytest.mark.parametrize("call, key, fragment", [c[1:] for c in REFUSED],
                         ids=[c[0] for c in REFUSED])
def test_wrong_argument_is_an_input_error_keyed_with_the_parameter(beams, tmp_path, call, key,
                                                                   fragment):
    with pytest.raises(InputError) as err:
        call(beams, tmp_path)
    assert err.value.key == key and fragment in err.value.message, str(err.value)


# (id, call(path), what the result shows): values of another type that mean the same
ACCEPTED = [
    ("eig-integral-float", lambda p: api.eig(p, 3.0).cms_hz.size, 3),
    ("eig-numpy-int", lambda p: api.eig(p, np.int64(3)).cms_hz.size, 3),
    ("fe-eig-integral-float", lambda p: api.fe_eig(p, 3.0).result.frequencies_hz.size, 3),
    ("ss-inputs-array", lambda p: api.state_space(p, np.array(IO), IO).system.ninputs, 1),
    ("ss-truncate-float", lambda p: api.state_space(p, IO, IO, truncate=4.0).system.nstates,
     8),
    ("sweep-angles-array", lambda p: api.sweep(p, "b1", "x", np.array([0.0, 10.0]),
                                               3.0).cms_hz.shape, (2, 3)),
    ("modes-integral-float", lambda p: api.component_modes(p, "b", "fixed", 2.0).sets[
        "fixed"].size, 2),
    ("frf-load-int-amplitude", lambda p: api.frf(p, [Load(DofAddress("b1", 5, "uz"), 2)], IO,
                                                 1.0, 2.0, 2).values.shape, (1, 2)),
    # 0-d arrays worked at 6a965a0 and were refused by the checker ("got array(5)")
    ("eig-0d-array", lambda p: api.eig(p, np.array(3)).cms_hz.size, 3),
    ("frf-0d-array-points", lambda p: api.frf(p, IO, IO, 1.0, 2.0, np.array(2),
                                              modal=np.array(4)).values.shape, (1, 2)),
    ("frf-integral-float-points", lambda p: api.frf(p, IO, IO, 1.0, 2.0, 2.0,
                                                    modal=4.0).values.shape, (1, 2)),
    ("frf-0d-array-amplitude", lambda p: api.frf(
        p, [Load(DofAddress("b1", 5, "uz"), np.array(2.0))], IO, 1.0, 2.0, 2).values.shape,
     (1, 2)),
    ("eig-0d-array-cutoff", lambda p: api.eig(p, 3, rigid_hz=np.array(1e-3)).cms_hz.size, 3),
]


@pytest.mark.parametrize("call, expected", [c[1:] for c in ACCEPTED],
                         ids=[c[0] for c in ACCEPTED])
def test_equivalent_argument_is_taken(beams, call, expected):
    assert call(beams) == expected


def test_empty_cache_dir_writes_nothing_in_the_current_folder(beams, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(InputError):
        api.eig(beams, 3, cache_dir="")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("value, expected", [
    (3, 3), (np.int32(2), 2), (4.0, 4),
], ids=["int", "numpy", "integral-float"])
def test_count_takes_whole_numbers(value, expected):
    assert arguments.count(value, "n") == expected


@pytest.mark.parametrize("value", [True, 2.5, "3", None, float("nan"), 0],
                         ids=["bool", "fraction", "str", "none", "nan", "below"])
def test_count_refuses(value):
    with pytest.raises(InputError) as err:
        arguments.count(value, "n")
    assert err.value.key == "n"
