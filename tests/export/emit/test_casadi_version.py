"""The installed CasADi is one the generated code is tested with; pyproject pins that range."""

from __future__ import annotations

import re
import tomllib
import warnings
from pathlib import Path

import casadi as ca
import pytest

from cmsgen.errors import FastPathWarning
from cmsgen.export.emit.casadi_version import TESTED, casadi_version, check_casadi_version

PYPROJECT = Path(__file__).parents[3] / "pyproject.toml"


def test_installed_casadi_is_in_the_tested_range():
    lo, hi = TESTED
    assert lo <= casadi_version() < hi, (
        f"CasADi {ca.__version__} is installed, but cmsgen's generated code is tested with "
        f">={lo[0]}.{lo[1]},<{hi[0]}.{hi[1]}: install a tested release or test this one "
        "and widen TESTED and pyproject.toml together")


def test_pyproject_pins_the_tested_range():
    deps = tomllib.loads(PYPROJECT.read_text())["project"]["dependencies"]
    spec = next(d for d in deps if d.startswith("casadi"))
    lo, hi = TESTED
    assert re.sub(r"\s", "", spec) == f"casadi>={lo[0]}.{lo[1]},<{hi[0]}.{hi[1]}"


@pytest.mark.parametrize("version,inside", [("3.8.0", True), ("3.8.2", True),
                                            ("3.7.9", False), ("3.9.0", False),
                                            ("4.0.0", False)],
                         ids=["3.8.0", "3.8.2", "3.7.9", "3.9.0", "4.0.0"])
def test_versions_outside_the_range_warn(version, inside):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert check_casadi_version(version) is inside
    assert [w.category for w in caught] == ([] if inside else [FastPathWarning])
