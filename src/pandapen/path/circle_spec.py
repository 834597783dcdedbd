"""The seed's circle: what to draw (``CircleSpec``) and the circle a path draws (``Circle``)."""

from __future__ import annotations

from dataclasses import dataclass

from pandapen._validation import MAX_SAMPLES, FloatArray, positive_float, positive_int
from pandapen.errors import InvalidParameterError

__all__ = ["TIMINGS", "Circle", "CirclePath", "CircleSpec"]

MIN_STEPS = 20
"""Fewest steps of a circle: each step may turn the pen by at most 18 degrees."""
MIN_PERIOD_S = 1e-3
MAX_PERIOD_S = 1e6
"""A circle takes from 1 ms to about 11 days [s]."""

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


@dataclass(frozen=True)
class Circle:
    """What a circle's pen path draws: the circle itself (``PenPath.circle``).

    The board is the plane x = start_x, normal -x, up +z, its origin at the centre.
    The circle's centre is ``radius_m`` below the start point, so the pen starts at the
    circle's top and draws counter-clockwise seen from +x: theta(t) = pi/2 + 2 pi s(t),
    y = c_y + r cos(theta), z = c_z + r sin(theta), with s(t) from ``time_law``
    (s = t / T for the seed's constant speed).

    Attributes:
        spec: The circle drawn.
        start_in_world: Start point S, the circle's top [m].
        center_in_world: Circle centre C = S - r z [m].
        theta_rad: Angle on the circle at each sample of its path, shape (N + 1,) [rad].
    """

    spec: CircleSpec
    start_in_world: FloatArray
    center_in_world: FloatArray
    theta_rad: FloatArray


CirclePath = Circle
"""The former name of ``Circle``, kept for users' code."""
