"""The seed's circle as a pen path, and its closed-form time laws."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from pandapen._validation import FloatArray, finite_vector, positive_float
from pandapen.drawing.board import Board
from pandapen.errors import InvalidParameterError
from pandapen.path.circle_spec import TIMINGS, Circle, CircleSpec
from pandapen.path.pen_path import PenPath

__all__ = ["circle_path", "time_law"]


def circle_path(
    start_in_world: Sequence[float] | FloatArray,
    spec: CircleSpec,
    rotation_in_world: FloatArray | None = None,
    law: tuple[FloatArray, FloatArray, FloatArray] | None = None,
) -> PenPath:
    """The pen path of the circle that starts at ``start_in_world`` at its top.

    Args:
        start_in_world: Start point S of the pen tip in the world [m].
        spec: Radius, period and number of steps.
        rotation_in_world: Pen orientation held along the circle; by default the pen
            along +x, as at the seed's start pose.
        law: The fraction of the circle drawn s, ds/dt and d2s/dt2 at the N + 1 samples,
            for a law that is not one of the closed forms (``"optimal"``, which
            ``plan_circle`` computes); by default ``time_law`` of the spec's timing.

    Returns:
        The sampled path, N + 1 samples from t = 0 to t = T, one stroke with the pen
        down throughout; its ``circle`` says which circle it draws.

    Raises:
        InvalidParameterError: If the start point is not three finite numbers, or an
            ``"optimal"`` spec comes without its law.
    """
    start = finite_vector("start_in_world", start_in_world, 3)
    radius = spec.radius_m
    center = start - np.array([0.0, 0.0, radius])
    t = np.linspace(0.0, spec.period_s, spec.steps + 1)
    if law is None:
        s, s_rate, s_acceleration = time_law(t, spec.period_s, spec.timing)
    else:
        s, s_rate, s_acceleration = (np.asarray(part, dtype=np.float64) for part in law)
        if not s.shape == s_rate.shape == s_acceleration.shape == t.shape:
            raise InvalidParameterError("law", s.shape, f"three arrays of {len(t)} samples")
    theta = math.pi / 2 + 2.0 * math.pi * s
    theta_rate, theta_acceleration = 2.0 * math.pi * s_rate, 2.0 * math.pi * s_acceleration
    cos, sin = np.cos(theta), np.sin(theta)
    zero = np.zeros_like(t)
    position = np.column_stack(
        [np.full_like(t, center[0]), center[1] + radius * cos, center[2] + radius * sin]
    )
    velocity = radius * np.column_stack([zero, -sin * theta_rate, cos * theta_rate])
    acceleration = radius * np.column_stack(
        [
            zero,
            -cos * theta_rate**2 - sin * theta_acceleration,
            -sin * theta_rate**2 + cos * theta_acceleration,
        ]
    )
    board = Board(center, (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (2.6 * radius, 2.6 * radius))
    rotation = board.pen_rotation() if rotation_in_world is None else rotation_in_world
    return PenPath(
        t_s=t,
        position_in_world=position,
        velocity_in_world=velocity,
        acceleration_in_world=acceleration,
        rotation_in_world=np.asarray(rotation, dtype=np.float64),
        pen_down=np.ones(len(t), dtype=bool),
        stroke=np.zeros(len(t), dtype=np.int64),
        board=board,
        contact=np.ones(len(t)),
        circle=Circle(spec, start, center, theta),
    )


def time_law(
    t_s: FloatArray, period_s: float, timing: str = "constant"
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The fraction s(t) of the circle drawn at each time, and its derivatives.

    ``constant``: s = t / T. ``smooth``: s = 10 u^3 - 15 u^4 + 6 u^5 with u = t / T, so
    s' and s'' vanish at both ends; the peak speed is 15/8 of the constant law's.

    Args:
        t_s: Times in [0, T] [s].
        period_s: T [s].
        timing: One of ``TIMINGS``.

    Returns:
        s [-], ds/dt [1/s] and d2s/dt2 [1/s^2], each shaped like ``t_s``.

    Raises:
        InvalidParameterError: If ``timing`` is unknown.
    """
    u = np.asarray(t_s, dtype=np.float64) / positive_float("period_s", period_s)
    if timing == "constant":
        return u, np.full_like(u, 1.0 / period_s), np.zeros_like(u)
    if timing == "smooth":
        s = u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
        rate = 30.0 * u**2 * (1.0 - u) ** 2 / period_s
        acceleration = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / period_s**2
        return s, rate, acceleration
    if timing == "optimal":
        raise InvalidParameterError(
            "timing", timing, "constant or smooth here (plan_circle computes the optimal law)"
        )
    raise InvalidParameterError("timing", timing, " or ".join(TIMINGS))
