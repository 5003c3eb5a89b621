"""``--at`` parsing, ``eigen`` against model D, and ``cmsgen equations``."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cmsgen.cli.main import main
from cmsgen.errors import InputError
from cmsgen.model.joints import AxisKind
from cmsgen.model.loader import load_structure
from cmsgen.modes import ModeSetCache
from cmsgen.symbolic.linear import eigen, linear_model, parse_at
from cmsgen.synthesis import reduced_eigen, synthesise
from roundoff import assert_same_matrix, clean_rigid, eigenvalue_bounds, roundoff

from structures import MODELS, small_tree_toml

SMALL = small_tree_toml()


@pytest.fixture
def small(write_toml):
    return load_structure(write_toml(SMALL))


@pytest.mark.parametrize(("items", "fragment"), [
    (["b1=90"], "not of the form NAME:AXIS=DEG"),
    (["b1:x"], "not of the form NAME:AXIS=DEG"),
    (["b1:x=ninety"], "must be a number"),
    (["b1:x=inf"], "must be finite"),
    (["b1:w=10"], "AXIS must be one of x, y, z"),
    (["b1:x=10", "b1:x=20"], "given twice"),
    (["nope:x=10"], "no attachment named 'nope' (attachments: b1)"),
    (["a:x=10"], "is the root"),
    (["b1:y=10"], "axis y of 'b1' is locked, not free (free axes: x)"),
    (["b1:z=10"], "axis z of 'b1' is driven, not free"),
], ids=["no-colon", "no-angle", "nan-text", "infinite", "bad-axis", "twice", "unknown",
        "root", "locked", "driven"])
def test_bad_at_items_name_the_parameter(small, items, fragment) -> None:
    with pytest.raises(InputError) as err:
        parse_at(items, small)
    assert err.value.key == "at" and fragment in str(err.value)


def _frequency_bounds(s, rm, at, cache) -> np.ndarray:
    """Bounds on |Δf| (Hz) of the flexible modes 7-19 between model D and ``eigen`` III.

    The real check first: the linearised symbolic M, K at ``at`` equal model D's within
    their rounding bound (tests/roundoff.py). From that agreement, f = √λ/2π gives
    |Δf|/f = ½|Δλ|/λ with |Δλ| from the eigenvalue perturbation and Cholesky-solver bounds
    (cond(M) ≈ 8e11 here: ~2e-3 relative on the first flexible mode, ~6e-6 on the 20th)."""
    lin = linear_model(s, at=at, cache=cache)
    k_d, dk = clean_rigid(rm)
    dm = roundoff(rm, "mass")
    assert_same_matrix(lin.mass, rm.mass, dm)
    assert_same_matrix(lin.stiffness, k_d, dk)
    lam, bound = eigenvalue_bounds(k_d, rm.mass, dk, dm)
    return 0.5 * bound[7:20] / np.sqrt(lam[7:20]) / (2 * np.pi)     # ½ (|Δλ|/λ) · √λ/2π


def test_eigen_at_rest_and_turned_equal_model_d() -> None:
    s = load_structure(MODELS / "platform_with_panels.toml")
    a = s.attachment("panel_left")
    s = s.replace_attachment(dataclasses.replace(
        a, axes=(AxisKind.LOCKED, AxisKind.LOCKED, AxisKind.FREE)))
    cache = ModeSetCache()
    rm = synthesise(s, cache=cache)
    ref = reduced_eigen(rm).frequencies_hz
    f = eigen(s, "III", None, 20, cache=cache)
    assert f.shape == (20,) and np.all(np.diff(f) >= 0)
    assert np.count_nonzero(f < 1e-3) == np.count_nonzero(ref < 1e-3) == 7
    assert np.all(np.abs(f[7:] - ref[7:20]) <= _frequency_bounds(s, rm, None, cache))
    turned = s.replace_attachment(dataclasses.replace(
        s.attachment("panel_left"), orientation=a.orientation.then("z", 60.0)))
    rm_t = synthesise(turned, cache=cache)
    ref_t = reduced_eigen(rm_t).frequencies_hz
    at = ["panel_left:z=60"]
    f_t = eigen(s, "III", at, 20, cache=cache)
    assert np.all(np.abs(f_t[7:] - ref_t[7:20]) <= _frequency_bounds(s, rm_t, at, cache))
    assert np.max(np.abs(f_t[7:] - f[7:]) / f[7:]) > 1e-3


@pytest.mark.parametrize(("kw", "key"), [({"n_modes": 0}, "n_modes"),
                                         ({"n_modes": 999}, "n_modes"),
                                         ({"method": "IV"}, "method")],
                         ids=["zero-modes", "too-many-modes", "bad-method"])
def test_eigen_refuses_bad_options(small, kw, key) -> None:
    with pytest.raises(InputError) as err:
        eigen(small, **kw)
    assert err.value.key == key


def test_driven_axis_is_an_input_not_a_coordinate(small) -> None:
    lin = linear_model(small)
    assert lin.names == ("a:eta1", "a:eta2", "b1:rot_x", "b1:eta1")


def test_equations_latex_of_a_small_model(capsys, write_toml, tmp_path) -> None:
    path = write_toml(SMALL.replace('driven_axes = ["z"]', ""))
    out = tmp_path / "eq.tex"
    assert main(["equations", str(path), "--latex", "-o", str(out)]) == 0
    text = out.read_text()
    eqs = [line for line in text.splitlines() if line.startswith("  & ")]
    assert len(eqs) == 4 and all(rf"\ddot{{q}}_{{{k + 1}}}" in e for k, e in enumerate(eqs))
    for name in (r"b1:rot\_x", r"a:eta1", r"a:eta2", r"b1:eta1"):
        assert name in text
    # the stiffness of q_2 (a:eta2) is its modal stiffness, as in model D (same order)
    k = synthesise(load_structure(path)).stiffness
    k22 = f"{k[1, 1]:.3e}".split("e")          # a:eta1, a:eta2, b1:rot_x, b1:eta1
    assert f"{float(k22[0]):.4g} \\cdot 10^{{{int(k22[1])}}} q_{{2}} = 0" in text


def test_equations_refuses_big_models(capsys) -> None:
    path = str(MODELS / "imported_frame" / "imported_frame.toml")
    assert main(["equations", path, "--latex"]) == 2
    err = capsys.readouterr().err
    assert "18 generalised coordinates, more than 8" in err and "--max-coordinates" in err
