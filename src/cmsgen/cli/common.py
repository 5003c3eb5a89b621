"""Options every computing command shares: ``--threads N`` and ``--quiet``; and, where
components are reduced, ``--workers N`` and ``--scheduler ADDRESS``.

Each command's ``register()`` calls :func:`add_runtime_options` (and
:func:`add_cluster_options`); :func:`cmsgen.cli.main.main` calls
:func:`apply_runtime_options` once, before running the command; a command passes
:func:`cluster_arguments` to the API inside ``flag_keys(CLUSTER_FLAGS)``.
"""

from __future__ import annotations

import argparse

from cmsgen.cli.flags import flag_keys
from cmsgen.fe import solvers
from cmsgen.runtime import options, progress, threads

__all__ = ["CLUSTER_FLAGS", "add_cluster_options", "add_runtime_options",
           "apply_runtime_options", "cluster_arguments"]

#: The flags of the API's ``workers`` and ``scheduler`` (keys of their input errors).
CLUSTER_FLAGS = {"workers": "--workers", "scheduler": "--scheduler"}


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
    with flag_keys({"threads": "--threads"}):
        threads.configure(getattr(args, "threads", None))
    solvers.requested()
    progress.enable(not getattr(args, "quiet", False))


def add_cluster_options(parser: argparse.ArgumentParser) -> None:
    """Add ``--workers N`` and ``--scheduler ADDRESS`` to a sub-command's parser.

    Examples
    --------
    >>> p = argparse.ArgumentParser()
    >>> add_cluster_options(p)
    >>> p.parse_args(["--workers", "2"])
    Namespace(workers='2', scheduler=None)
    """
    parser.add_argument("--workers", default=None, metavar="N",
                        help="processes for the component reductions, sweep angles and "
                             "frequency blocks: 1 runs them in this process; default: in "
                             "this process unless the work besides its largest task is large "
                             "(about 200,000 FE DOFs of distinct components), then one per "
                             "core")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help=f"run those tasks on this Dask scheduler (tcp://HOST:PORT; "
                             f"environment {options.ENV})")


def cluster_arguments(args: argparse.Namespace) -> dict:
    """``workers`` and ``scheduler`` keywords of the API from ``--workers`` and
    ``--scheduler`` (a bad count is an :class:`~cmsgen.errors.InputError` on ``--workers``).

    Examples
    --------
    >>> cluster_arguments(argparse.Namespace(workers="2", scheduler=None))
    {'workers': 2, 'scheduler': None}
    """
    return {"workers": options.parse_workers(args.workers, "--workers"),
            "scheduler": args.scheduler}
