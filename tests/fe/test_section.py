"""Tests of cmsgen.fe.section against closed-form section properties."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cmsgen.errors import InputError, ModelError
from cmsgen.fe.section import Section, circular_tube, rectangular_tube, section_from_spec


@pytest.mark.parametrize(("D", "t"), [(0.02, 0.01), (0.05, 0.002), (1.0, 0.3)],
                         ids=["solid", "thin", "thick"])
def test_circular_tube_closed_form(D: float, t: float) -> None:
    d = D - 2 * t
    s = circular_tube(D, t)
    assert s.A == pytest.approx(math.pi / 4 * (D**2 - d**2), rel=1e-13)
    assert s.Iy == pytest.approx(math.pi / 64 * (D**4 - d**4), rel=1e-13)
    assert s.Iz == s.Iy
    assert s.J == pytest.approx(math.pi / 32 * (D**4 - d**4), rel=1e-13)
    assert s.Ip == pytest.approx(s.J, rel=1e-14)      # J = Ip for a circular section


@pytest.mark.parametrize(("t_over_r", "nu", "k"), [
    (1.0, 0.3, 6 * 1.3 / (7 + 6 * 0.3)),               # solid: 6(1+nu)/(7+6nu)
    (1.0, 0.0, 6 / 7),
    (1e-6, 0.3, 2 * 1.3 / (4 + 3 * 0.3)),              # thin tube: 2(1+nu)/(4+3nu)
], ids=["solid-nu0.3", "solid-nu0", "thin-wall-limit"])
def test_circular_tube_cowper_shear_coefficient(t_over_r: float, nu: float, k: float) -> None:
    s = circular_tube(2.0, t_over_r, nu=nu)
    assert s.ky == pytest.approx(k, rel=1e-5)
    assert s.kz == s.ky


@pytest.mark.parametrize(("b", "h", "t"), [(0.04, 0.02, 0.002), (0.1, 0.1, 0.01)],
                         ids=["rect", "square"])
def test_rectangular_tube_inertia_is_difference_of_rectangles(b: float, h: float,
                                                              t: float) -> None:
    s = rectangular_tube(b, h, t)
    bi, hi = b - 2 * t, h - 2 * t
    assert s.A == pytest.approx(2 * t * (b + h) - 4 * t * t, rel=1e-13)
    # parallel-axis sum over the four walls (independent of the difference formula)
    flange_iy = 2 * (b * t**3 / 12 + b * t * ((h - t) / 2) ** 2)
    web_iy = 2 * t * hi**3 / 12
    assert s.Iy == pytest.approx(flange_iy + web_iy, rel=1e-12)
    web_iz = 2 * (h * t**3 / 12 + h * t * ((b - t) / 2) ** 2)
    flange_iz = 2 * t * bi**3 / 12
    assert s.Iz == pytest.approx(web_iz + flange_iz, rel=1e-12)
    # Bredt: 4 Am^2 / (perimeter / t)
    am, perimeter = (b - t) * (h - t), 2 * ((b - t) + (h - t))
    assert s.J == pytest.approx(4 * am**2 * t / perimeter, rel=1e-12)


@pytest.mark.parametrize(("ratio", "beta"), [(1.0, 0.1406), (2.0, 0.229), (10.0, 0.312)],
                         ids=["square", "ratio2", "ratio10"])
def test_solid_rectangle_torsion_constant_matches_timoshenko_table(ratio: float,
                                                                   beta: float) -> None:
    # Timoshenko & Goodier table: J = beta a b^3 (a >= b)
    s = rectangular_tube(ratio, 1.0, 10.0)
    assert s.J == pytest.approx(beta * ratio, rel=3e-3)
    assert (s.ky, s.kz) == (5 / 6, 5 / 6)


@given(b=st.floats(0.01, 1.0), h=st.floats(0.01, 1.0), f=st.floats(0.01, 0.49))
def test_rectangular_tube_swaps_axes(b: float, h: float, f: float) -> None:
    t = f * min(b, h)
    s, r = rectangular_tube(b, h, t), rectangular_tube(h, b, t)
    assert (s.Iy, s.Iz, s.ky, s.kz) == pytest.approx((r.Iz, r.Iy, r.kz, r.ky), rel=1e-12)
    assert 0 < s.ky < 1 and 0 < s.kz < 1


@pytest.mark.parametrize(("value", "expected"), [
    ({"type": "general", "A": 1.0, "Iy": 2.0, "Iz": 3.0, "J": 4.0},
     Section(1.0, 2.0, 3.0, 4.0)),
    ({"type": "general", "A": 1.0, "Iy": 2.0, "Iz": 3.0, "J": 4.0, "ky": 0.5, "kz": 0.6},
     Section(1.0, 2.0, 3.0, 4.0, 0.5, 0.6)),
    ({"type": "circular_tube", "outer_diameter": 0.05, "thickness": 0.002},
     circular_tube(0.05, 0.002)),
    ({"type": "rectangular_tube", "width": 0.04, "height": 0.02, "thickness": 0.002},
     rectangular_tube(0.04, 0.02, 0.002)),
    ("boom", circular_tube(0.1, 0.05)),
], ids=["general", "general-k", "circular", "rectangular", "named"])
def test_section_from_spec(value: object, expected: Section) -> None:
    sections = {"boom": {"type": "circular_tube", "outer_diameter": 0.1, "thickness": 0.05}}
    assert section_from_spec(value, "fe.section", sections) == expected


@pytest.mark.parametrize(("value", "key"), [
    ("mast", "fe.section"),
    ({"type": "tube", "outer_diameter": 1.0, "thickness": 0.1}, "fe.section.type"),
    ({"outer_diameter": 1.0, "thickness": 0.1}, "fe.section.type"),
    ({"type": "circular_tube", "outer_diameter": 1.0}, "fe.section.thickness"),
    ({"type": "circular_tube", "outer_diameter": 1.0, "thickness": 0.6},
     "fe.section.thickness"),
    ({"type": "circular_tube", "outer_diameter": 1.0, "thickness": 0.1, "width": 1},
     "fe.section.width"),
    ({"type": "general", "A": 1.0, "Iy": -2.0, "Iz": 3.0, "J": 4.0}, "fe.section.Iy"),
    ({"type": "general", "A": 1.0, "Iy": 2.0, "Iz": 3.0, "J": 4.0, "ky": 0}, "fe.section.ky"),
    ({"type": "rectangular_tube", "width": 0.04, "height": 0.0, "thickness": 0.002},
     "fe.section.height"),
    (["A"], "fe.section"),
], ids=["unknown-name", "unknown-type", "no-type", "missing", "too-thick", "foreign-key",
        "negative", "k-zero", "zero-height", "not-a-table"])
def test_section_from_spec_errors(value: object, key: str) -> None:
    with pytest.raises(InputError) as info:
        section_from_spec(value, "fe.section", {})
    assert info.value.key == key


@pytest.mark.parametrize("make", [
    lambda: Section(0.0, 1.0, 1.0, 1.0), lambda: Section(1.0, 1.0, 1.0, 1.0, ky=0.0),
    lambda: circular_tube(0.1, 0.06), lambda: circular_tube(-0.1, 0.01),
    lambda: rectangular_tube(0.1, 0.1, 0.0),
], ids=["A0", "ky0", "t-gt-r", "D-neg", "t0"])
def test_invalid_sections_raise(make) -> None:
    with pytest.raises(ModelError):
        make()
