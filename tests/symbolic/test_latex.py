"""sympy/LaTeX rendering of the equations of a small model (section V-2-2)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
import sympy

from cmsgen.symbolic import BodyData, NodeLoad, build_model
from cmsgen.symbolic.latex import function_to_sympy, latex_equations


def _hub_and_flexible_panel(fe):
    # panel along z, first mode bending along x: free axis y couples with it
    bodies = fe.platform_and_panel(m_root=0, m_panel=1, root_axes=("locked",) * 3,
                                   panel_axes=("locked", "free", "locked"))
    panel = bodies[1]
    return [bodies[0], BodyData(panel.name, 0, panel.joint_position, None, panel.orientation,
                                panel.axes, panel.mass_matrix, panel.stiffness, panel.coords,
                                panel.modes)]


def test_function_to_sympy_evaluates_like_casadi(fe) -> None:
    model = build_model(_hub_and_flexible_panel(fe), [NodeLoad(1, 3, (1, 5))])
    n = model.n_q
    q = sympy.symbols(f"a0:{n}")
    qd = sympy.symbols(f"b0:{n}")
    (m_sym,) = function_to_sympy(model.mass_matrix, [list(q)])
    (h_sym,) = function_to_sympy(model.bias, [list(q), list(qd)])
    (q_sym,) = function_to_sympy(model.input_matrix, [list(q)])
    rng = np.random.default_rng(5)
    for _ in range(3):
        qv, qdv = rng.normal(size=n), rng.normal(size=n)
        sub = dict(zip(q + qd, np.r_[qv, qdv], strict=True))
        for sym, ref in ((m_sym, model.mass_matrix(qv)), (h_sym, model.bias(qv, qdv)),
                         (q_sym, model.input_matrix(qv))):
            np.testing.assert_allclose(np.array(sym.subs(sub), dtype=float), np.array(ref),
                                       rtol=1e-12, atol=1e-14)


def test_latex_rigid_rotor_closed_form() -> None:
    """Rigid rotor on a fixed hub, free about x, torque input: I_xx q̈ = u, I_xx = m r²."""
    zero6 = sp.csr_matrix((6, 6))
    hub = BodyData("hub", None, np.zeros(3), None, np.eye(3), ("locked",) * 3,
                   sp.identity(6, format="csr"), zero6, np.zeros((1, 3)), np.zeros((6, 0)))
    ang = np.pi / 2 * np.arange(4)
    coords = np.c_[np.zeros(4), 0.5 * np.cos(ang), 0.5 * np.sin(ang)]
    mass = sp.diags(np.tile([2.0] * 3 + [0.0] * 3, 4), format="csr")
    rotor = BodyData("rotor", 0, np.array([1.0, 0.0, 0.0]), None, np.eye(3),
                     ("free", "locked", "locked"), mass, sp.csr_matrix((24, 24)), coords,
                     np.zeros((24, 0)))
    out = latex_equations(build_model([hub, rotor], [NodeLoad(1, 0, (3,))]))
    assert out.equations == (r"2 \ddot{q}_{1} = u_{1}",)     # 4 × 2 kg × 0.5² m²
    assert out.kinetic == r"\dot{q}_{1}^{2}"
    assert out.potential == "0"
    assert out.legend == {"q_{1}": "rotor:rot_x", "u_{1}": "rotor:0:mx"}


def test_latex_flexible_terms_present(fe) -> None:
    out = latex_equations(build_model(_hub_and_flexible_panel(fe)))
    assert len(out.equations) == 2
    assert r"\ddot{q}_{1}" in out.equations[0] and r"\ddot{q}_{2}" in out.equations[0]
    assert r"\dot{q}_{1}^{2}" in out.equations[1]            # centrifugal term on the mode
    with pytest.raises(NotImplementedError):
        rotor = _hub_and_flexible_panel(fe)
        rotor[1] = BodyData("p", 0, np.zeros(3), None, np.eye(3), ("driven", "locked", "locked"),
                            rotor[1].mass_matrix, rotor[1].stiffness, rotor[1].coords,
                            rotor[1].modes)
        latex_equations(build_model(rotor))


@pytest.mark.parametrize("k", [8.0, 1e10, 1e14], ids=["soft", "stiff", "very-stiff"])
def test_small_inertia_beside_a_large_stiffness_is_kept(k: float) -> None:
    """Round-off is dropped group by group (inertial, damping, stiffness): a stiffness of
    1e10 beside a mass of 2 dropped the inertial term 2 q̈ (below 1e-9 of the largest
    coefficient of the equation)."""
    b = BodyData("a", None, np.zeros(3), None, np.eye(3), ("locked",) * 3,
                 2 * sp.identity(6, format="csr"), k * sp.identity(6, format="csr"),
                 np.zeros((1, 3)), np.eye(6)[:, :1])
    eq = latex_equations(build_model([b]), digits=3).equations[0]
    assert eq.startswith("2 \\ddot{q}_{1} + ") and eq.endswith(" q_{1} = 0"), eq
