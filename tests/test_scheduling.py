"""The connecting thread's scheduling kept, and a motion's thread real-time for the motion.

Each check runs in a thread of its own, so that pytest's own thread is never changed.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from typing import Any

import pytest

from pandapen.run.scheduling import real_time_while, scheduling_kept

pytestmark = pytest.mark.skipif(
    not hasattr(os, "sched_setscheduler"), reason="no per-thread scheduling policies here"
)


def in_a_thread(function: Callable[[], Any]) -> Any:
    """``function``'s result, called in a new thread (its exception raised here)."""
    outcome: dict[str, Any] = {}

    def run() -> None:
        try:
            outcome["value"] = function()
        except BaseException as error:  # handed to the test's thread
            outcome["error"] = error

    thread = threading.Thread(target=run)
    thread.start()
    thread.join()
    if "error" in outcome:
        raise outcome["error"]
    return outcome["value"]


def fifo_allowed() -> bool:
    def attempt() -> bool:
        try:
            os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(1))
        except OSError:
            return False
        os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
        return True

    return bool(in_a_thread(attempt))


def test_a_policy_changed_in_the_block_is_given_back() -> None:
    def run() -> tuple[int, int, int]:
        before = os.sched_getscheduler(0)
        with scheduling_kept():
            os.sched_setscheduler(0, os.SCHED_BATCH, os.sched_param(0))  # allowed to anyone
            inside = os.sched_getscheduler(0)
        return before, inside, os.sched_getscheduler(0)

    before, inside, after = in_a_thread(run)
    assert inside == os.SCHED_BATCH
    assert after == before


def test_the_block_is_real_time_where_allowed_and_threads_started_in_it_inherit_it() -> None:
    def run() -> tuple[int, int, int, int]:
        seen: list[int] = []
        before = os.sched_getscheduler(0)
        with real_time_while():
            inside = os.sched_getscheduler(0)
            child = threading.Thread(target=lambda: seen.append(os.sched_getscheduler(0)))
            child.start()
            child.join()
        return before, inside, seen[0], os.sched_getscheduler(0)

    before, inside, child, after = in_a_thread(run)
    expected = os.SCHED_FIFO if fifo_allowed() else before
    assert inside == child == expected
    assert after == before


def test_a_failure_in_the_block_still_gives_the_policy_back() -> None:
    def run() -> tuple[int, int]:
        before = os.sched_getscheduler(0)
        with pytest.raises(RuntimeError), real_time_while():
            raise RuntimeError("the motion failed")
        return before, os.sched_getscheduler(0)

    before, after = in_a_thread(run)
    assert after == before
