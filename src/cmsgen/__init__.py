"""cmsgen: component-mode synthesis and CasADi symbolic model generation for flexible spacecraft.

The package is organised as the method is:

- :mod:`cmsgen.fe` — finite-element components (built-in beam elements and generators, importers).
- :mod:`cmsgen.model` — the structure file and its immutable model objects.
- :mod:`cmsgen.assembly` — the global finite-element model of the whole structure.
- :mod:`cmsgen.analysis` — eigen-solutions (with Sturm-sequence checks) and responses.
- :mod:`cmsgen.modes` — component mode sets (thesis chapter II).
- :mod:`cmsgen.cli` — the ``cmsgen`` command line, a thin layer over the above.
"""

__version__ = "0.1.0"
