"""A planned drawing checked for the connected arm before it moves.

The arm it was planned for, its sample rate, the arm's position limits and Franka's rate
limits over 1 ms (velocity, with an FR3's position-dependent velocity limits,
acceleration, jerk), as the robot's controller will see the commands, on the drawing and
on both moves (``check_for_robot``), or on any joint samples (``check_samples_for_robot``).
"""

from __future__ import annotations

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InfeasibleError
from pandapen.io.planned import ROBOT_RATE_HZ, PlannedTrajectory
from pandapen.robot.limits import published_limits
from pandapen.robot.velocity_limits import robot_velocity_bounds

__all__ = ["check_for_robot", "check_samples_for_robot"]


def check_for_robot(
    plan: PlannedTrajectory,
    robot: str,
    q_now_rad: FloatArray | None,
    *,
    allow_infeasible: bool = False,
) -> None:
    """Refuse a plan that the connected robot must not run.

    Args:
        plan: The planned trajectory.
        robot: The connected arm, ``"panda"`` or ``"fr3"``.
        q_now_rad: Its joints now [rad], to check they are finite (None to skip).
        allow_infeasible: Run a plan its planner found infeasible (written with
            ``--allow-infeasible``); the checks below still apply.

    Raises:
        InfeasibleError: If the planner found it infeasible (unless allowed), it was
            planned for the other arm, is not sampled at 1 kHz, or leaves the arm's
            position or rate limits (the first problem is named).
    """
    if plan.feasible is False and not allow_infeasible:
        raise InfeasibleError(
            f"the drawing was planned infeasible ({plan.first_failure}) and written with "
            "--allow-infeasible; execute --allow-infeasible runs it anyway"
        )
    if plan.robot != robot:
        raise InfeasibleError(f"the drawing was planned for the {plan.robot}, not the {robot}")
    if abs(plan.rate_hz - ROBOT_RATE_HZ) > 1e-6 * ROBOT_RATE_HZ:
        raise InfeasibleError(
            f"the drawing is sampled at {plan.rate_hz:g} Hz; the robot needs {ROBOT_RATE_HZ:g} Hz "
            "(pandapen draw --rate 1000)"
        )
    if q_now_rad is not None and not np.isfinite(q_now_rad).all():
        raise InfeasibleError("the robot reports joint positions that are not finite")
    pieces = [("the drawing", plan.q_rad)]
    if plan.approach_q_rad is not None:
        pieces.insert(0, ("the approach", plan.approach_q_rad))
    if plan.retreat_q_rad is not None:
        pieces.append(("the retreat", plan.retreat_q_rad))
    for what, q in pieces:
        check_samples_for_robot(q, robot, what)


def check_samples_for_robot(q_rad: FloatArray, robot: str, what: str = "the motion") -> None:
    """Refuse joint samples at 1 kHz, held at rest before and after, that break a limit.

    Raises:
        InfeasibleError: Naming the first joint and time that leaves the robot's position
            limits, or its velocity (at that position), acceleration or jerk limit.
    """
    limits = published_limits(robot)
    q = np.asarray(q_rad, dtype=np.float64)
    outside = (q < limits.q_min_rad) | (q > limits.q_max_rad)
    if outside.any():
        k, j = np.argwhere(outside)[0]
        raise InfeasibleError(
            f"{what}: q{j + 1} leaves the {robot}'s position limits at t = "
            f"{k / ROBOT_RATE_HZ:.3f} s"
        )
    dt = 1.0 / ROBOT_RATE_HZ
    held = np.vstack([q[:1], q, q[-1:]])
    velocity = np.diff(held, axis=0) / dt
    acceleration = np.diff(velocity, axis=0, prepend=0.0) / dt
    jerk = np.diff(acceleration, axis=0, prepend=0.0) / dt
    # The velocity of row i, (held[i+1] - held[i]) / dt, against the limits at held[i].
    low, high = robot_velocity_bounds(robot, held[:-1], limits.qd_max_rad_s)
    for name, values, lower, upper in (
        ("velocity", velocity, low, high),
        ("acceleration", acceleration, -limits.qdd_max_rad_s2, limits.qdd_max_rad_s2),
        ("jerk", jerk, -limits.jerk_max_rad_s3, limits.jerk_max_rad_s3),
    ):
        over = (values < lower) | (values > upper)
        if over.any():
            k, j = np.argwhere(over)[0]
            raise InfeasibleError(
                f"{what}: q{j + 1} {name} leaves the {robot}'s limit at t = "
                f"{max(k - 1, 0) * dt:.3f} s"
            )
