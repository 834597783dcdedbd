"""The pen's path: sampled pen-tip poses with the pen state, and the circle as one such path."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pandapen._checks import FloatArray, finite_vector, positive_float, positive_int
from pandapen.board import Board
from pandapen.errors import InvalidParameterError

__all__ = ["TIMINGS", "CirclePath", "CircleSpec", "PenPath", "circle_path", "time_law"]

MIN_STEPS = 20
"""Fewest steps of a circle: each step may turn the pen by at most 18 degrees."""
MIN_PERIOD_S = 1e-3
MAX_PERIOD_S = 1e6
"""A circle takes from 1 ms to about 11 days [s]."""

MAX_SAMPLES = 2_000_000
"""Most samples a path may have (about 0.5 GB of tracker arrays): a bound on memory."""


@dataclass(frozen=True)
class PenPath:
    """What the pen tip must do: a pose at every sample, and whether it is on the board.

    Every drawing is one of these, the seed's circle included. Samples are uniform in
    time, N + 1 of them from t = 0. Tracking, torques, the limit checks, the figures, the
    tables and the animation all take a path of this one type.

    Attributes:
        t_s: Sample times, (N + 1,), uniform [s].
        position_in_world: Desired pen-tip position, (N + 1, 3) [m].
        velocity_in_world: Desired pen-tip velocity, (N + 1, 3) [m/s].
        acceleration_in_world: Desired pen-tip acceleration, (N + 1, 3) [m/s^2].
        rotation_in_world: Desired pen-tip orientation, held along the path (3, 3).
        pen_down: Whether the pen is on the board at each sample, (N + 1,).
        stroke: Index of the stroke being drawn, -1 while the pen travels, (N + 1,).
        board: The board drawn on.
        contact: Share of the pen's force on the board at each sample, (N + 1,): 1 while
            drawing, 0 in the air, ramping while the pen rests on the board at each
            stroke's start and end (the force builds up before the pen moves).
    """

    t_s: FloatArray
    position_in_world: FloatArray
    velocity_in_world: FloatArray
    acceleration_in_world: FloatArray
    rotation_in_world: FloatArray
    pen_down: npt.NDArray[np.bool_]
    stroke: npt.NDArray[np.int64]
    board: Board
    contact: FloatArray

    @property
    def dt_s(self) -> float:
        """Sample period [s]."""
        return float((self.t_s[-1] - self.t_s[0]) / max(len(self.t_s) - 1, 1))

    @property
    def duration_s(self) -> float:
        """Time from the first sample to the last [s]."""
        return float(self.t_s[-1] - self.t_s[0])

    @property
    def samples(self) -> int:
        """Number of samples N + 1."""
        return len(self.t_s)

    @property
    def stroke_count(self) -> int:
        """Number of strokes drawn."""
        return int(self.stroke.max()) + 1 if self.stroke.size else 0

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}({self.samples} samples over {self.duration_s:g} s, "
            f"{self.stroke_count} strokes, pen down {self.pen_down.mean():.0%} of the time)"
        )


TIMINGS: tuple[str, ...] = ("constant", "smooth", "optimal")
"""Time laws: the seed's constant angular speed, a rest-to-rest quintic, or time-optimal
within the joint limits (``plan_circle``: TOPP-RA; its period is a result)."""


@dataclass(frozen=True)
class CircleSpec:
    """What to draw: a circle in the vertical board plane through the start point.

    Attributes:
        radius_m: Circle radius [m].
        period_s: Time to draw the whole circle once [s].
        steps: Number of integration steps N; the path has N + 1 samples, dt = T / N.
        timing: ``"constant"`` (the seed): constant angular speed 2 pi / T, so the pen
            jumps from rest to full speed at t = 0 and stops dead at T. ``"smooth"``: a
            rest-to-rest quintic, zero velocity and acceleration at both ends, finite jerk.
    """

    radius_m: float = 0.1
    period_s: float = 5.0
    steps: int = 1000
    timing: str = "constant"

    def __post_init__(self) -> None:
        positive_float("radius_m", self.radius_m)
        if not MIN_PERIOD_S <= positive_float("period_s", self.period_s) <= MAX_PERIOD_S:
            raise InvalidParameterError(
                "period_s", self.period_s, f"{MIN_PERIOD_S:g} to {MAX_PERIOD_S:g} [s]"
            )
        if not MIN_STEPS <= positive_int("steps", self.steps) <= MAX_SAMPLES - 1:
            raise InvalidParameterError(
                "steps",
                self.steps,
                f"{MIN_STEPS} to {MAX_SAMPLES - 1} (fewer cannot follow the circle: each step "
                "must be a small part of it; more exhaust memory)",
            )
        if self.timing not in TIMINGS:
            raise InvalidParameterError("timing", self.timing, " or ".join(TIMINGS))

    @property
    def dt_s(self) -> float:
        """Integration step T / N [s]."""
        return self.period_s / self.steps


@dataclass(frozen=True, repr=False)
class CirclePath(PenPath):
    """The circle as a pen path: one stroke, the pen down throughout.

    The board is the plane x = start_x, normal -x, up +z, its origin at the centre.
    The circle's centre is ``radius_m`` below the start point, so the pen starts at the
    circle's top and draws counter-clockwise seen from +x: theta(t) = pi/2 + 2 pi s(t),
    y = c_y + r cos(theta), z = c_z + r sin(theta), with s(t) from ``time_law``
    (s = t / T for the seed's constant speed).

    Attributes (besides ``PenPath``'s):
        spec: The circle drawn.
        start_in_world: Start point S, the circle's top [m].
        center_in_world: Circle centre C = S - r z [m].
        theta_rad: Angle on the circle at each sample, shape (N + 1,) [rad].
    """

    spec: CircleSpec
    start_in_world: FloatArray
    center_in_world: FloatArray
    theta_rad: FloatArray


def circle_path(
    start_in_world: Sequence[float] | FloatArray,
    spec: CircleSpec,
    rotation_in_world: FloatArray | None = None,
    law: tuple[FloatArray, FloatArray, FloatArray] | None = None,
) -> CirclePath:
    """Sample the circle that starts at ``start_in_world`` at its top.

    Args:
        start_in_world: Start point S of the pen tip in the world [m].
        spec: Radius, period and number of steps.
        rotation_in_world: Pen orientation held along the circle; by default the pen
            along +x, as at the seed's start pose.
        law: The fraction of the circle drawn s, ds/dt and d2s/dt2 at the N + 1 samples,
            for a law that is not one of the closed forms (``"optimal"``, which
            ``plan_circle`` computes); by default ``time_law`` of the spec's timing.

    Returns:
        The sampled path, N + 1 samples from t = 0 to t = T.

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
    return CirclePath(
        t_s=t,
        position_in_world=position,
        velocity_in_world=velocity,
        acceleration_in_world=acceleration,
        rotation_in_world=np.asarray(rotation, dtype=np.float64),
        pen_down=np.ones(len(t), dtype=bool),
        stroke=np.zeros(len(t), dtype=np.int64),
        board=board,
        contact=np.ones(len(t)),
        spec=spec,
        start_in_world=start,
        center_in_world=center,
        theta_rad=theta,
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
