"""The connecting thread's scheduling, kept: connecting makes the thread real-time for good.

Connecting (``franky.Robot``, libfranka underneath) sets the thread that connects to
``SCHED_FIFO`` at priority 99 where it can (as root, or with an rtprio limit), even with
``RealtimeConfig.Ignore``, and leaves it so. Every thread and process that thread starts
later inherits the policy. In ``execute`` or the studio that is the thread that then plans
the approach, the studio's workers and whatever they start: on a machine without a
real-time kernel's throttling (``sched_rt_runtime_us`` equal to its period), a real-time
thread planning for seconds holds a core, and a simulator or a browser started from it
starves the rest. Only a motion's control loop needs it, and franky starts that loop's
thread in each motion, inheriting the policy of the thread that moves. So ``connect``
gives the connecting thread its own policy back (``scheduling_kept``), and
``run_motion`` makes the moving thread real-time, as libfranka does, for the motion
alone (``real_time_while``).
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator

__all__ = ["real_time_while", "scheduling_kept"]


@contextlib.contextmanager
def scheduling_kept() -> Iterator[None]:
    """Run the block, then give the calling thread back the policy it had before it.

    Nothing is changed where the platform has no per-thread scheduling policies (the
    ``os.sched_*`` calls are Linux's and some other Unixes'), or where the policy cannot
    be read.
    """
    get, set_ = getattr(os, "sched_getscheduler", None), getattr(os, "sched_setscheduler", None)
    read = getattr(os, "sched_getparam", None)
    if get is None or set_ is None or read is None:
        yield
        return
    try:
        policy, parameters = get(0), read(0)  # 0: the calling thread, on Linux
    except OSError:
        yield
        return
    try:
        yield
    finally:
        with contextlib.suppress(OSError):  # lowering one's own priority is always allowed
            if (get(0), read(0).sched_priority) != (policy, parameters.sched_priority):
                set_(0, policy, parameters)


@contextlib.contextmanager
def real_time_while() -> Iterator[None]:
    """The calling thread real-time for the block, as libfranka sets it; then as before.

    ``SCHED_FIFO`` at its highest priority where the process may (as root, or with an
    rtprio limit), else unchanged, as libfranka goes on without it under
    ``RealtimeConfig.Ignore``. Threads started in the block (a motion's control loop)
    inherit it.
    """
    with scheduling_kept():
        fifo = getattr(os, "SCHED_FIFO", None)
        if fifo is not None:
            with contextlib.suppress(OSError):  # not allowed: libfranka's Ignore goes on too
                highest = os.sched_get_priority_max(fifo)
                os.sched_setscheduler(0, fifo, os.sched_param(highest))
        yield
