"""Node CSV reading (cmsgen.fe.io.nodes)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from cmsgen.errors import InputError
from cmsgen.fe.io.nodes import read_nodes, write_nodes
from profiles import examples


def test_reads_comments_blanks_spaces_and_bom(tmp_path: Path) -> None:
    p = tmp_path / "n.csv"
    p.write_text("\ufeff Id , X, y ,z\n# comment\n\n 5 , 1.5, -2e-3 ,0\n-3,0,0,1e3\n",
                 encoding="utf-8")
    ids, xyz = read_nodes(p)
    assert ids.tolist() == [5, -3]
    assert ids.dtype == np.int64
    np.testing.assert_array_equal(xyz, [[1.5, -2e-3, 0.0], [0.0, 0.0, 1e3]])


@settings(max_examples=examples(25))
@given(st.sets(st.integers(-10**12, 10**12), min_size=1, max_size=40).flatmap(
    lambda s: st.tuples(st.just(sorted(s)), arrays(float, (len(s), 3), elements=st.floats(
        -1e6, 1e6, allow_nan=False, allow_subnormal=False)))))
def test_write_read_roundtrip_is_exact(tmp_path_factory: pytest.TempPathFactory,
                                       data: tuple[list[int], np.ndarray]) -> None:
    ids, xyz = data
    p = tmp_path_factory.mktemp("rt") / "n.csv"
    write_nodes(p, np.array(ids), xyz)
    got_ids, got_xyz = read_nodes(p)
    assert got_ids.tolist() == ids
    np.testing.assert_array_equal(got_xyz, xyz)


BAD = [
    ("id,x,y\n1,0,0\n", "line 1: the header must be 'id,x,y,z'"),
    ("node,x,y,z\n1,0,0,0\n", "the header must be"),
    ("", "empty node file"),
    ("id,x,y,z\n", "lists no node"),
    ("id,x,y,z\n1,0,0,0\n2,0,0\n", "line 3: expected 4 comma-separated values"),
    ("id,x,y,z\n1,0,0,0,9\n", "line 2: expected 4 comma-separated values id,x,y,z, got 5"),
    ("id,x,y,z\n1,0,0,0\n# c\n2,0,abc,0\n", "line 4: not a number in column y"),
    ("id,x,y,z\n1.5,0,0,0\n", "line 2: the node id must be an integer"),
    ("id,x,y,z\n1,0,0,0\n2,nan,0,0\n", "line 3: non-finite coordinate"),
    ("id,x,y,z\n1,0,0,inf\n", "line 2: non-finite coordinate"),
    ("id,x,y,z\n4,0,0,0\n7,1,0,0\n4,2,0,0\n", "duplicate node id 4 on lines 2 and 4"),
    ("id,x,y,z,cd\n1,0,0,0\n", "line 2: expected 5 comma-separated values (the header's"),
    ("id,x,q,z\n1,0,0,0\n", "no column 'y'"),
    ("id,x,y,z,X\n1,0,0,0,0\n", "column 'x' named 2 times"),
    ("id;x;y;z\n1;0;0;0\n", "no column 'id' (the columns must be separated by commas)"),
    ("x,id,y,z,cd\n0,1,abc,0,0\n", "line 2: not a number in column y"),
]


@pytest.mark.parametrize(("text", "message"), BAD,
                         ids=["short-header", "wrong-header", "empty", "no-rows", "3-values",
                              "5-values", "not-number", "float-id", "nan", "inf", "duplicate",
                              "extra-column-short-row", "no-y", "x-twice", "semicolons",
                              "reordered-not-number"])
def test_bad_files_name_file_key_and_line(tmp_path: Path, text: str, message: str) -> None:
    p = tmp_path / "n.csv"
    p.write_text(text)
    with pytest.raises(InputError) as err:
        read_nodes(p, key="component.c.fe.nodes")
    assert message in err.value.message
    assert err.value.file == str(p)
    assert err.value.key == "component.c.fe.nodes"


@pytest.mark.parametrize(("header", "row"), [
    ("id,x,y,z,cp,cd,label", "{i},{x},{y},{z},0,5,bracket {i}"),     # a table with more
    ("x,y,z,id", "{x},{y},{z},{i}"),                                  # another order
    (" Label , Z ,id,y, x ", "n{i},{z},{i},{y},{x}"),
], ids=["extra-columns", "reordered", "mixed-spaces-case"])
def test_columns_found_by_name(tmp_path: Path, header: str, row: str) -> None:
    """The id, x, y, z columns are read by their names, other columns ignored: a node table
    exported with more columns was refused ("the header must be 'id,x,y,z' (got 7 other
    column name(s))", which counted id, x, y and z among the others)."""
    ids, xyz = np.array([12, 3, 40]), np.array([[0.5, -1.0, 2.0], [1e-3, 0, 7], [3, 2, 1]])
    p = tmp_path / "n.csv"
    p.write_text(header + "\r\n" + "".join(row.format(i=i, x=x, y=y, z=z) + "\r\n"
                                           for i, (x, y, z) in zip(ids, xyz, strict=True)))
    got_ids, got_xyz = read_nodes(p)
    assert got_ids.tolist() == ids.tolist()
    np.testing.assert_array_equal(got_xyz, xyz)


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="not found"):
        read_nodes(tmp_path / "absent.csv", key="k")
