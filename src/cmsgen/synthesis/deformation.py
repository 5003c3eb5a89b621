"""The local-deformation classes of section VII-3-4 and the prediction of one inboard
component (:func:`cmsgen.synthesis.criterion.local_deformation` computes it):

    ρ = λ_loaded / λ_appendage = (f_loaded / f_appendage)²

    ρ ≥ 2: low local deformation,  ρ ≤ 1/3: high,  otherwise medium (Table VII-18).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

__all__ = ["HIGH_BELOW", "LOW_FROM", "LocalDeformation", "deformation_class"]

#: ρ at or above which the local deformation is low (loaded fundamental eigenvalue twice the
#: appendage's or more).
LOW_FROM = 2.0
#: ρ at or below which it is high (the appendage's fundamental eigenvalue three times the
#: loaded component's or more).
HIGH_BELOW = 1.0 / 3.0

@dataclass(frozen=True)
class LocalDeformation:
    """Prediction for one inboard component (module docstring)."""

    instance: str
    loaded_hz: float
    appendage_hz: Mapping[str, float]
    ratio: float
    level: str
    recommended_set: str
    recommended_normal: int | str
    advice: str
    loaded_spectrum_hz: tuple[float, ...] = ()
    appendage_spectra_hz: Mapping[str, tuple[float, ...]] = field(default_factory=dict)
    rigid_appendages: tuple[str, ...] = ()

    @property
    def critical_appendage(self) -> str:
        """The appendage with the lowest fundamental (the one ρ is taken against)."""
        return min(self.appendage_hz, key=lambda k: self.appendage_hz[k])

    def comparison(self) -> list[dict]:
        """Mode by mode: the loaded component's k-th flexible frequency against the k-th
        fixed-interface frequency of :attr:`critical_appendage`, and their eigenvalue ratio.

        Examples
        --------
        >>> c = LocalDeformation("p", 2.0, {"a": 1.0}, 4.0, "low", "constraint", 12, "",
        ...                      (2.0, 6.0), {"a": (1.0, 2.0, 3.0)})
        >>> [(r["mode"], r["eigenvalue_ratio"]) for r in c.comparison()]
        [(1, 4.0), (2, 9.0)]
        """
        app = self.appendage_spectra_hz.get(self.critical_appendage, ())
        return [{"mode": k + 1, "loaded_hz": float(f), "appendage_hz": float(g),
                 "eigenvalue_ratio": float((f / g) ** 2)}
                for k, (f, g) in enumerate(zip(self.loaded_spectrum_hz, app, strict=False))]

    def to_json(self) -> dict:
        """A plain dictionary."""
        return {"instance": self.instance, "loaded_hz": self.loaded_hz,
                "appendage_hz": dict(self.appendage_hz), "eigenvalue_ratio": self.ratio,
                "level": self.level, "recommended_set": self.recommended_set,
                "recommended_normal": self.recommended_normal, "advice": self.advice,
                "loaded_spectrum_hz": list(self.loaded_spectrum_hz),
                "appendage_spectra_hz": {k: list(v)
                                         for k, v in self.appendage_spectra_hz.items()},
                "critical_appendage": self.critical_appendage,
                "rigid_appendages": list(self.rigid_appendages),
                "comparison": self.comparison()}


def deformation_class(ratio: float) -> str:
    """``"low"``, ``"medium"`` or ``"high"`` local deformation for the eigenvalue ratio ρ.

    Examples
    --------
    The fundamentals of the thesis's Tables VII-22/19, 22/20, 22/21, 23/19, 24/20:

    >>> [deformation_class((p / a) ** 2) for p, a in [(1.9333, 5.1281), (1.9333, 1.6217),
    ...  (1.9333, 0.51281), (6.1137, 5.1281), (0.72148, 1.6217)]]
    ['high', 'medium', 'low', 'medium', 'high']
    """
    return "low" if ratio >= LOW_FROM else "high" if ratio <= HIGH_BELOW else "medium"
