"""The computational-cost model of thesis section VI-2: operation counts (k = 1 multiply-add).

Global FE solution by inverse power iteration (VI-8), E_g eigenvalues of order N_g with C_g
active columns:

    T_FE = E_g (½ N_g C_g² + 20 N_g C_g)

The synthesis (VI-9 … VI-21), main body m (the root) and appendages a (every other instance;
the first two sums over the D_rep distinct reductions, identical instances reduced once):

    T_eig   = Σ_D E (½ N C² + 20 N C)                                (VI-9, inverse power)
    T_stat  = Σ_D (½ C² N + 2 N E_stat C)                           (VI-10, VI-5 with E_stat
                                                                      right-hand sides)
    T_mass  = E_m N_m² + E_m² N_m + Σ_a [N_a² E_a + E_a² N_a          (VI-13 … VI-17, r = 1)
              + 6 N_a² + 6² N_a + 6² E_a + 6 E_a² + (6 N_a E_a + 6 E_a²) + 6 N_a E_a]
    T_stiff = E_m N_m² + E_m² N_m + Σ_a (E_a N_a² + E_a² N_a)       (VI-18)
    T_red   = 5 N_r³ (½ + E_r / N_r)                                 (VI-19, Givens)
    s = T_FE / (T_eig + T_stat + T_mass + T_stiff + T_red)           (VI-21)

with E the normal modes of a component in VI-9 (the eigenvalues extracted) and, in the
projection terms VI-13 … VI-18, the columns of its basis Z that the products multiply
(normal, static and rigid: the thesis writes E there too, and does not say which; read as
the normal modes alone, the three sizes of docs/performance.md give s = 1.92, 1.95, 1.35 in
place of 1.33, 0.91, 0.39), E_stat its static (constraint or redundant) modes,
N its order: that of its eigenproblem (the DOFs left free by the set) in VI-9 and VI-10,
its whole DOF layout in the projections, and N_r the order of model D (VI-20). The OCR of
VI-2/VI-19 is garbled; ``5 N³ (½ + E/N)`` is the reading consistent with VI-3 (inverse
power cheaper than Givens when E < 5N²/(C² + 40C), E/N small).

Two variants (``variant``):

- ``"thesis"``: the formulas above as written, C of a banded (skyline) solver: the
  projection terms over the D_rep distinct components and E_r the eigenvalues extracted
  (E_g), as in the thesis's Example Case 2 (identical components cut every stage but the
  final solve).
- ``"cmsgen"``: the same model mapped to the solvers cmsgen runs. Shift-invert Lanczos
  (ARPACK) factorises K − σM once and reuses it for every eigenvalue, so an eigenproblem
  costs ``½ N C² + 20 E N C`` (the thesis's per-eigenvalue iteration term kept) instead of
  ``E (½ N C² + 20 N C)``; the global FE solution adds the Sturm check's second factorisation
  (``N C² + 20 E N C``); the projections use the sparsity of M and K (r = nnz(M)/N² for the
  first product, the second, Zᵀ(MZ), is dense); static modes and the reduced solve as above.

The *active columns* C of a banded solver are, by default (``columns = "profile"``), the
mean column height of the matrix profile after a reverse Cuthill–McKee ordering, computed
from the sparsity pattern alone: the banded solver the thesis assumed. cmsgen's SuperLU
factorisation orders for fill instead; with ``columns = "factor"`` C is the mean column
count of that factor, (nnz(L) + nnz(U)) / 2N, of K − σM with the shift-invert solver's
ordering: the exact analogue of the band for the sparse solver (a band matrix's factor has C
non-zeros per column), at the price of one factorisation per matrix
(:mod:`cmsgen.synthesis.cost_inputs`). In ``"cmsgen"`` also: cmsgen projects every
instance (Z_jᵀ M_j Z_j, :mod:`cmsgen.synthesis.blocks`) even when its mode set is shared,
so the projection terms sum over all instances, not D_rep; and it solves model D
completely (dense ``eigh``, every pair): E_r = N_r.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

__all__ = ["VARIANTS", "ComponentCost", "CostModel", "givens_ops", "inverse_power_ops",
           "static_ops"]

#: The two readings of the model (module docstring).
VARIANTS: tuple[str, ...] = ("thesis", "cmsgen")


def _check_variant(variant: str) -> None:
    if variant not in VARIANTS:
        raise ValueError(f"variant must be one of {', '.join(VARIANTS)}, got {variant!r}")


def _lanczos_ops(e: int, n: int, c: float) -> float:
    """One factorisation, then the thesis's iteration term per eigenvalue."""
    return 0.5 * n * c * c + 20.0 * float(e) * n * c


def inverse_power_ops(e: int, n: int, c: float) -> float:
    """``E (½ N C² + 20 N C)`` (VI-1, VI-8, VI-9).

    Examples
    --------
    >>> inverse_power_ops(30, 1000, 10.0)
    7500000.0
    """
    return float(e) * (0.5 * n * c * c + 20.0 * n * c)


def static_ops(n: int, c: float, e_stat: int) -> float:
    """``½ C² N + 2 N E_stat C`` (VI-5, VI-10); 0 without static modes.

    Examples
    --------
    >>> static_ops(1000, 10.0, 6), static_ops(1000, 10.0, 0)
    (170000.0, 0.0)
    """
    return 0.0 if e_stat == 0 else 0.5 * c * c * n + 2.0 * n * e_stat * c


