"""Where planning's jobs run: results in the jobs' order, workers that leave signals alone."""

from __future__ import annotations

import os
import signal

import pytest

import pandapen as pp
from pandapen.errors import ConnectionFailedError, InvalidParameterError
from pandapen.planning.sweep import Sweep


def square_and_worker(n: int) -> tuple[int, int]:
    """n squared and the process that computed it."""
    return n * n, os.getpid()


def signal_handlers(_: int) -> tuple[object, object]:
    """The worker's SIGINT and SIGTERM handlers."""
    return signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)


def test_a_pool_gives_the_results_in_the_jobs_order_from_other_processes() -> None:
    done: list[tuple[int, int]] = []
    with Sweep(2) as sweep:
        assert sweep.parallel
        found = sweep.map(square_and_worker, list(range(40)), lambda k, n: done.append((k, n)))
    assert [value for value, _ in found] == [n * n for n in range(40)]
    assert os.getpid() not in {worker for _, worker in found}
    assert done == [(k, 40) for k in range(1, 41)]


def test_one_worker_runs_the_jobs_here_in_order() -> None:
    with Sweep(1) as sweep:
        assert not sweep.parallel
        found = sweep.map(square_and_worker, [3, 1, 2])
    assert found == [(9, os.getpid()), (1, os.getpid()), (4, os.getpid())]


def test_workers_leave_sigint_and_sigterm_to_the_process_that_opened_the_pool() -> None:
    mine = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    with Sweep(2) as sweep:
        handlers = sweep.map(signal_handlers, [0, 1])
    assert handlers == [(signal.SIG_IGN, signal.SIG_IGN)] * 2
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == mine


def test_no_workers_is_refused_with_the_valid_range() -> None:
    with pytest.raises(InvalidParameterError, match="1 or more"):
        Sweep(0)


def test_a_plan_on_a_scheduler_not_there_is_refused_before_it_begins() -> None:
    pytest.importorskip("distributed")
    stages: list[str] = []
    with pytest.raises(ConnectionFailedError, match=r"tcp://127\.0\.0\.1:1"):
        pp.plan_drawing(
            pp.text_drawing("I", height_m=0.03), scheduler="tcp://127.0.0.1:1",
            progress=stages.append,
        )  # fmt: skip
    assert stages == []
