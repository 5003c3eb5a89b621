"""Model-D synthesis (method III, thesis chapter V) for any tree of components: component mode
sets of every instance, per-instance invariants, junction maps, the low-order mass, stiffness,
damping and force matrices, their eigen-solution and the physical reconstruction."""

from cmsgen.synthesis.blocks import InstanceBlocks, instance_blocks
from cmsgen.synthesis.dofmap import dof_rows, force_matrix, physical_shapes
from cmsgen.synthesis.modesets import instance_interfaces, instance_mode_sets
from cmsgen.synthesis.reduced import ReducedModel, reorient, synthesise
from cmsgen.synthesis.reorientation import dependent_mode_sets, resynthesise
from cmsgen.synthesis.solve import ReducedEigen, reduced_eigen

__all__ = [
    "InstanceBlocks",
    "ReducedEigen",
    "ReducedModel",
    "dependent_mode_sets",
    "dof_rows",
    "force_matrix",
    "instance_blocks",
    "instance_interfaces",
    "instance_mode_sets",
    "physical_shapes",
    "reduced_eigen",
    "reorient",
    "resynthesise",
    "synthesise",
]
