"""Cross-section properties of built-in beam elements.

A section is the area ``A``, the second moments ``Iy``, ``Iz`` about the local ``y`` and ``z``
axes, the torsion constant ``J`` and the shear coefficients ``ky``, ``kz`` (shear areas
``ky A`` for shear along ``y``, ``kz A`` along ``z``; ``inf`` = shear-rigid, Euler–Bernoulli).
The polar moment used for torsional and rotary inertia is ``Ip = Iy + Iz``.

In a structure file a section is an inline table or the name of a top-level table::

    [section.boom]
    type = "circular_tube"           # outer_diameter, thickness (thickness = radius: solid)
    outer_diameter = 0.05
    thickness = 0.002

    [section.frame]
    type = "rectangular_tube"        # width (along local y), height (along local z), thickness
    width = 0.04
    height = 0.02
    thickness = 0.002

    [section.custom]
    type = "general"                 # A, Iy, Iz, J; optional ky, kz (default 5/6)
    A = 1e-4
    Iy = 1e-9
    Iz = 2e-9
    J = 2e-9
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from cmsgen.errors import InputError, ModelError
from cmsgen.spec import MAX_LENGTH, check_keys, get_float, get_str, join, named_table

__all__ = ["SECTION_TYPES", "Section", "circular_tube", "rectangular_tube", "section_from_spec"]


@dataclass(frozen=True)
class Section:
    """Beam cross-section ``(A, Iy, Iz, J, ky, kz)``; polar moment ``Ip = Iy + Iz``.

    Parameters
    ----------
    A : float
        Area (m²).
    Iy, Iz : float
        Second moments of area about the local y and z axes (m⁴).
    J : float
        Saint-Venant torsion constant (m⁴).
    ky, kz : float
        Shear coefficients, shear area ``k A``; ``inf`` makes that plane shear-rigid.

    Examples
    --------
    >>> Section(A=1.0, Iy=2.0, Iz=3.0, J=4.0).Ip
    5.0
    """

    A: float
    Iy: float
    Iz: float
    J: float
    ky: float = 5.0 / 6.0
    kz: float = 5.0 / 6.0

    def __post_init__(self) -> None:
        for name in ("A", "Iy", "Iz", "J"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ModelError(f"Section: {name} must be positive and finite, got {v!r}")
        for name in ("ky", "kz"):
            v = getattr(self, name)
            if not v > 0:
                raise ModelError(f"Section: {name} must be positive, got {v!r}")

    @property
    def Ip(self) -> float:
        """Polar second moment ``Iy + Iz`` (m⁴), used for rotary and torsional inertia."""
        return self.Iy + self.Iz


def circular_tube(outer_diameter: float, thickness: float, *, nu: float = 0.3) -> Section:
    """Circular tube: ``A = π(ro² − ri²)``, ``Iy = Iz = π(ro⁴ − ri⁴)/4``, ``J = 2 Iy``.

    ``ri = ro − thickness``; ``thickness = ro`` gives a solid bar. Shear coefficient (Cowper
    1966) ``k = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²)`` with ``m = ri/ro``.

    Examples
    --------
    >>> s = circular_tube(0.02, 0.01)
    >>> round(s.A / (3.141592653589793 * 1e-4), 12), round(s.ky, 4)
    (1.0, 0.8864)
    """
    ro = 0.5 * outer_diameter
    if not (ro > 0 and 0 < thickness <= ro):
        raise ModelError(f"circular_tube: need 0 < thickness <= radius, got D={outer_diameter!r}"
                         f", t={thickness!r}")
    ri = ro - thickness
    m2 = (ri / ro) ** 2
    area = math.pi * (ro**2 - ri**2)
    inertia = 0.25 * math.pi * (ro**4 - ri**4)
    k = 6 * (1 + nu) * (1 + m2) ** 2 / ((7 + 6 * nu) * (1 + m2) ** 2 + (20 + 12 * nu) * m2)
    return Section(A=area, Iy=inertia, Iz=inertia, J=2.0 * inertia, ky=k, kz=k)


def rectangular_tube(width: float, height: float, thickness: float) -> Section:
    """Rectangular tube, ``width`` b along local y, ``height`` h along local z.

    ``A = bh − bᵢhᵢ``, ``Iy = (bh³ − bᵢhᵢ³)/12``, ``Iz = (hb³ − hᵢbᵢ³)/12`` with
    ``bᵢ = b − 2t``, ``hᵢ = h − 2t``. ``J``: Bredt ``2t(b−t)²(h−t)²/(b+h−2t)`` for a tube,
    Saint-Venant ``a c³(1/3 − 0.21 (c/a)(1 − c⁴/(12a⁴)))`` (a ≥ c) when ``2t ≥ min(b, h)``
    (solid; the structure-file loader refuses ``2t > min(b, h)``). Shear coefficients: solid
    5/6; tube: wall area parallel to the shear over ``A``.

    Examples
    --------
    >>> s = rectangular_tube(0.1, 0.2, 0.1)          # solid 0.1 x 0.2
    >>> round(s.A, 12), round(s.Iy / (0.1 * 0.2**3 / 12), 12)
    (0.02, 1.0)
    """
    b, h, t = float(width), float(height), float(thickness)
    if not (b > 0 and h > 0 and t > 0):
        raise ModelError(f"rectangular_tube: dimensions must be positive, got {b}, {h}, {t}")
    if 2 * t >= min(b, h):
        a, c = max(b, h), min(b, h)
        J = a * c**3 * (1 / 3 - 0.21 * (c / a) * (1 - c**4 / (12 * a**4)))
        return Section(A=b * h, Iy=b * h**3 / 12, Iz=h * b**3 / 12, J=J)
    bi, hi = b - 2 * t, h - 2 * t
    area = b * h - bi * hi
    J = 2 * t * (b - t) ** 2 * (h - t) ** 2 / (b + h - 2 * t)
    return Section(A=area, Iy=(b * h**3 - bi * hi**3) / 12, Iz=(h * b**3 - hi * bi**3) / 12,
                   J=J, ky=min(5 / 6, 2 * b * t / area), kz=min(5 / 6, 2 * h * t / area))


#: Keys of each section type (besides ``type``) and which are required.
SECTION_TYPES: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "circular_tube": (("outer_diameter", "thickness"), ("outer_diameter", "thickness")),
    "rectangular_tube": (("width", "height", "thickness"), ("width", "height", "thickness")),
    "general": (("A", "Iy", "Iz", "J", "ky", "kz"), ("A", "Iy", "Iz", "J")),
}


#: Largest accepted section values: area (m²), second moments (m⁴); dimensions ≤ MAX_LENGTH.
_MAXIMA = {"A": MAX_LENGTH**2, "Iy": MAX_LENGTH**4, "Iz": MAX_LENGTH**4, "J": MAX_LENGTH**4}


def section_from_spec(value: str | Mapping[str, Any], where: str,
                      sections: Mapping[str, Mapping[str, Any]] | None = None) -> Section:
    """Read a section: an inline table with ``type`` or the name of ``[section.NAME]``.

    Types: ``circular_tube`` (``outer_diameter``, ``thickness``), ``rectangular_tube``
    (``width``, ``height``, ``thickness``), ``general`` (``A, Iy, Iz, J``, optional
    ``ky, kz`` = 5/6).

    Examples
    --------
    >>> section_from_spec({"type": "general", "A": 1e-4, "Iy": 1e-9, "Iz": 2e-9, "J": 3e-9},
    ...                   "fe.section").Iz
    2e-09
    >>> section_from_spec({"type": "circular_tube", "outer_diameter": 0.1, "thickness": 0.2},
    ...                   "fe.section")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: fe.section.thickness: must not exceed the outer radius 0.05
    """
    table, at = named_table(value, where, sections, "section")
    kind = get_str(table, "type", at, choices=list(SECTION_TYPES))
    allowed, required = SECTION_TYPES[kind]
    check_keys(table, {"type", *allowed}, at, required=required)
    f = {k: get_float(table, k, at, positive=True, maximum=_MAXIMA.get(k, MAX_LENGTH))
         for k in required}
    if kind == "circular_tube":
        if f["thickness"] > 0.5 * f["outer_diameter"]:
            raise InputError(f"must not exceed the outer radius {0.5 * f['outer_diameter']:g}",
                             key=join(at, "thickness"))
        return circular_tube(f["outer_diameter"], f["thickness"])
    if kind == "rectangular_tube":
        half = 0.5 * min(f["width"], f["height"])
        if f["thickness"] > half:
            raise InputError(f"must not exceed half the smaller side, {half:g}",
                             key=join(at, "thickness"))
        return rectangular_tube(f["width"], f["height"], f["thickness"])
    ky = get_float(table, "ky", at, 5 / 6, positive=True, maximum=1e12)
    kz = get_float(table, "kz", at, 5 / 6, positive=True, maximum=1e12)
    return Section(A=f["A"], Iy=f["Iy"], Iz=f["Iz"], J=f["J"], ky=ky, kz=kz)
