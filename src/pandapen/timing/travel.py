"""A jerk-limited rest-to-rest move along a line, timed by ruckig (the approach's legs)."""

from __future__ import annotations

from typing import Any

from pandapen.errors import InfeasibleError, MissingDependencyError

__all__ = ["rest_to_rest_1d"]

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
