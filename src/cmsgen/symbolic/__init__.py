"""Symbolic (CasADi/sympy) rotations, flexible-multibody kinematics and equations of motion."""

from cmsgen.symbolic.bodies import BodyData, NodeLoad
from cmsgen.symbolic.invariants import Invariants, compute_invariants
from cmsgen.symbolic.lagrange import SymbolicModel, build_model

__all__ = ["BodyData", "Invariants", "NodeLoad", "SymbolicModel", "build_model",
           "compute_invariants"]
