"""A silent Dask client for :mod:`cmsgen.runtime.cluster`: connected to a running scheduler or
to a local cluster of processes started for it, and closed without leftovers.

Silent: Dask's loggers at critical (here, and through ``DASK_LOGGING__DISTRIBUTED`` in the
processes it starts), no dashboard (the scheduler's status routes on a free port of
127.0.0.1, where the local cluster also listens), and the standard error of the local
workers the null device — a Ctrl-C at the terminal reaches every process of the group, and
the workers then stop with nothing printed while cmsgen ends with its one line. What the
workers have to say comes back through Dask (results, errors, warnings). A lost worker
fails its task at once (``allowed-failures`` 0) rather than being retried on another.
"""

from __future__ import annotations

import contextlib
import logging
import os
import socket
import sys
from collections.abc import Iterator
from typing import Any

from cmsgen.errors import ClusterError, InputError

__all__ = ["CONNECT_S", "SCHEMES", "check_address", "close", "connect", "lost_worker",
           "start_local", "worker_environ"]

CONNECT_S = 10              # seconds to wait for a scheduler that does not answer
#: The address schemes of Dask's comms cmsgen connects by, ``SCHEME://HOST:PORT`` (``tcp``
#: when none is written); ``tls`` and ``wss`` need Dask's TLS configuration
#: (``distributed.comm.tls.*``). Dask's ``inproc://`` names a scheduler inside one process.
SCHEMES = ("tcp", "tls", "ws", "wss")


def _quiet_dask() -> None:
    os.environ.setdefault("DASK_LOGGING__DISTRIBUTED", "critical")
    import dask

    dask.config.set({"distributed.scheduler.allowed-failures": 0})
    for name in ("distributed", "tornado", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL)


@contextlib.contextmanager
def _quiet_children() -> Iterator[None]:
    """Standard error of the processes started inside the block is the null device."""
    sys.stderr.flush()
    saved, null = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(null)


def _why(exc: BaseException) -> str:
    return " ".join(str(exc).split()) or type(exc).__name__


def check_address(address: str, where: str = "scheduler") -> str:
    """``address`` (stripped) if it is a scheduler address: ``[SCHEME://]HOST:PORT`` with
    SCHEME one of :data:`SCHEMES` (default ``tcp``) and PORT in 1 … 65535 (IPv6 hosts in
    brackets); else an :class:`InputError` on ``where`` — before any client is made (Dask
    itself would retry for seconds and fail with a ``ValueError``).

    Examples
    --------
    >>> check_address(" tcp://10.0.0.2:8786 "), check_address("[::1]:8786")
    ('tcp://10.0.0.2:8786', '[::1]:8786')
    >>> check_address("bogus", "--scheduler")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: --scheduler: 'bogus' is not of the form tcp://HOST:PORT: no port \
(a Dask scheduler address; HOST:PORT and the schemes tls, ws, wss work too)
    """
    text = address.strip()
    scheme, sep, location = text.partition("://")
    if not sep:
        scheme, location = "tcp", text
    if scheme == "inproc":
        why = "an inproc:// scheduler lives inside one process; give its tcp:// address"
    elif scheme not in SCHEMES:
        why = f"unknown scheme {scheme!r}"
    else:
        host, colon, port = location.rpartition(":")
        bracketed = host.startswith("[") and host.endswith("]")
        if not colon:
            why = "no port"
        elif ":" in host and not bracketed:
            why = "an IPv6 host goes in brackets, e.g. [::1]:8786"
        elif not host.strip("[]") or any(c in host for c in " /?#@"):
            why = f"bad host {host!r}"
        elif not (port.isascii() and port.isdigit() and 1 <= int(port) <= 65535):
            why = f"the port must be an integer in 1 … 65535, got {port!r}"
        else:
            return text
    raise InputError(f"{address!r} is not of the form tcp://HOST:PORT: {why} (a Dask scheduler "
                     f"address; HOST:PORT and the schemes {', '.join(SCHEMES[1:])} work too)",
                     key=where)


