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

__all__ = ["attach_negative_values", "build_parser", "main"]

#: Exit status of a command whose standard output was closed early (128 + SIGPIPE).
EXIT_PIPE = 141
#: Exit status of an interrupted command (128 + SIGINT).
EXIT_INTERRUPTED = 130
#: Command-line words that are negative values (``-90:90:90``, ``-1e3``, ``-.5``), not options.
_NEGATIVE_VALUE = re.compile(r"-\.?[0-9]")


def attach_negative_values(argv: Sequence[str]) -> list[str]:
    """``--opt -90:90:90`` as ``--opt=-90:90:90`` (argparse's own form of an option's value).

    argparse takes only ``-5`` and ``-.5`` for negative numbers and reads any other word of a
    minus and a digit (``-90:90:90``, ``-1e3``) as an unknown option; no cmsgen option begins
    so, so such a word after a long option is that option's value.

    Examples
    --------
    >>> attach_negative_values(["sweep", "s.toml", "--angles", "-90:90:90", "--json"])
    ['sweep', 's.toml', '--angles=-90:90:90', '--json']
    """
    out: list[str] = []
    for word in argv:
        if (out and _NEGATIVE_VALUE.match(word) and out[-1].startswith("--")
                and "=" not in out[-1] and out[-1] != "--"):
            out[-1] = f"{out[-1]}={word}"
        else:
            out.append(word)
    return out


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
    args = parser.parse_args(attach_negative_values(sys.argv[1:] if argv is None else argv))
    state["debug"] = args.debug
    from cmsgen.cli.common import apply_runtime_options

    try:  # --threads / CMSGEN_THREADS and --quiet, once, before the command runs
        apply_runtime_options(args)
    except InputError as exc:
        parser.exit(2, f"cmsgen: error: {exc}\n")
    held: list[tuple] = []     # warnings, shown when the command ends (dropped on exit 2)
    try:
        with warnings.catch_warnings():
            if not args.debug:
                warnings.simplefilter("ignore", DeprecationWarning)
                warnings.showwarning = lambda *w, **kw: held.append((w, kw))
            try:
                status = int(args.run(args) or 0)
            except BaseException:
                if not isinstance(sys.exc_info()[1], CmsgenError | KeyboardInterrupt):
                    _show(held)           # an internal error: the warnings before it count
                raise
            _show(held)
            sys.stdout.flush()            # a closed pipe shows here, not at interpreter exit
            return status
    except InputError as exc:
        if args.debug:
            raise
        if exc.key == "path" and exc.file is None:
            exc = InputError(exc.message, key="FILE")   # the API's path: the command's FILE
        _say(f"cmsgen: error: {' '.join(str(exc).split())}")
        return 2
    except CmsgenError as exc:
        if args.debug:
            raise
        file = getattr(args, "file", None)
        where = f"{file}: " if file is not None and str(file) not in str(exc) else ""
        # a solve that failed, or a model error that names no file: the file's fault, if
        # cmsgen check finds one, is the message (exit 2)
        cause = _input_fault(args, exc) if where or not isinstance(exc, ModelError) else None
        if cause is not None:
            _say(f"cmsgen: error: {' '.join(str(cause).split())} (found when the solve failed: "
                 f"{' '.join(str(exc).split())})")
            return 2
        if isinstance(exc, ModelError):
            _say(f"cmsgen: error: {where}{' '.join(str(exc).split())}")
            return 2
        _show(held)
        _say(f"cmsgen: {type(exc).__name__}: {where}{' '.join(str(exc).split())}")
        return 1


def _show(held: list[tuple]) -> None:
    """Print the warnings ``held`` (``showwarning`` arguments), one line each."""
    for w, kw in held:
        _one_line_warning(*w, **kw)
    held.clear()


def _input_fault(args, exc: BaseException) -> BaseException | None:
    """The fault ``cmsgen check`` finds in the file of a command whose solve failed (a
    mechanism, an indefinite or massless model: the input, exit 2), or None (then the failure
    is cmsgen's, exit 1)."""
    from cmsgen.errors import InputError, ModelError, SolverError

    file = getattr(args, "file", None)
    if (not isinstance(exc, SolverError | ModelError) or isinstance(exc, InputError)
            or file is None or args.command == "check"):
        return None
    from cmsgen.api.fe import check

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            check(file, switch_names={"allow_mechanism": "cmsgen check --allow-mechanism",
                                      "allow_indefinite": "cmsgen check --allow-indefinite"})
    except (InputError, ModelError) as fault:
        return fault
    except Exception:
        return None
    return None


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
