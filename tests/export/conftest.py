"""Session-wide builds of the generated-C tests (each distinct library compiled once)."""

from __future__ import annotations

import pytest

from cmsgen.export.dynamics.structured import structured_functions
from cmsgen.export.emit.codegen import generate_library
from export.dynamics.test_structured import CASES, _tree


@pytest.fixture(scope="session")
def tree_functions(build_once):
    """``tree_functions(case)``: the random tree of export/dynamics/test_structured.py for a case
    of its CASES and its structured functions, (model, functions), built once."""
    def get(case: str):
        def build(_folder):
            model = _tree(CASES[case])
            return model, structured_functions(model)
        return build_once(("tree-functions", case), build)
    return get


@pytest.fixture(scope="session")
def tree_library(build_once, tree_functions, compiler_log):
    """``tree_library(case)``: the library ``tree`` of those functions at the default flags,
    compiled once per session (test_structured and test_kernels share it) by the logging
    compiler."""
    def get(case: str):
        return build_once(("tree-library", case),
                          lambda folder: generate_library(tree_functions(case)[1], "tree",
                                                          folder / "o", cc=str(compiler_log.path)))
    return get
