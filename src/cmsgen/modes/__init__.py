"""Component mode sets (thesis chapter II): DOF sets, characterisation, dynamic and static
modes, the mode sets of Table II-3 with the correction terms of appendix A, and a
content-hash cache shared by identical components."""

from cmsgen.modes.cache import ModeSetCache, mode_set_key
from cmsgen.modes.characterisation import Characterisation, select_nonredundant
from cmsgen.modes.dofsets import DofSets, build_dof_sets
from cmsgen.modes.interface import Interface
from cmsgen.modes.modeset import MODE_SETS, ModeSet, compute_mode_set

__all__ = [
    "MODE_SETS",
    "Characterisation",
    "DofSets",
    "Interface",
    "ModeSet",
    "ModeSetCache",
    "build_dof_sets",
    "compute_mode_set",
    "mode_set_key",
    "select_nonredundant",
]
