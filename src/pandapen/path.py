"""The circle the pen draws on the board, and its time law."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._checks import FloatArray, finite_vector, positive_float, positive_int

__all__ = ["CirclePath", "CircleSpec", "circle_path"]


@dataclass(frozen=True)
class CircleSpec:
    """What to draw: a circle in the vertical board plane through the start point.

    Attributes:
        radius_m: Circle radius [m].
        period_s: Time to draw the whole circle once [s].
        steps: Number of integration steps N; the path has N + 1 samples, dt = T / N.
    """

    radius_m: float = 0.1
    period_s: float = 5.0
    steps: int = 1000

    def __post_init__(self) -> None:
        positive_float("radius_m", self.radius_m)
        positive_float("period_s", self.period_s)
        positive_int("steps", self.steps)

    @property
    def dt_s(self) -> float:
        """Integration step T / N [s]."""
        return self.period_s / self.steps


@dataclass(frozen=True)
class CirclePath:
    """The sampled desired pen-tip path.

    The board is the plane x = start_x. The circle's centre is ``radius_m`` below the
    start point, so the pen starts at the circle's top and draws counter-clockwise seen
    from +x: theta(t) = pi/2 + 2 pi t / T, y = c_y + r cos(theta), z = c_z + r sin(theta).

    Attributes:
        spec: The circle drawn.
        start_in_world: Start point S, the circle's top [m].
        center_in_world: Circle centre C = S - r z [m].
        t_s: Sample times, shape (N + 1,) [s].
        theta_rad: Angle on the circle at each sample, shape (N + 1,) [rad].
        position_in_world: Desired pen-tip position, shape (N + 1, 3) [m].
        velocity_in_world: Desired pen-tip velocity, shape (N + 1, 3) [m/s].
    """

    spec: CircleSpec
    start_in_world: FloatArray
    center_in_world: FloatArray
    t_s: FloatArray
    theta_rad: FloatArray
    position_in_world: FloatArray
    velocity_in_world: FloatArray


def circle_path(start_in_world: Sequence[float] | FloatArray, spec: CircleSpec) -> CirclePath:
    """Sample the circle that starts at ``start_in_world`` at its top.

    Args:
        start_in_world: Start point S of the pen tip in the world [m].
        spec: Radius, period and number of steps.

    Returns:
        The sampled path, N + 1 samples from t = 0 to t = T.

    Raises:
        InvalidParameterError: If the start point is not three finite numbers.
    """
    start = finite_vector("start_in_world", start_in_world, 3)
    radius, period = spec.radius_m, spec.period_s
    center = start - np.array([0.0, 0.0, radius])
    t = np.linspace(0.0, period, spec.steps + 1)
    omega = 2.0 * math.pi / period
    theta = math.pi / 2 + omega * t
    cos, sin = np.cos(theta), np.sin(theta)
    position = np.column_stack(
        [np.full_like(t, center[0]), center[1] + radius * cos, center[2] + radius * sin]
    )
    velocity = np.column_stack([np.zeros_like(t), -radius * omega * sin, radius * omega * cos])
    return CirclePath(spec, start, center, t, theta, position, velocity)
