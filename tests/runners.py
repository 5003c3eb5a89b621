"""A :class:`~cmsgen.runtime.cluster.Runner` that records what it was asked to run, for tests
that check an API function sends its tasks to the runner it was given."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from cmsgen.runtime.cluster import Pending, Runner


class Recording(Runner):
    """Runs every map, submit and gather on ``inner`` and keeps the label of each map and
    gather in ``labels``; closing it leaves ``inner`` open (a session's cluster)."""

    def __init__(self, inner: Runner) -> None:
        super().__init__(workers=1)
        self.inner = inner
        self.labels: list[str] = []

    @property
    def distributed(self) -> bool:
        return self.inner.distributed

    @property
    def asks_for_processes(self) -> bool:
        return self.inner.asks_for_processes

    def map(self, fn: Callable, tasks: Sequence[Any], *, label: str = "tasks",
            **kw: Any) -> list:
        self.labels.append(label)
        return self.inner.map(fn, tasks, label=label, **kw)

    def open(self, n: int | None = None) -> None:
        self.inner.open(n)

    def submit(self, fn: Callable, *args: Any) -> Pending:
        return self.inner.submit(fn, *args)

    def gather(self, pending: Sequence[Pending], label: str = "tasks") -> list:
        self.labels.append(label)
        return self.inner.gather(pending, label)

    def close(self) -> None:
        pass
