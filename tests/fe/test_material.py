"""Tests of cmsgen.fe.material."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from cmsgen.errors import InputError, ModelError
from cmsgen.fe.material import Material, material_from_spec

NAMED = {"al": {"E": 7.0e10, "rho": 2700.0, "nu": 0.33}, "bad": {"E": 7.0e10}}


@pytest.mark.parametrize(("material", "G"), [
    (Material(E=2.6e9, rho=1.0), 1.0e9),
    (Material(E=3.0e9, rho=1.0, nu=0.25), 1.2e9),
    (Material(E=1.0, rho=1.0, nu=0.0), 0.5),
    (Material(E=7e10, rho=1.0, G=2.0e10), 2.0e10),
], ids=["default-nu", "nu-0.25", "nu-0", "explicit-G"])
def test_shear_modulus(material: Material, G: float) -> None:
    assert material.shear_modulus == pytest.approx(G, rel=1e-14)


@given(E=st.floats(1e3, 1e12), nu=st.floats(-0.99, 0.499))
def test_shear_modulus_inverts_to_E(E: float, nu: float) -> None:
    assert 2.0 * Material(E=E, rho=1.0, nu=nu).shear_modulus * (1 + nu) == pytest.approx(E)


@pytest.mark.parametrize("kwargs", [
    {"E": 0.0, "rho": 1.0}, {"E": 1.0, "rho": -1.0}, {"E": 1.0, "rho": 1.0, "nu": 0.5},
    {"E": 1.0, "rho": 1.0, "nu": -1.0}, {"E": 1.0, "rho": 1.0, "G": 0.0},
    {"E": float("inf"), "rho": 1.0},
], ids=["E0", "rho-neg", "nu-half", "nu-minus-one", "G0", "E-inf"])
def test_material_rejects_invalid(kwargs: dict) -> None:
    with pytest.raises(ModelError):
        Material(**kwargs)


@pytest.mark.parametrize(("value", "expected"), [
    ({"E": 7e10, "rho": 2700}, Material(E=7e10, rho=2700.0)),
    ({"E": 7e10, "rho": 2700, "nu": 0.25, "G": 2.8e10}, Material(7e10, 2700.0, 0.25, 2.8e10)),
    ("al", Material(E=7.0e10, rho=2700.0, nu=0.33)),
], ids=["inline", "inline-all-keys", "named"])
def test_material_from_spec(value: object, expected: Material) -> None:
    assert material_from_spec(value, "fe.material", NAMED) == expected


@pytest.mark.parametrize(("value", "key"), [
    ("steel", "fe.material"),
    ({"E": 7e10, "rho": 2700, "Ee": 1}, "fe.material.Ee"),
    ({"E": -7e10, "rho": 2700}, "fe.material.E"),
    ({"E": 7e10, "rho": 0}, "fe.material.rho"),
    ({"E": 7e10}, "fe.material.rho"),
    ({"E": 7e10, "rho": 2700, "nu": 0.5}, "fe.material.nu"),
    ({"E": 7e10, "rho": 2700, "nu": -1.0}, "fe.material.nu"),
    ({"E": 7e10, "rho": 2700, "G": -1.0}, "fe.material.G"),
    ({"E": "big", "rho": 2700}, "fe.material.E"),
    (3.0, "fe.material"),
    ("bad", "material.bad.rho"),
], ids=["unknown-name", "unknown-key", "E-neg", "rho-zero", "rho-missing", "nu-half",
        "nu-minus-one", "G-neg", "E-string", "not-a-table", "named-table-fault"])
def test_material_from_spec_errors(value: object, key: str) -> None:
    with pytest.raises(InputError) as info:
        material_from_spec(value, "fe.material", NAMED)
    assert info.value.key == key


def test_unknown_name_lists_known_materials() -> None:
    with pytest.raises(InputError, match="al, bad"):
        material_from_spec("steel", "fe.material", NAMED)


@pytest.mark.parametrize(("value", "warned"), [
    ({"E": 7e10, "rho": 2700, "nu": 0.3, "G": 1e10},
     "G = 1e+10 Pa, E / (2 (1 + nu)) = 2.69231e+10"),
    ({"E": 7e10, "rho": 2700, "nu": 0.25, "G": 2.8e10 * (1 + 2e-3)}, "+0.200%"),
    ({"E": 7e10, "rho": 2700, "nu": 0.25, "G": 2.8e10 * (1 + 5e-7)}, None),
    # G written to 3 digits (E / 2.66 = 26.3158e9): consistent, it warned at 1e-6
    ({"E": 7e10, "rho": 2700, "nu": 0.33, "G": 26.3e9}, None),
    ({"E": 7e10, "rho": 2700, "G": 1e10}, None),
    ({"E": 7e10, "rho": 2700, "nu": 0.3}, None),
], ids=["G-wins-silently", "just-above-1e-3", "round-off", "three-digit-G", "no-nu", "no-G"])
def test_inconsistent_e_nu_g_warns(value: dict, warned: str | None) -> None:
    """E, nu and G all given and disagreeing: a warning naming both values (nu = 0.3 with
    G = 1e10 against E/2.6 = 2.69e10 took G silently: torsion 395.85 -> 241.25 Hz)."""
    import warnings

    from cmsgen.errors import InputWarning

    with warnings.catch_warnings(record=True) as got:
        warnings.simplefilter("always")
        material_from_spec(value, "fe.material")
    text = [str(w.message) for w in got if issubclass(w.category, InputWarning)]
    if warned is None:
        assert text == []
    else:
        assert len(text) == 1 and "fe.material: E, nu and G disagree" in text[0]
        assert warned in text[0]
