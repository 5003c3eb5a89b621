"""The precision a text file's numbers were written with (:mod:`cmsgen.fe.io.digits`), and
the Matrix Market import that takes its K's precision from them."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.io as sio
import scipy.sparse as sp

from cmsgen.fe.io import load_imported, write_nodes
from cmsgen.fe.io.digits import digits_precision, mantissa_digits
from cmsgen.fe.io.matrix_market import matrix_market_precision

DOUBLE = 2.0 ** -53


@pytest.mark.parametrize("token, digits", [
    (b"2.10000000000000000e+08", 18), (b"-6.804E6", 4), (b"0.5", 1), (b"1.5D-3", 2),
    (b"0.0", 0), (b"120", 3), (b"+0.000123", 3), (b"1e5", 1),
], ids=["17-decimals", "upper-E", "leading-zero", "fortran-D", "zero", "integer",
        "small", "no-point"])
def test_mantissa_digits(token, digits):
    assert mantissa_digits(np.array([token])).tolist() == [digits]


# K = 2.1e8 I + 6.804e6 offdiag: round values; the file's text decides
_K = sp.csr_matrix(np.array([[2.1e8, -6.804e6], [-6.804e6, 2.1e8]]))


@pytest.mark.parametrize("precision, u", [(17, DOUBLE), (7, 5e-7), (6, 5e-6)],
                         ids=["17-digits", "7-digits", "6-digits"])
@pytest.mark.parametrize("fmt", ["coordinate", "array"])
def test_matrix_market_precision_is_the_text_s(tmp_path, precision, u, fmt):
    """``mmwrite(precision=p)`` writes p digits in every token, even for round values."""
    p = tmp_path / "K.mtx"
    sio.mmwrite(p, _K if fmt == "coordinate" else _K.toarray(), symmetry="symmetric",
                precision=precision)
    assert matrix_market_precision(p) == u


@pytest.mark.parametrize("values, u", [
    ("2.10000100000000000e+08 -6.80400000000000186e+06", DOUBLE),   # round, 17 digits
    ("2.1e8 -6.804e6", 5e-4),                  # 4 digits written at most
    ("1.00000001490116119e-01 2.5", 2.0 ** -24),   # float32 values, whatever the text
    # round values are float32 numbers too: no sign of single precision (was 2⁻²⁴, and a
    # spring of 112 N/m beside 2.1e8 was called rigid)
    ("2.10000000000000000e+08 -6.80400000000000000e+06", DOUBLE),
], ids=["round-17-digits", "4-digit-text", "float32-values", "round-float32-exact-17-digits"])
def test_an_imported_stiffness_has_the_precision_of_its_text(tmp_path, values, u):
    a, b = values.split()
    (tmp_path / "K.mtx").write_text("%%MatrixMarket matrix coordinate real symmetric\n"
                                    f"6 6 6\n1 1 {a}\n2 2 {a}\n3 3 {a}\n4 4 {a}\n5 5 {a}\n"
                                    f"6 1 {b}\n")
    sio.mmwrite(tmp_path / "M.mtx", sp.identity(6), symmetry="symmetric")
    write_nodes(tmp_path / "n.csv", np.array([1]), np.zeros((1, 3)))
    fe = load_imported({"stiffness": "K.mtx", "mass": "M.mtx", "nodes": "n.csv"},
                       tmp_path, "component.c.fe")
    assert fe.precision == u


@pytest.mark.parametrize("tokens, u", [
    # a %.6e file with one value retyped in full: still 7-digit text (the longest token made
    # it double precision, and its rigid-body modes were refused as negative eigenvalues)
    (["2.716502e+07", "-7.655232e+06", "2.610565e+04", "27165020.0", "1.234567e+00"], 5e-7),
    # repr() of values rounded to 7 digits: mostly 7 digits, round ones fewer, integers ".0"
    (["27165020.0", "7655232.0", "26105.65", "-1234.567", "0.1234567", "2.5"], 5e-7),
    (["2.1000000000000000e+08"] * 3 + ["6.8040000000000000e+06"], DOUBLE),
], ids=["one-long-token", "repr-of-7-digits", "17-digit-fixed"])
def test_written_precision_is_the_commonest_length(tmp_path, tokens, u):
    from cmsgen.fe.io.digits import written_precision

    p = tmp_path / "K.mtx"
    rows = "".join(f"{i + 1} {i + 1} {t}\n" for i, t in enumerate(tokens))
    p.write_text("%%MatrixMarket matrix coordinate real symmetric\n"
                 f"{len(tokens)} {len(tokens)} {len(tokens)}\n{rows}")
    assert written_precision(p, 2, 3) == u


@pytest.mark.parametrize("d, u", [(1, 0.5), (7, 5e-7), (16, 5e-16), (18, DOUBLE)],
                         ids=["1", "7", "16", "18"])
def test_digits_precision(d, u):
    assert digits_precision(d) == u
