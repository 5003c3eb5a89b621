"""What a clamp holds: a damper held by clamps at every end is refused (tests/cli rows); one
from a moving node to a clamped one is a damper to ground, kept."""

from __future__ import annotations

import numpy as np
import pytest

from cli.test_bad_input import BASE
from cmsgen.api.frf import frf

DAMPED = BASE.replace("normal = 6 }", "normal = 6 }\ndamping = { dampers = [{ ENDS, "
                      'dof = "uz", c = 50.0 }] }', 1)


@pytest.mark.parametrize("ends", ["node_a = 2, node_b = 1", "node_a = 1, node_b = 2"],
                         ids=["node_b-clamped", "node_a-clamped"])
def test_damper_from_a_moving_node_to_a_clamped_one_acts(tmp_path, ends):
    plain, damped = tmp_path / "plain.toml", tmp_path / "damped.toml"
    plain.write_text(BASE)
    damped.write_text(DAMPED.replace("ENDS", ends))
    args = (["hub:2:uz"], ["hub:2:uz"], 1.0, 2.0, 2)
    with_damper, without = frf(damped, *args).values, frf(plain, *args).values
    assert np.all(np.abs(without.imag) < 1e-30 * np.abs(without))          # undamped
    assert np.all(np.abs(with_damper.imag) > 1e-4 * np.abs(with_damper))   # damped
