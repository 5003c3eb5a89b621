"""Shared fixtures."""

from __future__ import annotations

import re
import shutil
from collections.abc import Callable, Hashable
from pathlib import Path

import pytest

from profiles import register

# Hypothesis profiles dev (default), ci (when CI is set) and thorough, none with a deadline;
# --hypothesis-profile NAME (read later by hypothesis's plugin) overrides the choice made here.
register()


@pytest.fixture
def write_toml(tmp_path: Path):
    """Write a structure file into a temporary folder and return its path."""
    def _write(text: str, name: str = "s.toml") -> Path:
        p = tmp_path / name
        p.write_text(text)
        return p
    return _write


@pytest.fixture(scope="session")
def build_once(tmp_path_factory):
    """Session-wide memoised builds: ``build_once(key, build)`` runs ``build(folder)`` once per
    ``key`` (into a fresh folder of the session's temporary tree) and returns its result ever
    after, so that a C library several tests need is compiled once per session.

    Every build goes to its own folder: ``dlopen`` caches libraries by path."""
    done: dict[Hashable, object] = {}

    def _get(key: Hashable, build: Callable[[Path], object]):
        if key not in done:
            done[key] = build(tmp_path_factory.mktemp(re.sub(r"\W+", "_", str(key))[:40]))
        return done[key]
    return _get


@pytest.fixture(scope="session")
def cart_library(build_once):
    """The stand-in cart-pendulum functions (tests/export/standin.py) and their generated
    library ``cart`` (with coordinate metadata): tests/export/emit/test_codegen.py and the C driver
    tests (tests/codegen) share this one build."""
    from cmsgen.export.emit.codegen import generate_library
    from export.standin import casadi_functions

    def build(folder: Path):
        funcs = casadi_functions()
        return funcs, generate_library(funcs, "cart", folder / "lib",
                                       metadata={"coordinates": ["x", "t1", "t2"]})
    return build_once("cart", build)


class CompilerLog:
    """A C compiler wrapper that records every invocation's arguments and standard error.

    Pass ``path`` as the ``cc`` of :func:`cmsgen.export.emit.codegen.generate_library` (or
    ``--cc`` of ``cmsgen codegen``): a test can then check the warnings of the build it
    already made instead of compiling the same source a second time."""

    def __init__(self, folder: Path) -> None:
        self.logs = folder / "logs"
        self.logs.mkdir()
        self.path = folder / "cc"
        real = shutil.which("cc")
        self.path.write_text(f"""#!/bin/sh
log=$(mktemp "{self.logs}/cc.XXXXXX")
printf '%s\\n' "$@" > "$log.args"
"{real}" "$@" 2> "$log.err"
rc=$?
cat "$log.err" >&2
exit $rc
""")
        self.path.chmod(0o755)

    def compiles(self, source: Path) -> list[tuple[list[str], str]]:
        """(arguments, standard error) of each ``-c`` compilation of ``source``, also where it
        was compiled in the temporary sibling ``.<folder>.XXXX`` that generate_library
        builds in and then moves to ``<folder>``."""
        source = Path(source)

        def same(arg: str) -> bool:
            a = Path(arg)
            return a == source or (a.name == source.name and a.parent.parent == source.parent.parent
                                   and a.parent.name.startswith(f".{source.parent.name}."))
        out = []
        for args_file in sorted(self.logs.glob("*.args")):
            args = args_file.read_text().splitlines()
            if "-c" in args and same(args[args.index("-c") + 1]):
                out.append((args, Path(str(args_file).removesuffix(".args") + ".err").read_text()))
        return out


@pytest.fixture(scope="session")
def compiler_log(tmp_path_factory) -> CompilerLog:
    """The session's logging C compiler (:class:`CompilerLog`)."""
    return CompilerLog(tmp_path_factory.mktemp("cc"))


@pytest.fixture(scope="module")
def two_workers():
    """A 2-process local Dask cluster (:class:`cmsgen.runtime.cluster.Runner`, started at its
    first task, closed at the end of the module): pass it as ``workers=``. Not the session's:
    an idle cluster's event loops and heartbeats slow every test after it by ~30 % (tests of
    the symbolic package: 38 s alone, 50 s beside one) for ~2 s of start-up per module."""
    from cmsgen.runtime.cluster import Runner

    with Runner(workers=2) as run:
        yield run
