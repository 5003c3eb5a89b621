"""docs/convergence.md is what docs/scripts/convergence.py gives: one cell recomputed.

The whole page takes ~12 s to regenerate; this checks two cells of the Timoshenko boom with
the script's own functions, so a change of the code that moves the numbers fails here. Not
the cell that had gone stale (N = 12, P = N + 2: 5.4e-08, then 7.9e-08): it sits at the
reference's round-off, 7.9e-08 on one BLAS thread and 8.8e-08 on two, so a test of it would
depend on the machine; N = 6 (6.7e-06) and 3N/2 at N = 12 (2.9e-06) are the method's own.
"""

from __future__ import annotations

import importlib.util
import re

import pytest

from structures import ROOT

SCRIPT = ROOT / "docs" / "scripts" / "convergence.py"
PAGE = ROOT / "docs" / "convergence.md"


def _script():
    spec = importlib.util.spec_from_file_location("convergence_script", SCRIPT)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _cell(theory: str, method: str, rule: str, n: int) -> str:
    """The boom table's cell (row ``rule``, column ``n``) of the page."""
    text = PAGE.read_text(encoding="utf-8")
    boom = text.split("## clamped 6 m boom alone", 1)[1].split("\n## ", 1)[0]
    table = boom.split(f"### {theory}, method {method}", 1)[1].split("\n### ", 1)[0]
    head = next(line for line in table.splitlines() if line.startswith("| P \\ N"))
    cols = [c.strip() for c in head.strip("|").split("|")][1:]
    row = next(line for line in table.splitlines() if line.startswith(f"| {rule} |"))
    return [c.strip() for c in row.strip("|").split("|")][1:][cols.index(str(n))]


@pytest.mark.parametrize(("theory", "rule", "n"), [("timoshenko", "N+2", 6),
                                                 ("timoshenko", "3N/2", 12)],
                         ids=["timoshenko-N6-N+2", "timoshenko-N12-3N/2"])
def test_boom_cell_is_the_scripts(tmp_path, theory, rule, n):
    conv = _script()
    rigid, k = conv.CASES["boom"][1], conv.K
    fe = conv.fe_eig(conv._file(tmp_path, "boom", "timoshenko", 2, 2, 320), rigid + k)
    ref = fe.result.frequencies_hz[rigid:rigid + k]
    err = conv._error(conv._file(tmp_path, "boom", theory, n, conv._points(rule, n)), "I",
                      ref, rigid)
    assert re.fullmatch(r"\d\.\de[-+]\d\d", _cell(theory, "I", rule, n))
    assert f"{err:.1e}" == _cell(theory, "I", rule, n)
