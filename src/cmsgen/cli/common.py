"""Options every computing command shares: ``--threads N`` and ``--quiet``.

Each command's ``register()`` calls :func:`add_runtime_options`; :func:`cmsgen.cli.main.main`
calls :func:`apply_runtime_options` once, before running the command.
"""

from __future__ import annotations

import argparse

from cmsgen.fe import solvers
from cmsgen.runtime import progress, threads

__all__ = ["add_runtime_options", "apply_runtime_options"]


def add_runtime_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--threads N`` and ``--quiet`` to a sub-command's parser.

    Examples
    --------
    >>> p = argparse.ArgumentParser()
    >>> add_runtime_options(p)
    >>> p.parse_args(["--threads", "2", "--quiet"])
    Namespace(threads='2', quiet=True)
    """
    parser.add_argument("--threads", default=None, metavar="N",
                        help=f"threads for large dense work and parallel solves (environment "
                             f"{threads.ENV}; default: the number of cores); small dense "
                             "work always runs on one")
    parser.add_argument("--quiet", action="store_true",
                        help="no progress display on standard error")


def apply_runtime_options(args: argparse.Namespace) -> None:
    """Configure the thread pools and the progress display from ``args`` (``--threads`` beats
    ``CMSGEN_THREADS``; an invalid value is an :class:`~cmsgen.errors.InputError`), and check
    the sparse solver ``CMSGEN_SOLVER`` asks for (:func:`cmsgen.fe.solvers.requested`).

    Examples
    --------
    >>> apply_runtime_options(argparse.Namespace(threads="1", quiet=True))
    >>> threads.count()
    1
    >>> _ = threads.configure(None)
    """
    threads.configure(getattr(args, "threads", None))
    solvers.requested()
    progress.enable(not getattr(args, "quiet", False))
