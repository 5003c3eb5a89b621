"""Finite-element components: element matrices, generators, importers and checks."""

from cmsgen.fe.model import DOF_NAMES, FEModel

__all__ = ["DOF_NAMES", "FEModel"]
