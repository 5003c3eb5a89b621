"""Labelled Nastran matrices placed as a reduced component (cmsgen.fe.io.reduced)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cmsgen.errors import InputError
from cmsgen.fe.io import load_imported
from cmsgen.fe.io.nastran import write_op4_matrices

pytest.importorskip("pyNastran")
WHERE = "component.arm.fe"
#: Two modal coordinates, unit modal masses, ω² = 4 and 9.
K2, M2 = np.diag([4.0, 9.0]), np.eye(2)


def _op4(d: Path) -> dict:
    write_op4_matrices(d / "a.op4", {"KAA": K2, "MAA": M2})
    (d / "a.bdf").write_text("SPOINT,101,102\nQSET1,0,101,102\n")
    return {"format": "op4", "file": "a.op4", "bdf": "a.bdf"}


def _dmig(d: Path) -> dict:
    (d / "a.dmig").write_text("SPOINT,101,102\n" + "".join(
        f"DMIG,{n},0,6,2,0,,,2\nDMIG,{n},101,0,,101,0,{a[0, 0]}\n"
        f"DMIG,{n},102,0,,102,0,{a[1, 1]}\n" for n, a in (("KAAX", K2), ("MAAX", M2))))
    return {"format": "dmig", "file": "a.dmig"}


@pytest.mark.parametrize("write", [_op4, _dmig], ids=["op4-bdf-spoints", "dmig-spoints"])
def test_spoints_without_a_grid_are_refused(tmp_path: Path, write) -> None:
    """An a-set of SPOINTs only (no ASET, no GRID) has nothing to attach nor to move
    rigidly: it failed with "cannot build the FE model: coords: expected shape (1, 3), got
    (0, 3) (a length, material or section value out of range?)"; now the file and the
    fault."""
    spec = write(tmp_path)
    with pytest.raises(InputError) as err:
        load_imported(spec, tmp_path, WHERE)
    assert "2 SPOINT (modal) rows and no grid" in err.value.message
    assert err.value.key == f"{WHERE}.file"
