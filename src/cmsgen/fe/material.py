"""Isotropic linear-elastic materials of built-in beam elements.

A material is Young's modulus ``E`` (Pa), density ``rho`` (kg/m³), Poisson's ratio ``nu`` and
the shear modulus ``G = E / (2 (1 + nu))`` unless given explicitly (Pa).

In a structure file a material is an inline table or the name of a top-level table::

    [material.aluminium]
    E = 7.0e10
    rho = 2700.0
    nu = 0.33          # optional, default 0.3
    # G = 2.6e10       # optional, default E / (2 (1 + nu))

    [component.boom]
    fe = { generator = "beam", material = "aluminium", ... }
    # or: material = { E = 7.0e10, rho = 2700.0 }
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from cmsgen.errors import InputError, InputWarning, ModelError
from cmsgen.spec import check_keys, get_float, join, named_table

__all__ = ["G_RTOL", "MATERIAL_KEYS", "Material", "material_from_spec"]

#: E, ν and G all given disagree when G is off E / (2 (1 + ν)) by more than this: values
#: written to 3 or 4 digits (E = 70e9, ν = 0.33, G = 26.3e9: 6e-4) are consistent.
G_RTOL = 1e-3

#: Largest accepted moduli (Pa) and density (kg/m³): far above any real material.
PLAUSIBLE_MAX: dict[str, float] = {"E": 1e13, "G": 1e13, "rho": 1e6}
PLAUSIBLE_WHY: dict[str, str] = {"E": "Pa; diamond is 1.2e12", "G": "Pa; diamond is 5e11",
                                 "rho": "kg/m³; osmium is 2.26e4"}
#: Smallest accepted moduli (Pa) and density (kg/m³): below them K or M leaves floating point
#: (the Jacobi scaling 1/√M_ii and the quotients K/M overflow, the solvers' pivots underflow).
PLAUSIBLE_MIN: dict[str, float] = {"E": 1e-100, "G": 1e-100, "rho": 1e-100}

#: Keys of a material table.
MATERIAL_KEYS: frozenset[str] = frozenset({"E", "rho", "nu", "G"})


@dataclass(frozen=True)
class Material:
    """Isotropic material: ``G = E / (2 (1 + ν))`` unless ``G`` is given.

    Parameters
    ----------
    E : float
        Young's modulus (Pa), > 0.
    rho : float
        Density (kg/m³), > 0.
    nu : float
        Poisson's ratio, in (-1, 0.5).
    G : float, optional
        Shear modulus (Pa), > 0; default ``E / (2 (1 + nu))``.

    Examples
    --------
    >>> Material(E=2.6e9, rho=1000.0, nu=0.3).shear_modulus
    1000000000.0
    >>> Material(E=7e10, rho=2700.0, G=2.5e10).shear_modulus
    25000000000.0
    """

    E: float
    rho: float
    nu: float = 0.3
    G: float | None = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.E) and self.E > 0):
            raise ModelError(f"Material: E must be positive and finite, got {self.E!r}")
        if not (math.isfinite(self.rho) and self.rho > 0):
            raise ModelError(f"Material: rho must be positive and finite, got {self.rho!r}")
        if not -1.0 < self.nu < 0.5:
            raise ModelError(f"Material: nu must lie in (-1, 0.5), got {self.nu!r}")
        if self.G is not None and not (math.isfinite(self.G) and self.G > 0):
            raise ModelError(f"Material: G must be positive and finite, got {self.G!r}")

    @property
    def shear_modulus(self) -> float:
        """Shear modulus ``G`` (Pa): the given value or ``E / (2 (1 + ν))``."""
        if self.G is not None:
            return float(self.G)
        return self.E / (2.0 * (1.0 + self.nu))


def material_from_spec(value: str | Mapping[str, Any], where: str,
                       materials: Mapping[str, Mapping[str, Any]] | None = None) -> Material:
    """Read a material: an inline table ``{E, rho, nu?, G?}`` or the name of ``[material.NAME]``.

    ``G = E / (2 (1 + ν))`` when ``G`` is absent. All three given and disagreeing by more
    than ``G_RTOL`` (1e-3) relative: an :class:`~cmsgen.errors.InputWarning` (beams use
    ``G``, solid blocks ``E`` and ``nu``).

    Parameters
    ----------
    value : str or mapping
        The inline table, or the name of an entry of ``materials``.
    where : str
        Dotted key of ``value`` for messages (``"component.boom.fe.material"``).
    materials : mapping of str to mapping, optional
        The top-level ``[material]`` tables, by name.

    Raises
    ------
    InputError
        Unknown name or key, E or rho not positive, nu outside (-1, 0.5), G not positive.

    Examples
    --------
    >>> material_from_spec("al", "fe.material", {"al": {"E": 7e10, "rho": 2700.0}}).rho
    2700.0
    >>> material_from_spec({"E": 7e10, "rho": 2700, "nu": 0.6}, "fe.material")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: fe.material.nu: must lie in (-1, 0.5), got 0.6
    """
    table, at = named_table(value, where, materials, "material")
    check_keys(table, MATERIAL_KEYS, at, required=("E", "rho"))
    E = get_float(table, "E", at, positive=True)
    rho = get_float(table, "rho", at, positive=True)
    nu = get_float(table, "nu", at, 0.3)
    if not -1.0 < nu < 0.5:
        raise InputError(f"must lie in (-1, 0.5), got {table['nu']!r}", key=join(at, "nu"))
    G = get_float(table, "G", at, None, positive=True)
    for key, value in (("E", E), ("rho", rho), ("G", G)):
        top = PLAUSIBLE_MAX[key]
        if value is not None and value > top:
            raise InputError(f"{value:g} is above {top:g} ({PLAUSIBLE_WHY[key]}): not a real "
                             "material, and products of it overflow", key=join(at, key))
        if value is not None and value < PLAUSIBLE_MIN[key]:
            raise InputError(f"{value:g} is below {PLAUSIBLE_MIN[key]:g} ({PLAUSIBLE_WHY[key]}): "
                             "not a real material, and its matrices leave floating point",
                             key=join(at, key))
    if G is not None and "nu" in table:
        iso = E / (2.0 * (1.0 + nu))
        if abs(G - iso) > G_RTOL * iso:
            warnings.warn(f"{at}: E, nu and G disagree: G = {G:g} Pa, E / (2 (1 + nu)) = "
                          f"{iso:.6g} Pa ({G / iso - 1.0:+.3%}); beams use G (torsion, shear), "
                          "solid blocks E and nu; give two of them", InputWarning, stacklevel=2)
    return Material(E=E, rho=rho, nu=nu, G=G)
