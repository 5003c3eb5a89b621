"""Matrix Market reading and writing (cmsgen.fe.io.matrix_market)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from cmsgen.errors import InputError
from cmsgen.fe.io.matrix_market import read_matrix_market, write_matrix_market
from profiles import examples

DENSE = np.array([[4.0, -1.0, 0.0], [-1.0, 4.0, 0.5], [0.0, 0.5, 2.0]])

SYM = "%%MatrixMarket matrix coordinate real symmetric\n"

GOOD = [
    ("coordinate real symmetric\n3 3 5\n1 1 4\n2 1 -1\n2 2 4\n3 2 0.5\n3 3 2\n", DENSE),
    ("coordinate real general\n3 3 7\n1 1 4\n2 1 -1\n1 2 -1\n2 2 4\n3 2 0.5\n2 3 .5\n3 3 2\n",
     DENSE),
    ("coordinate integer general\n2 2 2\n1 1 3\n2 2 5\n", np.diag([3.0, 5.0])),
    ("coordinate real general\n2 2 3\n1 1 1\n1 1 2\n2 2 1\n", np.diag([3.0, 1.0])),
    ("array real general\n2 2\n1\n2\n3\n4\n", np.array([[1.0, 3.0], [2.0, 4.0]])),
    ("array real symmetric\n2 2\n1\n2\n4\n", np.array([[1.0, 2.0], [2.0, 4.0]])),
    ("coordinate real skew-symmetric\n2 2 1\n2 1 3\n", np.array([[0.0, -3.0], [3.0, 0.0]])),
    ("array real skew-symmetric\n2 2\n3\n", np.array([[0.0, -3.0], [3.0, 0.0]])),
    ("coordinate real hermitian\n2 2 2\n1 1 1\n2 1 2\n", np.array([[1.0, 2.0], [2.0, 0.0]])),
    ("coordinate real symmetric\r\n%c\r\n2 2 2\r\n1 1 1\r\n\r\n% note\r\n2 1 2e0\r\n",
     np.array([[1.0, 2.0], [2.0, 0.0]])),
    ("coordinate real general\n2 2 1\n2 1 -1.5E-3\n", np.array([[0.0, 0.0], [-1.5e-3, 0.0]])),
    # the upper triangle only, as some writers store it: as unambiguous as the lower one
    ("coordinate real symmetric\n3 3 5\n1 1 4\n1 2 -1\n2 2 4\n2 3 0.5\n3 3 2\n", DENSE),
    # explicit zeros across the diagonal are no term of either triangle (summed twice, 0);
    # "1 3 0" in a lower-triangle file was refused as "entries in both triangles"
    ("coordinate real symmetric\n3 3 6\n1 1 4\n2 1 -1\n2 2 4\n3 2 0.5\n3 3 2\n1 3 0\n",
     DENSE),
    ("coordinate real symmetric\n3 3 6\n1 1 4\n1 2 -1\n3 1 0.0\n2 2 4\n2 3 0.5\n3 3 2\n",
     DENSE),
]


@pytest.mark.parametrize(("body", "expected"), GOOD,
                         ids=["symmetric", "general", "integer", "duplicates-summed", "array",
                              "array-symmetric", "skew-symmetric", "array-skew-symmetric",
                              "hermitian-real", "crlf-comments-blank-lines", "exponent",
                              "symmetric-upper-only", "lower-with-zero-above",
                              "upper-with-zero-below"])
def test_reads_storage_forms(tmp_path: Path, body: str, expected: np.ndarray) -> None:
    p = tmp_path / "a.mtx"
    p.write_text("%%MatrixMarket matrix " + body)
    a = read_matrix_market(p)
    assert sp.isspmatrix_csr(a)
    np.testing.assert_array_equal(a.toarray(), expected)


BAD = [
    ("%%MatrixMarket matrix coordinate real general\n2 2 1\n1 x 1\n", "line 3"),
    ("%%MatrixMarket matrix coordinate real general\n2 2 2\n1 1 1\n", "truncated"),
    ("%%MatrixMarket matrix coordinate real general\n2 2 1\n3 1 1\n", "out of bounds"),
    ("hello\n1 1 1\n", "not a Matrix Market file"),
    ("%%MatrixMarket matrix coordinate complex general\n1 1 1\n1 1 1 0\n", "'complex'"),
    ("%%MatrixMarket matrix coordinate pattern general\n1 1 1\n1 1\n", "'pattern'"),
    # malformed numbers that scipy.io.mmread read silently ("1.0e" as 1.0, "...080x")
    (SYM + "2 2 2\n1 1 1.0e\n2 2 2.0\n", "line 3: malformed number"),
    (SYM + "2 2 2\n1 1 1.0\n2 2 2.7165020163832080e\n", "line 4: malformed number"),
    (SYM + "2 2 2\n1 1 2.7165020163832080x\n2 2 1\n", "line 3: malformed number"),
    (SYM + "2 2 2\n1 1 1_0\n2 2 1\n", "line 3: malformed number"),
    (SYM + "2 2 2\n1 1 1.0D+03\n2 2 1\n", "line 3: malformed number"),
    (SYM + "2 2 2\n1 1 1.0\n2 2\n", "line 4: wrong number of fields"),
    (SYM + "2 2 2\n1 1 1.0 5.0\n2 2 1 5.0\n", "line 3: 4 fields, expected 3"),
    (SYM + "% c\n2 2 2\n% c\n\n1 1 1.0\n% c\n2 2 x\n", "line 8: malformed number"),
    (SYM + "2 2 2\n1 1 1.0\n% c\n\n2 2\n", "line 6: wrong number of fields"),
    (SYM + "2 2 1\n1 1 1.0\n2 2 1.0\n", "line 4: more entries than the 1"),
    (SYM + "2 2 2\n1 1 1.0\n", "truncated: 1 entries of the 2"),
    (SYM + "2 2 1\n1.5 1 1.0\n", "line 3: row or column index is not an integer"),
    (SYM + "2 2 1\n0 1 1.0\n", "line 3: row or column index out of bounds"),
    ("%%MatrixMarket matrix coordinate integer general\n2 2 1\n1 1 1.5\n",
     "line 3: not an integer in an 'integer' field"),
    ("%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n", "truncated: 3 entries of"),
    # symmetric storage holds only the lower triangle: both triangles would be summed
    (SYM + "2 2 3\n1 1 2.0\n2 1 -1.0\n1 2 -1.0\n",
     "line 5: entry (1, 2) above the diagonal in symmetric storage that also holds entries "
     "below it"),
    ("%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 1\n1 1 1.0\n",
     "line 3: entry (1, 1) on or above the diagonal in skew-symmetric storage"),
    ("%%MatrixMarket matrix coordinate real symmetric\n2 3 1\n1 1 1.0\n",
     "symmetry 'symmetric' not supported for a 2 × 3 matrix"),
]


@pytest.mark.parametrize(("text", "message"), BAD,
                         ids=["bad-index", "truncated", "out-of-bounds", "no-banner", "complex",
                              "pattern", "exponent-without-digits",
                              "exponent-without-digits-last", "trailing-letter", "underscore",
                              "fortran-d-exponent", "value-missing", "extra-field",
                              "line-counts-comments", "line-counts-comments-fields",
                              "too-many-entries", "too-few-entries", "fractional-index",
                              "zero-index", "integer-field-fraction", "array-truncated",
                              "symmetric-both-triangles", "skew-diagonal",
                              "symmetric-not-square"])
def test_malformed_files_raise_input_error(tmp_path: Path, text: str, message: str) -> None:
    p = tmp_path / "bad.mtx"
    p.write_text(text)
    with pytest.raises(InputError) as err:
        read_matrix_market(p, key="component.c.fe.stiffness")
    assert message in str(err.value)
    assert err.value.file == str(p) and err.value.key == "component.c.fe.stiffness"


def test_missing_file_and_directory(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="not found"):
        read_matrix_market(tmp_path / "nope.mtx")
    with pytest.raises(InputError, match="is a directory, not a file"):
        read_matrix_market(tmp_path)


#: A file ending in the middle of an exponent: scipy.io.mmread (fast_matrix_market) crashed
#: the interpreter on these (segmentation fault), so each is read in a child process.
CUT_EXPONENT = {"e": SYM + "6 6 3\n1 1 1.0\n2 2 2.0\n3 3 2.4e",
                "e-plus": SYM + "6 6 3\n1 1 1.0\n2 2 2.0\n3 3 2.4e+",
                "e-newline": SYM + "6 6 3\n1 1 1.0\n2 2 2.0\n3 3 2.4e\n",
                "array-e": "%%MatrixMarket matrix array real general\n1 1\n2.4e"}
CHILD = ("import sys\nfrom cmsgen.errors import InputError\n"
         "from cmsgen.fe.io.matrix_market import read_matrix_market\n"
         "try:\n    read_matrix_market(sys.argv[1])\n"
         "except InputError as exc:\n    print(exc)\n")


@pytest.mark.parametrize("name", list(CUT_EXPONENT), ids=list(CUT_EXPONENT))
def test_file_cut_in_an_exponent_is_refused_not_a_crash(tmp_path: Path, name: str) -> None:
    p = tmp_path / "k.mtx"
    p.write_text(CUT_EXPONENT[name])
    run = subprocess.run([sys.executable, "-c", CHILD, str(p)], capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, (run.returncode, run.stderr)
    assert "malformed number" in run.stdout and str(p) in run.stdout
    line = 3 if name == "array-e" else 5
    assert f"line {line}:" in run.stdout


@settings(max_examples=examples(20))
@given(st.integers(1, 30), st.floats(0.05, 0.6), st.integers(0, 2**31 - 1), st.booleans())
def test_write_read_roundtrip_is_exact(tmp_path_factory: pytest.TempPathFactory, n: int,
                                       density: float, seed: int, symmetric: bool) -> None:
    a = sp.random(n, n, density=density, random_state=seed, format="csr") * 1e7 / 3.0
    if symmetric:
        a = (a + a.T).tocsr()
    p = tmp_path_factory.mktemp("mm") / "a.mtx"
    write_matrix_market(p, a, symmetric=symmetric)
    assert (read_matrix_market(p) != a).nnz == 0
