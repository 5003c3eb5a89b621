"""The layers of the package, read from its syntax trees: no module below ``cmsgen.cli`` names
a command-line flag (a string literal starting with ``--``; docstrings are documentation and
may), and the computing layers import neither the command line nor the API above them."""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

PACKAGE = Path(__file__).parents[1] / "src" / "cmsgen"
#: Packages that compute: below the API (cmsgen.api) and the command line (cmsgen.cli).
LOWER = ("export", "symbolic", "synthesis", "fe", "modes", "analysis")
ABOVE = ("cmsgen.cli", "cmsgen.api")


def _modules(*packages: str) -> list[Path]:
    roots = [PACKAGE / p for p in packages] if packages else [PACKAGE]
    return sorted(p for r in roots for p in r.rglob("*.py"))


def _docstrings(tree: ast.AST) -> set[int]:
    """ids of the docstring nodes of a module, its classes and functions."""
    out = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            first = node.body[0] if node.body else None
            if (isinstance(first, ast.Expr) and isinstance(first.value, ast.Constant)
                    and isinstance(first.value.value, str)):
                out.add(id(first.value))
    return out


def flag_literals(source: str) -> Iterator[tuple[int, str]]:
    """(line, text) of every string literal of ``source`` that starts with ``--`` (the text
    before the first field of an f-string counts), docstrings left out.

    Examples
    --------
    >>> list(flag_literals("def f(k='--modes'):\\n    '''--not code.'''\\n    return f'--{k}'"))
    [(1, '--modes'), (3, '--')]
    """
    tree = ast.parse(source)
    docs = _docstrings(tree)
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docs:
            if node.value.startswith("--"):
                yield node.lineno, node.value


def imported(source: str, module: str) -> Iterator[str]:
    """Every module named by an import of ``source`` (in any scope; relative imports resolved
    against ``module``, the dotted name of the file) or by ``importlib.import_module`` /
    ``__import__`` of a literal.

    Examples
    --------
    >>> src = "from ..cli import flags\\nimport cmsgen.api.eig\\ndef f():\\n    from . import x"
    >>> list(imported(src, "cmsgen.export.emit.codegen"))
    ['cmsgen.cli', 'cmsgen.api.eig', 'cmsgen.export']
    """
    package = module.rsplit(".", 1)[0]
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = package.rsplit(".", node.level - 1)[0] if node.level else ""
            yield ".".join(p for p in (base, node.module) if p)
        elif (isinstance(node, ast.Call) and node.args
              and isinstance(node.args[0], ast.Constant) and isinstance(node.args[0].value, str)
              and ((isinstance(node.func, ast.Name) and node.func.id == "__import__")
                   or (isinstance(node.func, ast.Attribute)
                       and node.func.attr == "import_module"))):
            yield node.args[0].value


def _name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


#: Options of the C compiler driver, not of cmsgen's command line: the C emitter passes these
#: of the user's ``cflags`` on to the kernels' own translation unit (cmsgen.export.emit.kernels).
COMPILER_OPTIONS = {"--target", "--sysroot"}


def test_no_flag_below_the_command_line():
    found = [f"{p.relative_to(PACKAGE.parent)}:{line}: {text!r}"
             for p in _modules() if "cli" not in p.relative_to(PACKAGE).parts[:1]
             for line, text in flag_literals(p.read_text()) if text not in COMPILER_OPTIONS]
    assert not found, "command-line flags below cmsgen.cli:\n" + "\n".join(found)


@pytest.mark.parametrize("package", LOWER)
def test_lower_layers_import_nothing_above(package):
    found = [f"{p.relative_to(PACKAGE.parent)}: {m}" for p in _modules(package)
             for m in imported(p.read_text(), _name(p))
             if any(m == a or m.startswith(a + ".") for a in ABOVE)]
    assert not found, f"cmsgen.{package} imports the API or the command line:\n" + "\n".join(found)


@pytest.mark.parametrize("source, expected", [
    ('raise InputError("bad", key="--modes")', [(1, "--modes")]),
    ('x = f"--{name} is wrong"', [(1, "--")]),
    ('"""--docstring"""\nKEY = "modes"', []),
    ('# key="--modes"\nKEY = "n_modes"', []),
    ('KEY = "a --b"', []),
], ids=["keyword", "f-string", "docstring", "comment", "inside"])
def test_flag_literals_finds_what_it_must(source, expected):
    """The check can fail: an injected literal is found, documentation is not."""
    assert list(flag_literals(source)) == expected


@pytest.mark.parametrize("source, hit", [
    ("from cmsgen.cli.flags import flag_keys", True),
    ("def f():\n    from cmsgen.api import eig", True),
    ("from ..api import common", True),
    ("import importlib\nimportlib.import_module('cmsgen.cli.main')", True),
    ("from cmsgen.apix import y\nimport cmsgen.errors", False),
], ids=["top", "lazy", "relative", "import-module", "other"])
def test_imported_finds_what_it_must(source, hit):
    """The import check can fail, on lazy and relative imports too."""
    names = list(imported(source, "cmsgen.fe.model"))
    assert any(m == a or m.startswith(a + ".") for m in names for a in ABOVE) == hit
