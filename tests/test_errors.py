"""Messages about a structure built in memory (no file) start with what is wrong, not
"None:" (:func:`cmsgen.errors.file_prefix`)."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

from cmsgen import api
from cmsgen.model.loader import parse_structure

BEAM = {"generator": "beam", "length": 2.0, "elements": 2, "material": {"E": 7e10, "rho": 1000.0},
        "section": {"type": "general", "A": 1e-3, "Iy": 1e-8, "Iz": 1e-8, "J": 2e-8}}


def _spare():
    parse_structure({"name": "b", "root": "a", "component": {"a": {"fe": BEAM},
                                                             "spare": {"fe": BEAM}}}, Path("."))


def _undamped():
    s = parse_structure({"name": "b", "root": "a", "component": {"a": {"fe": BEAM}}},
                        Path("."))
    f7 = api.eig(s, 8).cms_hz[6]
    api.frf(s, ["a:3:uz"], ["a:3:uz"], f7, f7 * 1.1, 2)


# (id, call, start of its warning)
CASES = [("unused-component", _spare, "component.spare: no instance uses it"),
         ("frf-undamped", _undamped, "1 frequency(ies) of the sweep")]


@pytest.mark.parametrize("call, start", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_warning_without_a_file_names_no_file(call, start):
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        call()
    texts = [str(w.message) for w in seen]
    assert any(t.startswith(start) for t in texts), texts
    assert not any(t.startswith("None") for t in texts), texts
