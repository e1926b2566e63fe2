"""Where independent jobs run: in this process, on a pool of worker processes, or on Dask.

One engine for every embarrassingly parallel part of a run (the design stage's candidate
evaluations, the trials of a batch). The numerics never see it: they take a ``map_fn`` (a
callable with the signature of `map`, returning a list in the order of the items), and the
pipeline passes `JobRunner.map`. Results never depend on the number of workers: each job is a
pure function of its item, and the results come back in the items' order.

``workers == 1`` and no scheduler runs the jobs in this process, one after another. ``workers >
1`` starts a `concurrent.futures.ProcessPoolExecutor` at the first map of two jobs or more
(``spawn`` start method: no state is inherited from the parent, so a job sees exactly what a
fresh process sees; a run that maps nothing, e.g. a cached one, starts no process).
`JobRunner.thread_map` runs jobs that release the GIL (the slope map's two directions: the
integrator is compiled ``nogil``) in up to ``workers`` threads of this process instead: no
spawn, no re-import. ``scheduler`` is the
address of a Dask ``distributed`` scheduler (``tcp://host:8786``) or a `distributed.Client`-like
object, and the jobs are sent there.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, TypeVar

from pipeline.errors import PipelineError

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    """Return the CPUs this process may use (at least 1): the default of ``--workers``."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not Linux
        return max(1, os.cpu_count() or 1)


@dataclass(kw_only=True)
class JobRunner:
    """Runs independent jobs in order-preserving batches; use as a context manager.

    Parameters
    ----------
    workers : int
        Worker processes (1: in this process).
    scheduler : str or object, optional
        A Dask distributed scheduler address, or a ready ``distributed.Client``.
    connect_timeout_s : float
        How long to try to reach a scheduler given by address.
    """

    workers: int = 1
    scheduler: Any = None
    connect_timeout_s: float = 10.0
    _pool: ProcessPoolExecutor | None = field(default=None, init=False, repr=False)
    _client: Any = field(default=None, init=False, repr=False)
    _own_client: bool = field(default=False, init=False, repr=False)

    def __post_init__(self) -> None:
        if self.workers < 1:
            raise PipelineError(f"--workers must be at least 1 (got {self.workers})")

    @property
    def description(self) -> str:
        """Where the jobs run, in words (for the report and the logs)."""
        if self.scheduler is not None:
            return f"dask scheduler {self._address()}"
        return "this process" if self.workers == 1 else f"{self.workers} worker processes"

    def _address(self) -> str:
        return self.scheduler if isinstance(self.scheduler, str) else str(
            getattr(self.scheduler, "scheduler", self.scheduler)
        )

    def __enter__(self) -> JobRunner:
        """Start the pool or connect to the scheduler."""
        if self.scheduler is not None:
            self._client = connect_dask(self.scheduler, self.connect_timeout_s)
            self._own_client = isinstance(self.scheduler, str)
        return self

    def __exit__(self, *exc: object) -> None:
        """Stop the pool, or close the connection this runner opened."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        if self._client is not None and self._own_client:
            self._client.close()
        self._client = None

    def map(self, fn: Callable[[T], R], items: Iterable[T]) -> list[R]:
        """Return ``[fn(item) for item in items]``, computed where this runner runs jobs."""
        batch = list(items)
        if self._client is not None:
            futures = self._client.map(fn, batch, pure=False)
            return list(self._client.gather(futures))
        if self.workers > 1 and len(batch) > 1:
            if self._pool is None:
                context = multiprocessing.get_context("spawn")
                self._pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=context)
            return list(self._pool.map(fn, batch))
        return [fn(item) for item in batch]

    def thread_map(self, fn: Callable[[T], R], items: Iterable[T]) -> list[R]:
        """Return ``[fn(item) for item in items]`` from up to ``workers`` threads of this process.

        For jobs that release the GIL; in turn with one worker. Same results as `map`.
        """
        batch = list(items)
        if self.workers == 1 or len(batch) < 2:
            return [fn(item) for item in batch]
        with ThreadPoolExecutor(max_workers=min(self.workers, len(batch))) as pool:
            return list(pool.map(fn, batch))


def connect_dask(scheduler: Any, timeout_s: float = 10.0) -> Any:
    """Return a ``distributed.Client`` for an address, or ``scheduler`` itself if it is one."""
    if not isinstance(scheduler, str):
        return scheduler
    try:
        from distributed import Client
    except ImportError as error:  # pragma: no cover - distributed is a dependency
        raise PipelineError("--scheduler needs the 'distributed' package") from error
    try:
        return Client(scheduler, timeout=f"{timeout_s}s")
    except (OSError, TimeoutError) as error:
        raise PipelineError(f"--scheduler {scheduler}: cannot connect ({error})") from error


@contextmanager
def job_runner(workers: int = 1, scheduler: Any = None) -> Iterator[JobRunner]:
    """Open a `JobRunner` for a ``with`` block."""
    with JobRunner(workers=workers, scheduler=scheduler) as runner:
        yield runner
