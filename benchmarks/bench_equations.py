"""``cmsgen equations``: the expanded-polynomial translation of the CasADi graphs
(:mod:`cmsgen.symbolic.polynomial`, 2026-12-25) against the route it replaced, the graphs
translated into sympy trees and expanded by ``sympy.expand`` (baseline), in the same run, on
a clamped beam with a beam arm on a joint with one, then two free axes (5 and 6
coordinates). Both routes print the same LaTeX; the script checks it.

    python benchmarks/bench_equations.py
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import sympy

from cmsgen.model.loader import load_structure
from cmsgen.symbolic.latex import function_to_sympy, latex_equations
from cmsgen.symbolic.linear import symbolic_model

MODEL = """
name = "arm"
root = "a"
[material.al]
E = 7.2e10
rho = 2700.0
nu = 0.3
[section.tube]
type = "circular_tube"
outer_diameter = 0.1
thickness = 0.005
[component.a]
fe = {{ generator = "beam", length = 2.0, elements = 4, material = "al", section = "tube" }}
modes = {{ set = "fixed", normal = 2 }}
[component.b]
fe = {{ generator = "beam", length = 1.0, elements = 3, material = "al", section = "tube" }}
modes = {{ set = "fixed", normal = 2 }}
[boundary]
clamped = [1]
[[attach]]
name = "b1"
component = "b"
parent = "a"
parent_node = 5
node = 1
orientation = {{ sequence = "zyx", angles = [90, 0, 0] }}
free_axes = {axes}
"""


def _clean(expr: sympy.Expr, digits: int = 4, tol: float = 1e-9) -> sympy.Expr:
    terms = sympy.Add.make_args(sympy.expand(expr))
    coeffs = [abs(float(t.as_coeff_Mul()[0])) for t in terms]
    big = max(coeffs, default=0.0)
    out = sympy.Add(*(t for t, c in zip(terms, coeffs, strict=True) if c > tol * big))
    return out.xreplace({f: sympy.Integer(int(f)) if float(f).is_integer()
                         else sympy.Float(f, digits) for f in out.atoms(sympy.Float)})


def sympy_expand_route(model) -> tuple[str, ...]:
    """The baseline: the equations from sympy trees and ``sympy.expand``."""
    n = model.n_q
    q = [sympy.Symbol(f"q_{{{k + 1}}}") for k in range(n)]
    qd = [sympy.Symbol(rf"\dot{{q}}_{{{k + 1}}}") for k in range(n)]
    qdd = sympy.Matrix([sympy.Symbol(rf"\ddot{{q}}_{{{k + 1}}}") for k in range(n)])
    (m,) = function_to_sympy(model.mass_matrix, [q])
    (h,) = function_to_sympy(model.bias, [q, qd])
    parts = (m * qdd + h, sympy.Matrix(model.damping) * sympy.Matrix(qd),
             sympy.Matrix(model.stiffness) * sympy.Matrix(q))
    return tuple(sympy.latex(sympy.Eq(sympy.Add(*(_clean(p[k]) for p in parts)), 0))
                 for k in range(n))


def main() -> None:
    print("| free axes | coordinates | sympy.expand route (baseline) | polynomials | ratio |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for axes in ('["x"]', '["x", "z"]'):
            path = Path(tmp) / "arm.toml"
            path.write_text(MODEL.format(axes=axes))
            model = symbolic_model(load_structure(path))
            t0 = time.perf_counter()
            ref = sympy_expand_route(model)
            t1 = time.perf_counter()
            new = latex_equations(model).equations
            t2 = time.perf_counter()
            assert new == ref, "the two routes print different equations"
            print(f"| {axes} | {model.n_q} | {t1 - t0:.2f} s | {t2 - t1:.2f} s | "
                  f"{(t1 - t0) / (t2 - t1):.1f} |")


if __name__ == "__main__":
    main()
