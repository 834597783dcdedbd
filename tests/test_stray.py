"""The guard on a played motion: past the limit the arm is held where it is and stopped once."""

from __future__ import annotations

import threading

import numpy as np

from pandapen.run.stray import STRAY_LIMIT_RAD, StrayGuard


class _Stops:
    """A robot's ``stop`` that counts its calls."""

    def __init__(self) -> None:
        self.calls = 0
        self.called = threading.Event()

    def __call__(self) -> None:
        self.calls += 1
        self.called.set()


def test_an_arm_that_follows_within_the_limit_is_left_alone() -> None:
    stops = _Stops()
    guard = StrayGuard(stops)
    reference = np.linspace(-1.0, 1.0, 7)
    for k in range(100):
        lag = (STRAY_LIMIT_RAD - 1e-9) * np.sin(0.1 * k) * np.eye(7)[k % 7]
        assert guard.watch(0.001 * k, reference + lag, reference) is None
    assert guard.stray is None
    assert not stops.called.wait(0.05)


def test_the_first_cycle_past_the_limit_holds_the_arm_there_and_stops_it_once() -> None:
    stops = _Stops()
    guard = StrayGuard(stops)
    reference = np.zeros(7)
    measured = np.zeros(7)
    measured[2] = -(STRAY_LIMIT_RAD + 0.01)
    measured[0] = 0.05
    held = guard.watch(1.25, measured, reference)
    assert held is not None
    np.testing.assert_allclose(held, measured, rtol=0.0, atol=0.0)
    assert guard.stray is not None
    assert guard.stray.joint == 3
    np.testing.assert_allclose(guard.stray.by_rad, STRAY_LIMIT_RAD + 0.01, rtol=1e-12)
    # Later cycles keep the hold, wherever the arm and the plan's references go.
    later = guard.watch(1.3, np.ones(7), np.full(7, 5.0))
    assert later is not None
    np.testing.assert_allclose(later, measured, rtol=0.0, atol=0.0)
    assert stops.called.wait(5.0)
    assert stops.calls == 1
    assert str(guard.stray) == (
        "the arm strayed 0.110 rad from its reference (joint 3, 1.250 s into the motion): "
        "held there and stopped"
    )


def test_a_stop_that_fails_leaves_the_hold_in_place() -> None:
    def broken() -> None:
        raise RuntimeError("no motion running")

    guard = StrayGuard(broken, limit_rad=0.01)
    held = guard.watch(0.0, np.full(7, 0.02), np.zeros(7))
    assert held is not None
    np.testing.assert_allclose(held, np.full(7, 0.02), rtol=0.0, atol=0.0)
    assert guard.stray is not None
    assert guard.stray.joint == 1


def test_a_released_guard_holds_no_robot_and_sends_no_stop() -> None:
    import gc
    import weakref

    stops = _Stops()
    guard = StrayGuard(stops)
    let_go = weakref.ref(stops)
    guard.release()
    del stops
    gc.collect()
    assert let_go() is None
    # A stray after the motion's end holds the reference and tells nobody.
    assert guard.watch(0.0, np.ones(7), np.zeros(7)) is not None


def test_a_simulated_arm_told_to_jump_is_held_near_where_it_was_and_stopped() -> None:
    """On franky-sim: a reference that leaps 0.3 rad in 5 ms on joint 1 (no arm follows it)."""
    import gc
    import weakref

    from conftest import move_arm_to
    from pandapen.run.execution import connect
    from pandapen.run.playback import follow
    from test_execute import simulated_robot

    host = simulated_robot()
    start = move_arm_to(host, (0.0, -0.7854, 0.0, -2.3562, 0.0, 1.5708, 0.7854))
    leap = np.zeros((400, 7))
    leap[:, 0] = 0.3 * np.clip(np.arange(400) / 5.0, 0.0, 1.0)
    robot = connect(host, 0.5, ignore_realtime_kernel=True)
    stopped = follow(robot, start + leap)
    where = np.asarray(robot.state.q, dtype=np.float64)
    # Once its motion is over nothing holds the robot (the guard let it go), so that it
    # is collected and its connection closed: the server takes one client at a time.
    let_go = weakref.ref(robot)
    del robot
    gc.collect()
    assert let_go() is None
    assert stopped is not None
    assert stopped.startswith("the arm strayed ")
    assert "(joint 1, " in stopped
    # Held where it strayed (a tenth of a radian from the reference at most), never where
    # the leap led: the whole motion would have ended 0.3 rad away.
    assert abs(where[0] - start[0]) < 0.15
    np.testing.assert_allclose(where[1:], start[1:], atol=0.05)
