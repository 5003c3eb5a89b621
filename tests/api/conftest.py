"""Fixtures of the API tests."""

from __future__ import annotations

from types import SimpleNamespace

import pytest


class Built(Exception):
    """Raised by the stand-in of ``generate_library`` once it holds the functions."""


@pytest.fixture
def library_functions(monkeypatch):
    """Stops :func:`cmsgen.api.codegen` (and :func:`cmsgen.api.fmu`) before any C is
    compiled: the compiler probe is skipped and ``generate_library`` raises ``stop`` after
    appending the CasADi functions it was given to ``functions``."""
    from cmsgen.export.emit import codegen as emit
    from cmsgen.export.emit import compiler

    got: list[dict] = []

    def stand_in(functions, name, out_dir, **kw):
        got.append(dict(functions))
        raise Built(name)

    monkeypatch.setattr(compiler, "check_compiler", lambda cc, cflags: None)
    monkeypatch.setattr(emit, "generate_library", stand_in)
    return SimpleNamespace(functions=got, stop=Built)
