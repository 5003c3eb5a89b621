"""Where cmsgen's independent tasks run: in this process, on a local cluster of processes, or
on an existing Dask scheduler (``dask.distributed``).

A :class:`Runner` maps one function over a list of tasks and returns the results in the
order of the tasks, whichever worker ran which task and in whatever order they finished, so
that a result never depends on the worker count. Where it runs:

* ``scheduler`` (``CMSGEN_SCHEDULER`` when not given; both options are read by
  :mod:`cmsgen.runtime.options`): a running Dask scheduler (``tcp://HOST:PORT``); its
  workers must import the same cmsgen and read the same files;
* ``workers = 1``: serially, in this process (no cluster, no extra process);
* ``workers = N ≥ 2``: a ``LocalCluster`` of N processes, started at the first map and closed
  with the runner;
* ``workers`` not given (automatic): serially unless the tasks of one map, all but the
  largest, factorise at least ``AUTO_WORK`` DOFs (the work that other processes can take
  off the longest task; a component reduction of n DOFs counts ``REDUCTION_WORK · n``, a
  sparse FRF frequency n) and there are two cores; then a ``LocalCluster`` of
  ``min(cores, tasks)`` processes. A cluster costs 1–3 s to start (docs/performance.md):
  small models, or one large component with small ones, do not repay it.

Besides :meth:`Runner.map`, :meth:`Runner.submit` and :meth:`Runner.gather` run tasks that
depend on earlier ones where those ones' results are (the synthesis on workers,
:mod:`cmsgen.synthesis.distributed`: a component's FE model stays on the worker that built
it).

Each task limits its BLAS threads (:mod:`cmsgen.runtime.threads`) to the thread count the
user gave, else to ``max(1, cores // workers)`` of its host: workers × threads ≤ cores.
Dask's logging and dashboard are off. A task's error reaches the caller as raised, its warnings are
re-issued here in task order; a lost worker is a :class:`~cmsgen.errors.ClusterError`, an
unreachable scheduler an :class:`~cmsgen.errors.InputError`.
"""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any

from cmsgen.errors import ClusterError, InputError
from cmsgen.memory import release_freed
from cmsgen.runtime import dask_client, threads
from cmsgen.runtime.options import ENV, parse_workers, resolve_scheduler
from cmsgen.runtime.progress import progress

__all__ = ["AUTO_WORK", "REDUCTION_WORK", "Pending", "Runner", "open_runner"]

AUTO_WORK = 2_000_000       # factorised DOFs off the longest task that repay a local cluster
REDUCTION_WORK = 10         # a reduction: a factorisation and some 10 Lanczos solves of it


def _task(fn: Callable, n_threads: int | Mapping[str, int], *args: Any,
          staged: tuple[int, ...] = ()) -> tuple[Any, list]:
    """Run ``fn(*args)`` on a worker with its BLAS threads limited (module docstring); return
    its result and the warnings it issued (category, message), for the caller to re-issue.
    The arguments at positions ``staged`` are results of earlier tasks (their pairs): the
    task gets their result."""
    if not isinstance(n_threads, int):            # per host: look up this worker's host
        from distributed import get_worker

        host = get_worker().address.rsplit(":", 1)[0]
        n_threads = n_threads.get(host, 1)
    threads.configure(n_threads)
    args = tuple(a[0] if k in staged else a for k, a in enumerate(args))
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        out = fn(*args)
    release_freed()                               # the task's heap back to the OS
    return out, [(w.category, str(w.message)) for w in seen]


class Pending:
    """A task submitted to the cluster (:meth:`Runner.submit`): its result stays on the
    worker that computed it until :meth:`Runner.gather` or another task takes it."""

    def __init__(self, future: Any) -> None:
        self.future = future

    def release(self) -> None:
        """Let the worker drop the result."""
        self.future.release()


