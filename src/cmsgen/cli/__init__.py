"""The ``cmsgen`` command line: a thin layer over :mod:`cmsgen.api`."""
