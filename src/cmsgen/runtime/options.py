"""The options of where cmsgen's tasks run: a worker count and a Dask scheduler address.

``workers`` (``--workers``): an integer from 1 (in this process) to
``MAX_WORKERS_PER_CORE`` × the cores this process may use, or None (automatic:
:class:`~cmsgen.runtime.cluster.Runner` decides from the work); ``scheduler``
(``--scheduler``, else the environment variable ``CMSGEN_SCHEDULER``): a running Dask
scheduler's address.
"""

from __future__ import annotations

import os
from collections.abc import Mapping

from cmsgen.errors import InputError
from cmsgen.runtime import threads

__all__ = ["ENV", "MAX_WORKERS_PER_CORE", "parse_workers", "resolve_scheduler"]

ENV = "CMSGEN_SCHEDULER"


#: Local worker processes allowed per core (``workers`` above it is refused: 100,000 hung).
MAX_WORKERS_PER_CORE = 4


def parse_workers(value: int | str | None, where: str = "workers") -> int | None:
    """A worker count (an integer from 1 to ``MAX_WORKERS_PER_CORE`` × the cores), or None
    (automatic) for None.

    Examples
    --------
    >>> parse_workers("2"), parse_workers(None)
    (2, None)
    >>> parse_workers(0)
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: workers: must be an integer >= 1 (1: in this process), got '0'
    """
    if value is None:
        return None
    text = str(value).strip()
    if not (text.isascii() and text.isdigit()) or int(text) < 1:
        raise InputError(f"must be an integer >= 1 (1: in this process), got {str(value)!r}",
                         key=where)
    most = MAX_WORKERS_PER_CORE * threads.cores()
    if int(text) > most:
        raise InputError(f"must be at most {most} ({MAX_WORKERS_PER_CORE} × the "
                         f"{threads.cores()} cores this process may use: more local worker "
                         f"processes only compete for them; a Dask scheduler spreads work "
                         f"over machines), got {text}", key=where)
    return int(text)


def resolve_scheduler(option: str | None, environ: Mapping[str, str] | None = None
                      ) -> str | None:
    """The scheduler address: ``option`` if given, else ``CMSGEN_SCHEDULER``, else None.

    Examples
    --------
    >>> resolve_scheduler(None, {"CMSGEN_SCHEDULER": "tcp://10.0.0.2:8786"})
    'tcp://10.0.0.2:8786'
    >>> resolve_scheduler("", {}) is None
    True
    """
    env = os.environ if environ is None else environ
    text = option if option is not None else env.get(ENV, "")
    return text.strip() or None
