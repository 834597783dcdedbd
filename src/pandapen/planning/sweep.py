"""Running planning's independent jobs: here, on a local process pool, or on a Dask cluster.

A job is one argument of a module-level function, small and picklable: a placement's
candidate (``placement_screen.evaluate``: the drawing, the board, the timing and the plan's
options), or one piece of a drawing to time. ``Sweep`` is opened once for a whole
placement or plan: a local pool of ``workers`` processes (all cores by default; forked,
so that they start with the library already imported), or the workers of a Dask
scheduler (``tcp://HOST:PORT``) through ``distributed.Client``. Results come back in the
jobs' order, whoever ran them.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from types import TracebackType
from typing import Any, TypeVar

from pandapen.errors import ConnectionFailedError, InvalidParameterError, MissingDependencyError

__all__ = ["CONNECT_TIMEOUT_S", "Sweep"]

CONNECT_TIMEOUT_S = 10.0
"""How long a Dask scheduler is waited for [s]."""

Job = TypeVar("Job")
Result = TypeVar("Result")


def _scheduler_address(address: str) -> str:
    """``tcp://HOST:PORT`` (or another of Dask's protocols), or a clear error.

    Raises:
        InvalidParameterError: If it is not PROTOCOL://HOST:PORT.
    """
    import re

    if not re.fullmatch(r"(tcp|tls|inproc|ucx|ws|wss)://[^\s:/]+:\d{1,5}", address):
        raise InvalidParameterError(
            "--scheduler", address, "a scheduler's address, tcp://HOST:PORT"
        )
    return address


def _leave_signals() -> None:
    """A worker ignores SIGINT and SIGTERM, which the process that opened the pool handles.

    A terminal's Ctrl-C reaches every process of its group; the opener then shuts the
    pool down, and its workers end with it, without a word of their own.
    """
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)


class Sweep:
    """Where jobs run: ``with Sweep(workers, scheduler) as sweep: sweep.map(function, jobs)``.

    Args:
        workers: Local processes (all cores by default; 1 runs the jobs here, in order).
        scheduler: A Dask scheduler's address; the jobs then run on its cluster.

    Raises:
        InvalidParameterError: On a bad number of workers, or a scheduler that is not an
            address (``tcp://HOST:PORT``).
        MissingDependencyError: If a scheduler is given without ``distributed``.
        ConnectionFailedError: If the scheduler cannot be reached (on entering).
    """

    def __init__(self, workers: int | None = None, scheduler: str | None = None) -> None:
        if scheduler is not None:
            _scheduler_address(scheduler)
        count = (os.cpu_count() or 1) if workers is None else workers
        if count < 1:
            raise InvalidParameterError("jobs", count, "1 or more")
        self.workers, self.scheduler = count, scheduler
        self._client: Any = None
        self._pool: Any = None

    def __enter__(self) -> Sweep:
        if self.scheduler is not None:
            try:
                from distributed import Client
            except ImportError:
                raise MissingDependencyError("distributed", "place", "a Dask cluster") from None
            address = _scheduler_address(self.scheduler)
            try:
                self._client = Client(address, timeout=CONNECT_TIMEOUT_S)  # type: ignore[no-untyped-call]
            except (OSError, TimeoutError) as error:
                reason = str(error).split("\n")[0] or type(error).__name__
                raise ConnectionFailedError("the Dask scheduler", address, reason) from None
        elif self.workers > 1:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            context = multiprocessing.get_context("fork" if os.name == "posix" else "spawn")
            self._pool = ProcessPoolExecutor(
                max_workers=self.workers, mp_context=context, initializer=_leave_signals
            )
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        if self._client is not None:
            self._client.close()
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)

    @property
    def parallel(self) -> bool:
        """Whether the jobs run on other processes (a local pool or a cluster)."""
        return self._client is not None or self._pool is not None

    def map(
        self,
        function: Callable[[Job], Result],
        jobs: Sequence[Job],
        progress: Callable[[int, int], None] | None = None,
    ) -> list[Result]:
        """``function`` of each job, the results in the jobs' order.

        ``function`` must be importable by name where it runs (module level);
        ``progress`` is called with (done, total) as the jobs finish.
        """
        total = len(jobs)
        tell = progress or (lambda done, total: None)
        results: dict[int, Result] = {}
        if self._client is not None:
            from distributed import as_completed

            futures = self._client.map(function, list(jobs), pure=False)
            index = {future.key: k for k, future in enumerate(futures)}
            finished = as_completed(futures)  # type: ignore[no-untyped-call]
            for done, future in enumerate(finished, start=1):
                results[index[future.key]] = future.result()
                tell(done, total)
        elif self._pool is not None and total > 1:
            from concurrent.futures import as_completed as completed

            submitted = {self._pool.submit(function, job): k for k, job in enumerate(jobs)}
            for done, future in enumerate(completed(submitted), start=1):
                results[submitted[future]] = future.result()
                tell(done, total)
        else:
            for done, job in enumerate(jobs, start=1):
                results[done - 1] = function(job)
                tell(done, total)
        return [results[k] for k in range(total)]
