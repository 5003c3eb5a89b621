"""Entry point of the ``cmsgen`` command.

Exit status: 0 success; 2 invalid input (one message naming the file, the key and the fault,
no traceback); 1 internal error; 130 interrupted (Ctrl-C, one line ``cmsgen: interrupted``);
141 (128 + SIGPIPE) when standard output is closed early (``cmsgen eig … | head -1``), quietly.

The heavy imports (numpy, scipy, the commands) happen inside :func:`main`, so that Ctrl-C
during start-up is handled like Ctrl-C at any later moment. Warnings are printed as one line
each, ``cmsgen: warning: …``.
"""

from __future__ import annotations

import os
import re
import sys
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import argparse

__all__ = ["build_parser", "main"]

#: Exit status of a command whose standard output was closed early (128 + SIGPIPE).
EXIT_PIPE = 141
#: Exit status of an interrupted command (128 + SIGINT).
EXIT_INTERRUPTED = 130
#: Command-line words that are negative values (``-90:90:90``, ``-1e3``, ``-.5``), not options.
_NEGATIVE_VALUE = re.compile(r"-\.?[0-9]")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every sub-command registered.

    Examples
    --------
    >>> build_parser().parse_args(["check", "s.toml"]).file
    's.toml'
    """
    import argparse

    from cmsgen import __version__
    from cmsgen.cli import commands

    class _Parser(argparse.ArgumentParser):
        def error(self, message: str) -> None:  # one line, exit 2, as the contract asks
            self.exit(2, f"{self.prog}: error: {message}\n")

        def _parse_optional(self, arg_string: str):  # type: ignore[override]
            # A word of a minus and a digit is a value, never an option (no cmsgen option
            # begins so): argparse takes only -5 and -.5 for negative numbers, and would
            # read "--angles -90:90:90" or "--fmin -1e3" as an option without its value.
            if _NEGATIVE_VALUE.match(arg_string):
                return None                     # None: a positional word (every Python)
            return super()._parse_optional(arg_string)

    parser = _Parser(prog="cmsgen", description="Component-mode synthesis and symbolic "
                     "model generation for flexible spacecraft.")
    parser.add_argument("--version", action="version", version=f"cmsgen {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of errors")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for module in commands.MODULES:
        module.register(sub)
    return parser


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    text = " ".join(str(message).split())
    try:
        print(f"cmsgen: warning: {text}", file=sys.stderr if file is None else file)
    except OSError:                       # stderr gone: nothing to tell
        pass


def _quiet_stdout() -> None:
    """Point standard output at /dev/null so that the final flush at exit cannot fail again
    (the recipe of the Python documentation, "Note on SIGPIPE")."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def _say(text: str) -> None:
    try:
        print(text, file=sys.stderr)
    except OSError:
        pass


def _run(argv: Sequence[str] | None, state: dict) -> int:
    """Parse and run one command; ``state["debug"]`` tells :func:`main` about ``--debug``."""
    from cmsgen import interrupt

    with interrupt.deferred():  # an interrupt inside a C extension's import: an ImportError
        import numpy  # noqa: F401
        import scipy.linalg
        import scipy.sparse.linalg  # noqa: F401
    from cmsgen.errors import CmsgenError, InputError, ModelError

    parser = build_parser()
    args = parser.parse_args(argv)
    state["debug"] = args.debug
    from cmsgen.cli.common import apply_runtime_options

    try:  # --threads / CMSGEN_THREADS and --quiet, once, before the command runs
        apply_runtime_options(args)
    except InputError as exc:
        parser.exit(2, f"cmsgen: error: {exc}\n")
    try:
        with warnings.catch_warnings():
            if not args.debug:
                warnings.simplefilter("ignore", DeprecationWarning)
                warnings.showwarning = _one_line_warning
            status = int(args.run(args) or 0)
            sys.stdout.flush()            # a closed pipe shows here, not at interpreter exit
            return status
    except (InputError, ModelError) as exc:
        if args.debug:
            raise
        _say(f"cmsgen: error: {' '.join(str(exc).split())}")
        return 2
    except CmsgenError as exc:
        if args.debug:
            raise
        _say(f"cmsgen: {type(exc).__name__}: {' '.join(str(exc).split())}")
        return 1


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``cmsgen`` with ``argv`` (default ``sys.argv[1:]``); return the exit status.

    Ctrl-C is recorded as well as raised (:mod:`cmsgen.interrupt`): whatever a library made
    of its exception, an interrupted command exits 130 and writes nothing after it."""
    from cmsgen import interrupt

    state = {"debug": argv is not None and "--debug" in argv}
    stdout = sys.stdout
    with interrupt.watch():
        sys.stdout = interrupt.GuardedStream(stdout)
        try:
            status = _run(argv, state)
            interrupt.check()                 # an interrupt a library swallowed
            return status
        except KeyboardInterrupt:
            _say("cmsgen: interrupted")
            return EXIT_INTERRUPTED
        except BrokenPipeError:
            _quiet_stdout()
            return EXIT_PIPE
        except SystemExit:
            raise
        except BaseException as exc:  # an internal error: say so, exit 1, traceback with --debug
            if interrupt.interrupted():       # e.g. an ImportError made of the interrupt
                _say("cmsgen: interrupted")
                return EXIT_INTERRUPTED
            if state["debug"]:
                raise
            _say(f"cmsgen: internal error: {type(exc).__name__}: "
                 f"{' '.join(str(exc).split())} (run with --debug for the traceback)")
            return 1
        finally:
            sys.stdout = stdout


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
