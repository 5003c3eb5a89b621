"""The chapter VI cost model of a structure (:func:`cmsgen.api.cost`): where the measured
``eig`` reduces its components.

The predicted counts are tests/synthesis/test_cost.py's; measured times are never checked.
"""

from __future__ import annotations

import pytest

from cmsgen import api
from cmsgen.errors import InputError
from runners import Recording

from structures import MODELS

PLATFORM = MODELS / "platform_with_panels.toml"     # two distinct components, four panels


def test_measured_eig_reduces_on_the_given_workers(two_workers):
    """The report holds times only (no frequencies to compare with a serial run): the
    measured eig's reductions are tasks of the runner given."""
    run = Recording(two_workers)
    rep = api.cost(PLATFORM, n_modes=12, measure=True, workers=run)
    assert "component reductions" in run.labels
    assert set(rep.measured_s) == {"fe", "cms"}


def test_the_prediction_alone_reduces_nothing(two_workers):
    run = Recording(two_workers)
    rep = api.cost(PLATFORM, n_modes=12, workers=run)
    assert run.labels == [] and rep.measured_s is None


@pytest.mark.parametrize(("kw", "key"), [({"workers": 0}, "workers"),
                                         ({"workers": 2, "scheduler": "tcp://127.0.0.1:1"},
                                          "workers")],
                         ids=["zero-workers", "workers-and-scheduler"])
def test_bad_cluster_arguments_refused_even_unmeasured(kw, key):
    with pytest.raises(InputError) as err:
        api.cost(PLATFORM, n_modes=12, **kw)
    assert err.value.key == key