def connect(address: str, where: str = "scheduler") -> Any:
    """A client of the Dask scheduler at ``address``; an :class:`InputError` on ``where``
    when it is not an address (:func:`check_address`) or cannot be reached.

    Examples
    --------
    >>> connect("tcp://nohost", "scheduler")
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: scheduler: 'tcp://nohost' is not of the form tcp://HOST:PORT: \
no port (a Dask scheduler address; HOST:PORT and the schemes tls, ws, wss work too)
    """
    address = check_address(address, where)
    scheme, sep, location = address.partition("://")
    host, _, port = (location if sep else address).rpartition(":")
    try:
        # refused at once here; Dask would retry, and a failed Client prints at exit
        socket.create_connection((host.strip("[]"), int(port)), timeout=CONNECT_S).close()
        _quiet_dask()
        from distributed import Client
        from distributed.security import Security

        if scheme in ("tls", "wss") and Security().get_connection_args("client")[
                "ssl_context"] is None:
            raise InputError(f"{address!r}: a {scheme}:// scheduler needs Dask's TLS "
                             "configuration (distributed.comm.tls.ca-file, "
                             "distributed.comm.tls.client.cert), which is not set", key=where)
        return Client(address, timeout=CONNECT_S, set_as_default=False)
    except (OSError, TimeoutError) as exc:
        raise InputError(f"cannot reach the Dask scheduler {address!r}: {_why(exc)}",
                         key=where) from None
    except InputError:
        raise
    except ValueError as exc:                 # what Dask refuses that check_address let by
        raise InputError(f"{address!r} is not a Dask scheduler address Dask accepts: "
                         f"{_why(exc)}", key=where) from None


def worker_environ(blas_threads: int) -> dict[str, str | None]:
    """The environment a local worker process is started with: Dask's own
    (``distributed.nanny.pre-spawn-environ``) with the BLAS/OpenMP pools at
    ``blas_threads`` (they are sized when the libraries load, before any task runs) and
    without ``MALLOC_TRIM_THRESHOLD_``: glibc then keeps its dynamic mmap threshold, as in
    the cmsgen process, instead of mapping and zeroing every array of 128 KiB or more anew —
    which made a component reduction 1.3 times slower on a worker (docs/performance.md).
    The tasks return their freed heap to the OS themselves (:func:`cmsgen.memory.
    release_freed`).

    Examples
    --------
    >>> env = worker_environ(2)
    >>> env["OPENBLAS_NUM_THREADS"], env["MALLOC_TRIM_THRESHOLD_"] is None
    ('2', True)
    """
    import dask

    env: dict[str, str | None] = dict(dask.config.get("distributed.nanny.pre-spawn-environ",
                                                      {}))
    env["MALLOC_TRIM_THRESHOLD_"] = None          # None: unset (Dask's convention)
    for name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        env[name] = str(blas_threads)
    return env


def start_local(n: int, blas_threads: int = 1) -> tuple[Any, Any]:
    """A local cluster of ``n`` worker processes (one task at a time each, no memory limit,
    :func:`worker_environ`) and its client; a :class:`ClusterError` if it cannot start."""
    _quiet_dask()
    import dask
    from distributed import Client, LocalCluster
    from distributed.deploy.spec import SpecCluster

    before = set(SpecCluster._instances)
    cluster = None
    environ = {"distributed.nanny.pre-spawn-environ": worker_environ(blas_threads)}
    try:
        with _quiet_children(), dask.config.set(environ):   # read as the nannies start
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                   host="127.0.0.1", dashboard_address=None,
                                   silence_logs=logging.CRITICAL, memory_limit=0,
                                   # its status routes on a free local port, not 8787
                                   scheduler_kwargs={"dashboard_address": "127.0.0.1:0"})
            return cluster, Client(cluster, set_as_default=False)
    except BaseException as exc:
        # also Ctrl-C while it starts: close what was started, leave nothing for Dask's
        # own clean-up at exit (which would print)
        for c in set(SpecCluster._instances) - before:
            close(None, c)
        if isinstance(exc, OSError | TimeoutError):
            raise ClusterError(f"cannot start a local Dask cluster of {n} processes: "
                               f"{_why(exc)}") from None
        if isinstance(exc, RuntimeError):        # e.g. a worker that could not start
            raise ClusterError(f"cannot start a local Dask cluster of {n} processes: "
                               f"{_why(exc)} (a Python script that starts one must guard "
                               'its work with `if __name__ == "__main__":`)') from None
        raise


def close(client: Any, cluster: Any) -> None:
    """Close ``client`` and ``cluster`` (either may be None), whatever state they are in."""
    with contextlib.suppress(Exception):
        if client is not None:
            client.close(timeout=5)
    if cluster is not None:
        from distributed.deploy.spec import SpecCluster

        with contextlib.suppress(Exception):
            cluster.close(timeout=5)
        SpecCluster._instances.discard(cluster)       # closed or not: no second try at exit


def lost_worker() -> tuple[type[BaseException], ...]:
    """Exceptions that mean a worker or the scheduler went away (not a task's own error).

    Examples
    --------
    >>> any(t.__name__ == "KilledWorker" for t in lost_worker())
    True
    """
    from concurrent.futures import CancelledError

    from distributed.comm.core import CommClosedError
    from distributed.scheduler import KilledWorker

    return (KilledWorker, CommClosedError, CancelledError)
