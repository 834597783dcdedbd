"""The seed's circle drawn time-optimally: TOPP-RA along the circle, sampled for the robot.

The circle's joint path q(s) is traced at every millimetre of arc length, from the start
configuration; ``optimal.toppra_law`` gives the fastest rest-to-rest time law along it
within the scaled joint velocity, acceleration and torque limits (with the board's
wrench), smoothed so that the jerk and the torque rate stay bounded. The circle is then
sampled along that law and traced again, every sample corrected onto it.
"""

from __future__ import annotations

import math

import numpy as np

from pandapen._validation import FloatArray
from pandapen.checks.statics import Wrench
from pandapen.path.circle import circle_path
from pandapen.path.circle_spec import CircleSpec
from pandapen.robot.model import PenModel
from pandapen.timing.optimal import GRID_STEP_M, scaled_limits, toppra_law
from pandapen.tracking.trace import Trace
from pandapen.tracking.track import trace_circle, track

__all__ = ["optimal_circle"]

SPEED_CAP_M_S = 1.7
"""The pen's speed is left to the joint limits, below Franka's Cartesian limit [m/s]."""


def optimal_circle(
    model: PenModel,
    spec: CircleSpec,
    q_start: FloatArray | None,
    wrench: Wrench,
    speed_factor: float,
    rate_hz: float,
) -> Trace:
    """Trace the circle of ``spec`` (its radius) along the time-optimal law.

    Args:
        model: The model (joint 3 locked, or none locked for seven-joint tracking).
        spec: The circle; its period and steps are replaced by the law's.
        q_start: Full start configuration [rad]; the seed's by default.
        wrench: The board's wrench on the pen.
        speed_factor: Scale of every joint rate limit, 0 < k <= 1.
        rate_hz: Sample rate [Hz].

    Returns:
        The trace; its path's spec has the optimal period and the steps of ``rate_hz``.
    """
    q0 = model.check_configuration(model.seed_start() if q_start is None else q_start)
    length = 2.0 * math.pi * spec.radius_m
    grid = CircleSpec(spec.radius_m, 1.0, max(math.ceil(length / GRID_STEP_M), 16), "constant")
    geometric = trace_circle(model, grid, q_start=q0)
    law, _ = toppra_law(
        model,
        np.linspace(0.0, length, len(geometric.q_rad)),
        "the circle",
        geometric.q_rad,
        scaled_limits(model, speed_factor),
        wrench.vector,
        SPEED_CAP_M_S,
        rate_hz,
    )
    steps = len(law.s_m) - 1
    timed = CircleSpec(spec.radius_m, steps / rate_hz, steps, "optimal")
    position, rotation = model.pen_tip_pose(q0)
    path = circle_path(
        position,
        timed,
        rotation,
        (law.s_m / length, law.rate_m_s / length, law.acceleration_m_s2 / length),
    )
    return track(model, path, q_start=q0)
