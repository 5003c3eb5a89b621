"""The FMU of a structure (:func:`cmsgen.api.fmu`): its component reductions on a cluster.

The FMU's archive and its FMI behaviour are tests/export/fmu/test_archive.py's; here no C is
compiled (``library_functions``, tests/api/conftest.py).
"""

from __future__ import annotations

import numpy as np
import pytest

from cmsgen.api.fmu import fmu
from cmsgen.errors import InputError
from cmsgen.model.loader import load_structure
from cmsgen.model.overrides import with_mode_sets
from roundoff import assert_same_wherever
from runners import Recording

from structures import MODELS

#: 6 rigid + 2 platform + 4 × 1 panel coordinates: CasADi graphs built in a fraction of a
#: second.
MODEST = {"platform": "fixed:2", "panel": "fixed:1"}


def test_fmu_on_two_workers_equals_serial(two_workers, library_functions, tmp_path):
    """The FMU's model functions with the reductions as tasks of the session's 2-process
    cluster: the same mass matrix M(q) as in this process (roundoff.WHEREVER_RTOL)."""
    s = with_mode_sets(load_structure(MODELS / "platform_with_panels.toml"), MODEST)
    run = Recording(two_workers)
    for workers in (run, 1):
        with pytest.raises(library_functions.stop):
            fmu(s, tmp_path / "p.fmu", inputs=["panel_left:25:uz"],
                outputs=["panel_left:25:uz"], workers=workers)
    assert "component reductions" in run.labels
    para, serial = library_functions.functions
    for q in (np.zeros(12), np.random.default_rng(1).uniform(-0.3, 0.3, 12)):
        assert_same_wherever(np.array(para["mass_matrix"](q)),
                             np.array(serial["mass_matrix"](q)))
    assert not (tmp_path / "p.fmu").exists()


@pytest.mark.parametrize(("kw", "key"), [({"workers": 0}, "workers"),
                                         ({"workers": 2, "scheduler": "tcp://127.0.0.1:1"},
                                          "workers")],
                         ids=["zero-workers", "workers-and-scheduler"])
def test_bad_cluster_arguments_name_the_parameter(library_functions, tmp_path, kw, key):
    with pytest.raises(InputError) as err:
        fmu(MODELS / "platform_with_panels.toml", tmp_path / "p.fmu", **kw)
    assert err.value.key == key and not library_functions.functions


@pytest.mark.parametrize(("kw", "key", "match"), [
    ({"start": {"platform:eta1": float("nan")}}, "start", "finite number, got nan"),
    ({"start": {"platform:eta1": float("inf")}}, "start", "finite number, got inf"),
    ({"start": {"platform:eta1": True}}, "start", "finite number, got True"),
    ({"nominal": {"platform:eta1": float("inf")}}, "nominal", "positive, finite"),
    ({"nominal": {"platform:eta1": -1.0}}, "nominal", "positive, finite"),
], ids=["start-nan", "start-inf", "start-bool", "nominal-inf", "nominal-negative"])
def test_bad_values_are_refused_before_the_library_is_built(library_functions, tmp_path, kw,
                                                            key, match):
    """Start values and nominals go into the FMU's C source: a value that is not a finite
    number is refused before the model is built (no C compilation error)."""
    with pytest.raises(InputError, match=match) as err:
        fmu(MODELS / "platform_with_panels.toml", tmp_path / "p.fmu", **kw)
    assert err.value.key == key and not library_functions.functions
    assert not (tmp_path / "p.fmu").exists()


def test_out_onto_the_structure_file_is_refused(library_functions, tmp_path):
    # the API's out (was: the structure file s.fmu replaced by the FMU, as cmsgen fmu -o
    # refuses already)
    s = tmp_path / "s.fmu"
    s.write_text((MODELS / "platform_with_panels.toml").read_text())
    with pytest.raises(InputError, match=r"s\.fmu is the structure file") as err:
        fmu(s, s)
    assert err.value.key == "out" and not library_functions.functions
