"""The Python API behind the command line: one function per ``cmsgen`` command.

Each takes a structure file (or a loaded :class:`~cmsgen.model.structure.Structure`) and
returns a plain report whose ``to_json()`` is the contract's JSON object; :mod:`cmsgen.cli`
only parses arguments and prints. An :class:`~cmsgen.errors.InputError` about an argument
names the parameter as its key (``inputs``, ``at``, …); the command line maps it to its flag.

>>> from cmsgen import api
>>> sorted(n for n in api.__all__ if not n[0].isupper())[:4]
['check', 'codegen', 'component_modes', 'cost']
>>> callable(api.state_space)
True
"""

from cmsgen.api.codegen import CodegenReport, codegen
from cmsgen.api.common import DEFAULT_MODES, MAC_FLAG, RIGID_HZ
from cmsgen.api.cost import DEFAULT_COST_MODES, CostReport, cost
from cmsgen.api.eig import CmsEigReport, eig, refuse_continuous
from cmsgen.api.equations import EquationsReport, equations
from cmsgen.api.fe import CheckReport, FEEigReport, check, fe_eig
from cmsgen.api.fmu import FmuReport, fmu
from cmsgen.api.frf import FrfReport, frf, parse_force
from cmsgen.api.modes import ComponentModesReport, component_modes
from cmsgen.api.state_space import SsReport, state_space
from cmsgen.api.sweep import SweepReport, criterion, parse_angles, sweep
from cmsgen.api.turned import turned

__all__ = ["DEFAULT_COST_MODES", "DEFAULT_MODES", "MAC_FLAG", "RIGID_HZ", "CheckReport",
           "CmsEigReport", "CodegenReport",
           "ComponentModesReport", "CostReport", "EquationsReport", "FEEigReport", "FmuReport",
           "FrfReport",
           "SsReport", "SweepReport", "check", "codegen", "component_modes", "cost",
           "criterion", "eig", "equations", "fe_eig", "fmu", "frf", "parse_angles", "parse_force",
           "refuse_continuous", "state_space", "sweep", "turned"]
