"""Pen-up moves: jerk-limited rest-to-rest motion along a straight line, timed by ruckig.

A pen-up piece (down to the board, up from it, travel at the lift height) is a straight
line of the pen tip; its joint path q(s) is known at every millimetre. ruckig times the
arc length s(t) from rest to rest within a speed, acceleration and jerk along the line
that keep every joint within its (scaled) limits wherever it is on the line, and within
an FR3's position-dependent velocity limits (``velocity_limits``).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InfeasibleError, MissingDependencyError
from pandapen.path.drawing_path import SegmentLaw
from pandapen.path.segments import Segment
from pandapen.robot.model import PenModel
from pandapen.robot.velocity_limits import velocity_bounds

__all__ = ["TRAVEL_LIMITS", "rest_to_rest_1d", "travel_law"]

TRAVEL_LIMITS = (0.5, 2.0, 40.0)
"""Pen-up moves at most: speed [m/s], acceleration [m/s^2], jerk [m/s^3] along the line."""


def _line_velocity(model: PenModel, q: FloatArray, velocity: FloatArray) -> FloatArray:
    """The joint speed limits along a pen-up line: the scaled ones, within an FR3's envelope.

    Direction-blind (ruckig moves along the line with one speed limit): the smallest of
    the upper and minus the lower limits over the line, for each joint that moves.
    """
    lower, upper = velocity_bounds(model, q, velocity)
    local = np.minimum(upper.min(axis=0), -lower.max(axis=0))
    moves = np.ptp(q, axis=0) > 0.0
    return np.where(moves, local, velocity)


BOUNDARY_NUDGE = 1e-6
"""ruckig raises on some inputs that lie on a boundary between its profiles (a 10 mm move
at 0.5 m/s, 2 m/s^2, 40 m/s^3): the jerk limit is then lowered by this share, up to
three times, which moves the input off the boundary at a cost of microseconds."""


def rest_to_rest_1d(length: float, speed: float, acceleration: float, jerk: float) -> Any:
    """Ruckig's jerk-limited move over ``length`` from rest to rest (a ``ruckig.Trajectory``).

    Raises:
        MissingDependencyError: If ruckig is not installed.
        InfeasibleError: If ruckig finds no move, even off a profile boundary.
    """
    try:
        from ruckig import InputParameter, Result, Ruckig, RuckigError, Trajectory
    except ImportError:
        raise MissingDependencyError("ruckig", "timing", "the time-optimal law") from None
    request = InputParameter(1)
    request.current_position, request.target_position = [0.0], [length]
    request.max_velocity, request.max_acceleration = [speed], [acceleration]
    trajectory = Trajectory(1)
    result: Any = None
    for attempt in range(4):
        request.max_jerk = [jerk * (1.0 - BOUNDARY_NUDGE) ** attempt]
        try:
            result = Ruckig(1).calculate(request, trajectory)
        except RuckigError as error:  # raised on a profile boundary, not returned
            result = str(error).strip().splitlines()[0]
            continue
        if result in (Result.Working, Result.Finished):
            return trajectory
    raise InfeasibleError(f"ruckig finds no pen-up move of {length:.4f} m ({result})")


def travel_law(
    model: PenModel,
    piece: Segment,
    q: FloatArray,
    limits_k: tuple[FloatArray, FloatArray, FloatArray],
    rate: float,
) -> SegmentLaw:
    """A jerk-limited rest-to-rest move along a pen-up line (ruckig), sampled at ``rate``.

    The line's speed, acceleration and jerk limits are the largest that keep every joint
    within its (scaled) limits wherever it is on the line, from the joint path's
    derivatives along the line (first, second, third): qd = q1 v, qdd = q1 a + q2 v^2
    and the jerk q1 j + 3 q2 v a + q3 v^3, each term given a share of the joint's limit.

    Args:
        model: The model (its robot's velocity limits).
        piece: The pen-up line.
        q: The joint path along it, evenly spaced in arc length, (K, 7) [rad].
        limits_k: Joint velocity, acceleration and jerk limits, already scaled.
        rate: Sample rate [Hz].

    Returns:
        The law s(t), sampled at ``rate``.

    Raises:
        MissingDependencyError: If ruckig is not installed.
        InfeasibleError: If ruckig finds no move.
    """
    velocity, acceleration, jerk = limits_k
    velocity = _line_velocity(model, q, velocity)
    s_grid = np.linspace(0.0, piece.length_m, len(q))
    d1 = np.gradient(q, s_grid, axis=0)
    d2 = np.gradient(d1, s_grid, axis=0)
    d3 = np.gradient(d2, s_grid, axis=0)
    first = np.abs(d1).max(axis=0) + 1e-9
    second = np.abs(d2).max(axis=0) + 1e-12
    third = np.abs(d3).max(axis=0) + 1e-12
    top_speed, top_acceleration, top_jerk = TRAVEL_LIMITS
    speed = min(
        top_speed,
        float(np.min(velocity / first)),
        float(np.min(np.sqrt(0.5 * acceleration / second))),
        float(np.min(np.cbrt(0.25 * jerk / third))),
    )
    accel = min(top_acceleration, float(np.min((acceleration - second * speed**2) / first)))
    jolt = min(
        top_jerk, float(np.min((jerk - 3.0 * second * speed * accel - third * speed**3) / first))
    )
    trajectory = rest_to_rest_1d(piece.length_m, speed, accel, jolt)
    t = np.minimum(np.arange(math.ceil(trajectory.duration * rate) + 1) / rate, trajectory.duration)
    states = np.array([np.ravel(trajectory.at_time(float(time))) for time in t])
    states[-1] = [piece.length_m, 0.0, 0.0]
    return SegmentLaw(np.clip(states[:, 0], 0.0, piece.length_m), states[:, 1], states[:, 2])
