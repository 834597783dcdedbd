"""How independent jobs are run: in order here, or on whatever pool the caller hands in.

A plan's pieces are independent once their joint path is known: each is timed, and its
samples' rates predicted, on its own, and each sample's pose is computed on its own. The
functions that do so take a ``JobMap``
(``planning.sweep.Sweep.map`` runs the jobs on a local pool or a Dask cluster);
``in_order`` runs them here, one after the other. Either returns the results in the jobs'
order, so that a plan is the same however its pieces were run.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Protocol, TypeVar

__all__ = ["JobMap", "in_order"]

Job = TypeVar("Job")
Result = TypeVar("Result")


class JobMap(Protocol):
    """Runs a module-level function on each job; the results in the jobs' order."""

    def __call__(self, function: Callable[[Job], Result], jobs: Sequence[Job], /) -> list[Result]:
        """``function`` of each job."""
        ...


def in_order(function: Callable[[Job], Result], jobs: Sequence[Job], /) -> list[Result]:
    """``function`` of each job, here, one after the other."""
    return [function(job) for job in jobs]