class Runner:
    """Maps tasks over this process or a Dask cluster (module docstring).

    Parameters
    ----------
    workers : int, optional
        1: in this process; N ≥ 2: a local cluster of N processes; None: automatic.
    scheduler : str, optional
        Address of a running Dask scheduler (beats ``workers``); a malformed one is an
        :class:`~cmsgen.errors.InputError` here (:func:`~cmsgen.runtime.dask_client.
        check_address`), an unreachable one at the first map.
    where : str
        The key of input errors about the scheduler (the option or ``CMSGEN_SCHEDULER``).

    Examples
    --------
    >>> with Runner(workers=1) as run:
    ...     run.map(pow, [2, 3], shared=(10,))      # pow(10, 2), pow(10, 3)
    [100, 1000]
    """

    def __init__(self, workers: int | None = None, scheduler: str | None = None,
                 where: str = "scheduler") -> None:
        self.workers = parse_workers(workers)
        # a malformed address is refused here, before any work (connected at the first map)
        self.scheduler = (None if scheduler is None
                          else dask_client.check_address(scheduler, where))
        self.where = where                    # the key of errors about the scheduler
        self._cluster = None
        self._client = None
        self._n_threads: int | dict[str, int] | None = None

    @property
    def distributed(self) -> bool:
        """Whether a Dask client is open (tasks run in other processes)."""
        return self._client is not None

    @property
    def asks_for_processes(self) -> bool:
        """Whether tasks are meant for other processes whatever their size: ``workers`` ≥ 2
        or a scheduler was given (or a client is open already)."""
        return (self.scheduler is not None or (self.workers or 0) >= 2
                or self._client is not None)

    def wants_processes(self, work: Sequence[float] | None) -> bool:
        """Whether tasks of ``work`` (as for :meth:`map`; None: unknown) go to other
        processes: asked for (:attr:`asks_for_processes`), or automatic and the work large
        enough (module docstring); unknown work stays here."""
        if self.asks_for_processes:
            return True
        return work is not None and len(work) > 0 and self._wants_cluster(work) != 0

    def _wants_cluster(self, work: Sequence[float]) -> int:
        """Processes a map of tasks of ``work`` wants (-1: the scheduler's; 0: none, run
        serially here)."""
        if self.scheduler is not None:
            return -1
        if self.workers is not None:
            return self.workers if self.workers >= 2 else 0
        n = min(threads.cores(), len(work))
        return n if n >= 2 and sum(work) - max(work) >= AUTO_WORK else 0

    def _open(self, n: int) -> None:
        if n < 0:
            self._client = dask_client.connect(self.scheduler, self.where)
        else:
            given = threads.explicit()
            self._n_threads = given if given is not None else max(1, threads.cores() // n)
            self._cluster, self._client = dask_client.start_local(n, self._n_threads)

    def _threads(self) -> int | dict[str, int]:
        """BLAS threads of each task: fixed when a local cluster opens; on a scheduler's
        workers, per host, from the workers it has now."""
        if self._cluster is not None:
            return self._n_threads
        given = threads.explicit()
        if given is not None:
            return given
        hosts: dict[str, int] = {}
        for addr in self._client.scheduler_info(n_workers=-1)["workers"]:
            host = addr.rsplit(":", 1)[0]
            hosts[host] = hosts.get(host, 0) + 1
        # a host's cores are known on the host only; the local machine's stand for them
        return {h: max(1, threads.cores() // n) for h, n in hosts.items()}

    def map(self, fn: Callable, tasks: Sequence[Any], *, shared: Sequence[Any] = (),
            work: Sequence[float] = (), label: str = "tasks", local: Callable | None = None
            ) -> list:
        """``[fn(*shared, t) for t in tasks]``, in the order of ``tasks``.

        ``shared`` arguments are sent once to every worker; ``work`` (factorised DOFs of each
        task; none: 0) decides the automatic mode; ``label`` names the progress display;
        ``local(t)``, if given, replaces ``fn(*shared, t)`` when the tasks run in this process
        (it may use what this process already holds, and must give the same result).
        """
        tasks = list(tasks)
        work = list(work) if len(work) else [0.0] * len(tasks)
        n = self._wants_cluster(work) if tasks else 0
        if n and self._client is None:
            self._open(n)
        if not n:
            def here(t):
                return fn(*shared, t) if local is None else local(t)

            return [here(t) for t in progress(tasks, label, len(tasks))]
        n_threads = self._threads()
        try:
            held = [self._client.scatter(a, broadcast=True, hash=False) for a in shared]
        except dask_client.lost_worker() as exc:
            raise ClusterError(f"{label}: a Dask worker was lost: {type(exc).__name__}: "
                               f"{' '.join(str(exc).split())}") from None
        return self.gather([Pending(self._client.submit(_task, fn, n_threads, *held, t,
                                                        pure=False)) for t in tasks], label)

    def open(self, n: int | None = None) -> None:
        """Open the cluster now (``n`` local processes; default: the worker count asked, or
        the machine's cores), for :meth:`submit`."""
        if self._client is None:
            n = n or (-1 if self.scheduler is not None else self.workers or threads.cores())
            self._open(n)

    def submit(self, fn: Callable, *args: Any) -> Pending:
        """``fn(*args)`` as a task of the open cluster (:meth:`open`); an argument that is a
        :class:`Pending` is passed as its result, and the task runs where that result is
        (Dask's data locality): a task on a component's FE model runs on the worker that
        built it, and the model never travels."""
        staged = tuple(k for k, a in enumerate(args) if isinstance(a, Pending))
        plain = tuple(a.future if isinstance(a, Pending) else a for a in args)
        if self._n_threads is None:
            self._n_threads = self._threads()
        return Pending(self._client.submit(_task, fn, self._n_threads, *plain, staged=staged,
                                           pure=False))

    def gather(self, pending: Sequence[Pending], label: str = "tasks") -> list:
        """The results of ``pending`` tasks in their order, their warnings re-issued here
        in that order; a lost worker is a :class:`~cmsgen.errors.ClusterError`."""
        from distributed import as_completed

        futures = [p.future for p in pending]
        try:
            for _ in progress(as_completed(futures, loop=self._client.loop), label,
                              len(futures)):
                pass
            done = self._client.gather(futures)
        except dask_client.lost_worker() as exc:
            raise ClusterError(f"{label}: a Dask worker was lost: {type(exc).__name__}: "
                               f"{' '.join(str(exc).split())}") from None
        for _, seen in done:                          # in task order: deterministic
            for category, message in seen:
                warnings.warn(message, category, stacklevel=2)
        return [out for out, _ in done]

    def close(self) -> None:
        """Close the client and the local cluster (if any)."""
        client, cluster = self._client, self._cluster
        self._client = self._cluster = self._n_threads = None
        dask_client.close(client, cluster)

    def __enter__(self) -> Runner:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


@contextlib.contextmanager
def open_runner(workers: int | str | Runner | None = None, scheduler: str | None = None
                ) -> Iterator[Runner]:
    """A :class:`Runner` for ``workers`` and ``scheduler``, closed at the end of the block; a
    given Runner is used as it is (and left open).

    ``scheduler`` None means ``CMSGEN_SCHEDULER`` unless ``workers`` is given; giving both
    is an :class:`~cmsgen.errors.InputError` (the scheduler's workers run the tasks).

    Examples
    --------
    >>> with open_runner(1) as run:
    ...     run.map(abs, [-1, 2]), run.distributed
    ([1, 2], False)
    >>> with open_runner(2, "tcp://127.0.0.1:8786"):
    ...     pass
    Traceback (most recent call last):
    ...
    cmsgen.errors.InputError: workers: give a worker count or a scheduler, not both
    """
    if isinstance(workers, Runner):
        yield workers
        return
    n = parse_workers(workers)
    if n is not None and scheduler is not None and scheduler.strip():
        raise InputError("give a worker count or a scheduler, not both", key="workers")
    given = scheduler is not None and bool(scheduler.strip())
    run = Runner(n, resolve_scheduler(scheduler) if n is None else None,
                 "scheduler" if given else ENV)
    try:
        yield run
    finally:
        run.close()