def givens_ops(e: int, n: int) -> float:
    """``5 N³ (½ + E / N)`` (VI-2, VI-19; module docstring on the reading).

    Examples
    --------
    >>> givens_ops(10, 100)
    3000000.0
    """
    return 5.0 * n ** 3 * (0.5 + e / n) if n else 0.0


@dataclass(frozen=True)
class ComponentCost:
    """The cost inputs of one instance.

    ``n_eig``: order of its eigenproblem; ``n_layout``: DOFs of its projections; ``c``:
    active columns; ``e_normal``, ``e_static``, ``e_rigid``: normal, static and rigid
    columns of its mode set; ``reduced``: the first of its identical instances (reduced
    once, counted in the D_rep sums); ``independent``: the most coordinates its columns can
    give, its DOFs less those its joint or clamp imposes (None: no bound). Columns beyond it
    are linearly dependent (``normal = "all"`` with static and rigid-body modes): they are
    computed and projected, then removed, so they count in the stages, not in N_r.
    """

    instance: str
    component: str
    n_eig: int
    n_layout: int
    c: float
    e_normal: int
    e_static: int
    e_rigid: int
    reduced: bool
    mass_density: float
    independent: int | None = None

    @property
    def coordinates(self) -> int:
        """The coordinates it gives model D: :attr:`e_basis`, at most :attr:`independent`."""
        return self.e_basis if self.independent is None else min(self.e_basis,
                                                                  self.independent)

    @property
    def e_basis(self) -> int:
        """Modal coordinates of the instance, E in the projection terms."""
        return self.e_normal + self.e_static + self.e_rigid


@dataclass(frozen=True)
class CostModel:
    """Section VI-2's inputs for one structure (module docstring)."""

    n_fe: int
    c_fe: float
    e_fe: int
    components: tuple[ComponentCost, ...]
    columns: str = "profile"

    @property
    def n_reduced(self) -> int:
        """Order N_r of model D (VI-20)."""
        return sum(c.coordinates for c in self.components)

    def fe_ops(self, variant: str = "thesis") -> float:
        """T_FE (VI-8), or its cmsgen mapping (module docstring)."""
        if variant == "thesis":
            return inverse_power_ops(self.e_fe, self.n_fe, self.c_fe)
        return _lanczos_ops(self.e_fe, self.n_fe, self.c_fe) + 0.5 * self.n_fe * self.c_fe ** 2

    def stage_ops(self, variant: str = "thesis") -> dict[str, float]:
        """The five stages of VI-21, as the thesis writes them or mapped to cmsgen's solvers
        (``variant = "cmsgen"``: one factorisation per eigenproblem, r = nnz(M)/N²).

        Examples
        --------
        >>> c = ComponentCost("a", "a", 100, 120, 10.0, 10, 6, 6, True, 0.05)
        >>> m = CostModel(600, 20.0, 30, (c,))
        >>> s = m.stage_ops()
        >>> s["component_eigen"], s["static"]
        (250000.0, 17000.0)
        >>> round(m.ratio(), 4) == round(m.fe_ops() / sum(s.values()), 4)
        True
        """
        _check_variant(variant)
        one = inverse_power_ops if variant == "thesis" else _lanczos_ops
        eig = sum(one(c.e_normal, c.n_eig, c.c) for c in self.components if c.reduced)
        stat = sum(static_ops(c.n_eig, c.c, c.e_static) for c in self.components if c.reduced)
        mass = stiff = 0.0
        for k, c in enumerate(self.components):
            if variant == "thesis" and not c.reduced:
                continue                # VI-14 … VI-18 sum over the D_rep distinct ones
            n, e = c.n_layout, c.e_basis
            r = 1.0 if variant == "thesis" else c.mass_density
            core = r * e * n * n + e * e * n
            stiff += core
            mass += core
            if k:                       # appendage: rigid-body and coupling terms
                mass += (6 * r * n * n + 36 * n + 36 * e + 6 * e * e
                         + 6 * n * e + 6 * e * e + 6 * n * e)
        # VI-19: the E_r eigenvalues extracted (those of the FE solution it replaces); cmsgen
        # solves model D completely
        e_r = min(self.e_fe, self.n_reduced) if variant == "thesis" else self.n_reduced
        return {"component_eigen": eig, "static": stat, "mass": mass, "stiffness": stiff,
                "reduced_eigen": givens_ops(e_r, self.n_reduced)}

    def cms_ops(self, variant: str = "thesis") -> float:
        """The denominator of VI-21."""
        return float(sum(self.stage_ops(variant).values()))

    def ratio(self, variant: str = "thesis") -> float:
        """s = T_FE / T_CMS (VI-21): > 1 when the synthesis is predicted faster."""
        return self.fe_ops(variant) / self.cms_ops(variant)

    def to_json(self) -> dict[str, object]:
        """Inputs and predictions as a plain dictionary."""
        comps: list[Mapping[str, object]] = [
            {"instance": c.instance, "component": c.component, "n_eig": c.n_eig,
             "n_layout": c.n_layout, "active_columns": c.c, "normal": c.e_normal,
             "static": c.e_static, "rigid": c.e_rigid, "coordinates": c.coordinates,
             "reduced": c.reduced}
            for c in self.components]
        return {"fe": {"dof": self.n_fe, "active_columns": self.c_fe, "eigenvalues": self.e_fe,
                       "columns": self.columns},
                "cms": {"dof": self.n_reduced},
                **{v: {"fe_ops": self.fe_ops(v), "stages_ops": self.stage_ops(v),
                       "cms_ops": self.cms_ops(v), "ratio": self.ratio(v)} for v in VARIANTS},
                "components": comps}
