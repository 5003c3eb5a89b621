"""One module per ``cmsgen`` sub-command; each exposes ``register(subparsers)``."""

from cmsgen.cli.commands import check, fe_eig

MODULES = (check, fe_eig)
