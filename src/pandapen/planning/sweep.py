"""Running placement jobs: a local process pool by default, a Dask cluster when asked.

The jobs are ``placement.evaluate``'s tuples: the drawing, the board, the timing and the
plan's options, all small and picklable. A local pool starts ``jobs`` processes (all cores
by default); a Dask scheduler's address (``tcp://HOST:PORT``) sends them to its workers
through ``distributed.Client`` instead. Each process loads its model once
(``placement._models``). The results come back in the jobs' order.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import Any

from pandapen.errors import InvalidParameterError, MissingDependencyError
from pandapen.planning.placement import PlacementRow, evaluate

__all__ = ["run_jobs"]


def run_jobs(
    jobs: Sequence[Any],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> list[PlacementRow]:
    """Evaluate the jobs, in their order.

    Args:
        jobs: ``placement.evaluate``'s jobs.
        workers: Local processes (all cores by default; 1 runs them here, in order).
        scheduler: A Dask scheduler's address; the jobs then run on its cluster.
        progress: Called with (done, total) as results come in.

    Raises:
        InvalidParameterError: On a bad number of workers.
        MissingDependencyError: If a scheduler is given without ``distributed``.
    """
    total = len(jobs)
    tell = progress or (lambda done, total: None)
    if scheduler is not None:
        try:
            from distributed import Client, as_completed
        except ImportError:
            raise MissingDependencyError("distributed", "place", "a Dask cluster") from None
        with Client(scheduler) as client:  # type: ignore[no-untyped-call]
            futures = client.map(evaluate, list(jobs), pure=False)
            index = {future.key: k for k, future in enumerate(futures)}
            results: list[PlacementRow | None] = [None] * total
            finished = as_completed(futures)  # type: ignore[no-untyped-call]
            for done, future in enumerate(finished, start=1):
                results[index[future.key]] = future.result()
                tell(done, total)
            return [r for r in results if r is not None]
    count = (os.cpu_count() or 1) if workers is None else workers
    if count < 1:
        raise InvalidParameterError("jobs", count, "1 or more")
    if count == 1 or total <= 1:
        rows = []
        for done, job in enumerate(jobs, start=1):
            rows.append(evaluate(job))
            tell(done, total)
        return rows
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    from concurrent.futures import as_completed as completed

    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=min(count, total), mp_context=context) as pool:
        submitted = {pool.submit(evaluate, job): k for k, job in enumerate(jobs)}
        ordered: list[PlacementRow | None] = [None] * total
        for done, future in enumerate(completed(submitted), start=1):
            ordered[submitted[future]] = future.result()
            tell(done, total)
    return [r for r in ordered if r is not None]
