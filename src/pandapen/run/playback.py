"""Motions played on the robot through franky, each control cycle recorded and guarded.

``play_references`` streams joint references cycle by cycle into franky's joint
impedance tracking controller (the plan's samples, with their velocity and, to press, a
feed-forward torque); ``play_waypoints`` makes them a waypoint motion; ``follow`` plays a
checked joint path on its own (a probe's move). Every cycle goes through a ``StrayGuard``
(an arm far from its reference is held and stopped), and ``run_motion`` runs a motion
to its end, saying in words why it stopped early.
"""

from __future__ import annotations

import gc
from collections.abc import Callable
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import MissingDependencyError
from pandapen.io.planned import ROBOT_RATE_HZ
from pandapen.run.scheduling import real_time_while
from pandapen.run.stray import StrayGuard

__all__ = [
    "IMPEDANCE_DAMPING",
    "IMPEDANCE_STIFFNESS",
    "SETTLE_S",
    "follow",
    "franky_module",
    "play_references",
    "play_waypoints",
    "run_motion",
]

IMPEDANCE_STIFFNESS = (600.0, 600.0, 600.0, 600.0, 250.0, 150.0, 50.0)
IMPEDANCE_DAMPING = (50.0, 50.0, 50.0, 50.0, 30.0, 25.0, 15.0)
"""Joint impedance gains of the reference playback [Nm/rad], [Nm s/rad]: libfranka's
joint impedance example's (franky's default is 50 Nm/rad on every joint)."""
SETTLE_S = 1.0
"""The last reference is held this long after the run's end while the arm settles [s]."""


def franky_module() -> Any:
    """franky, imported (the robot extra).

    Raises:
        MissingDependencyError: If franky-control is not installed.
    """
    try:
        import franky
    except ImportError:
        raise MissingDependencyError("franky-control", "robot", "running on a robot") from None
    return franky


def follow(robot: Any, q_rad: FloatArray) -> str | None:
    """Stream a checked joint path, sampled at 1 kHz, as the robot's references.

    Returns:
        Why the motion stopped early, in words (None when it reached the end).
    """
    q = np.asarray(q_rad, dtype=np.float64)
    if len(q) < 2:
        return None
    velocity = np.gradient(q, 1.0 / ROBOT_RATE_HZ, axis=0)
    velocity[[0, -1]] = 0.0
    rows: list[tuple[float, int, list[float], list[float], list[float]]] = []
    return play_references(franky_module(), robot, q, velocity, None, rows)


def play_references(
    franky: Any,
    robot: Any,
    q_rad: FloatArray,
    velocity: FloatArray,
    feedforward: FloatArray | None,
    rows: list[tuple[float, int, list[float], list[float], list[float]]],
    on_cycle: Callable[[int, Any], None] | None = None,
    law: Callable[[int, Any], tuple[Any, Any] | None] | None = None,
) -> str | None:
    """Stream the references cycle by cycle as the joint impedance controller's reference.

    Each 1 ms the reference is the stream's sample (position, velocity and, to press, the
    feed-forward torque); after the end, the last one while the arm settles, then a
    graceful torque stop.
    """
    motion = franky.JointImpedanceTrackingMotion(
        stiffness=np.array(IMPEDANCE_STIFFNESS), damping=np.array(IMPEDANCE_DAMPING)
    )
    last = len(q_rad) - 1
    guard = StrayGuard(robot.stop)
    at_rest = np.zeros(7)

    def next_reference(state: Any, _step: Any, relative: Any, _absolute: Any, _signal: Any) -> None:
        k = min(round(relative.to_sec() * ROBOT_RATE_HZ) + 1, last)
        tau = None if feedforward is None else feedforward[k]
        reference, dq = q_rad[k], velocity[k]
        step = None if law is None else law(k, state)
        if step is not None:  # the pen-force law's offset and push
            reference, tau = q_rad[k] + step[0], step[1]
        held = guard.watch(relative.to_sec(), state.q, reference)
        if held is not None:  # strayed: held where it was until the stop reaches the arm
            reference, dq, tau = held, at_rest, None
        motion.set_reference(franky.JointReference(q=reference, dq=dq, tau_ff=tau))
        rows.append((relative.to_sec(), k, list(state.q), list(reference), list(state.tau_J)))
        if on_cycle is not None:
            on_cycle(k, rows[-1][2])

    motion.register_callback(next_reference)
    # When the run and the settling time are over, a graceful torque stop ends it.
    end_s = last / ROBOT_RATE_HZ + SETTLE_S
    elapsed = franky.Measure.REL_TIME
    motion.add_reaction(franky.TorqueReaction(elapsed > end_s, franky.TorqueStopMotion()))
    return run_motion(robot, motion, guard)


def play_waypoints(
    franky: Any,
    robot: Any,
    q_rad: FloatArray,
    velocity: FloatArray,
    stride_ms: int,
    rows: list[tuple[float, int, list[float], list[float], list[float]]],
    on_cycle: Callable[[int, Any], None] | None = None,
) -> str | None:
    """The stream as a waypoint motion: a waypoint every ``stride_ms`` with its velocity."""
    dt = 1.0 / ROBOT_RATE_HZ
    stride = max(int(stride_ms), 1)
    picks = list(range(stride, len(q_rad), stride))
    if not picks or picks[-1] != len(q_rad) - 1:
        picks.append(len(q_rad) - 1)
    waypoints = []
    previous = 0
    for k in picks:
        state = franky.JointState(q_rad[k].tolist(), velocity[k].tolist())
        duration = franky.Duration(round((k - previous) * dt * 1000))
        waypoints.append(franky.JointWaypoint(state, minimum_time=duration))
        previous = k
    motion = franky.JointWaypointMotion(waypoints)
    start: list[float] = []
    guard = StrayGuard(robot.stop)

    def record(state: Any, _step: Any, _relative: Any, absolute: Any, command: Any) -> None:
        start.append(absolute.to_sec()) if not start else None
        t = absolute.to_sec() - start[0]
        k = min(round(t * ROBOT_RATE_HZ), len(q_rad) - 1)
        rows.append((absolute.to_sec(), k, list(state.q), list(command.q), list(state.tau_J)))
        guard.watch(t, state.q, command.q)  # the stop holds it
        if on_cycle is not None:
            on_cycle(k, rows[-1][2])

    motion.register_callback(record)
    return run_motion(robot, motion, guard)


def run_motion(robot: Any, motion: Any, guard: StrayGuard | None = None) -> str | None:
    """Run ``motion`` to its end; why it stopped early, in words (None when it did not).

    With the ``guard`` its callback watches, a stray is the reason, and the guard lets
    the robot go once the motion is over.
    """
    try:
        stopped = _run(robot, motion)
    finally:
        if guard is not None:
            guard.release()
    return str(guard.stray) if guard is not None and guard.stray is not None else stopped


def _run(robot: Any, motion: Any) -> str | None:
    # The cyclic garbage collector's full passes over a run's growing record stall the
    # control callback for tens to hundreds of milliseconds: off while the arm moves.
    collecting = gc.isenabled()
    gc.disable()
    try:
        with real_time_while():  # the control loop's thread inherits it
            robot.move(motion)
    except KeyboardInterrupt:
        robot.stop()
        return "interrupted"
    except Exception as exc:  # a reflex or a lost connection: franky's own exceptions
        return f"{type(exc).__name__}: {exc}"
    finally:
        if collecting:
            gc.enable()
    return None
