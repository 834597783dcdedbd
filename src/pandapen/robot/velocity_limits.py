"""Joint velocity limits that depend on the joint position: the FR3's braking envelope.

The Panda's velocity limits are constant. The FR3 lowers each joint's towards its
position limits, so that it can always brake before reaching them; Franka's "Limits for
Franka Research 3" give, and libfranka's ``computeUpperLimitsJointVelocity`` /
``computeLowerLimitsJointVelocity`` compute, for joint i at position q::

    upper(q) = min(qd_max, max(0, -offset + sqrt(max(0, k (q_upper_bound - q))))) - tol
    lower(q) = max(-qd_max, min(0, offset - sqrt(max(0, k (q - q_lower_bound))))) + tol

with k twice the braking deceleration and tol = 1e-3 rad/s (libfranka's
``kJointVelocityLimitsTolerance`` with no lost packets; here it never takes a limit past
zero, so that standing still is allowed everywhere). The constants are in
``pandapen/robot/data/fr3_velocity_limits.csv``. A robot checks a commanded velocity against
the bounds at the last commanded position: here, sample k's velocity (q_{k+1} - q_k)/dt
against the bounds at q_k.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from functools import cache

import numpy as np

from pandapen._validation import FloatArray
from pandapen.robot._tables import joint_table
from pandapen.robot.model import PenModel

__all__ = [
    "TOLERANCE_RAD_S",
    "VelocityEnvelope",
    "joint_velocity_limits",
    "robot_velocity_bounds",
    "velocity_bounds",
    "velocity_envelope",
    "velocity_fraction",
]

TOLERANCE_RAD_S = 1e-3
"""What libfranka takes off the envelope for numerical errors [rad/s]."""


@dataclass(frozen=True)
class VelocityEnvelope:
    """A robot's position-dependent velocity limits, joints q1 ... q7.

    Attributes:
        q_lower_bound_rad: Position where the negative velocity limit reaches zero [rad].
        q_upper_bound_rad: Position where the positive velocity limit reaches zero [rad].
        twice_deceleration_rad_s2: k, twice the braking deceleration [rad/s^2].
        velocity_offset_rad_s: The offset taken off the braking speed [rad/s].
        qd_max_rad_s: The constant limit away from the position limits [rad/s].
    """

    q_lower_bound_rad: FloatArray
    q_upper_bound_rad: FloatArray
    twice_deceleration_rad_s2: FloatArray
    velocity_offset_rad_s: FloatArray
    qd_max_rad_s: FloatArray

    def bounds(self, q_rad: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The velocity limits at each row of ``q_rad`` (K, 7): ``(lower, upper)`` [rad/s]."""
        q = np.asarray(q_rad, dtype=np.float64)
        k, offset, top = (
            self.twice_deceleration_rad_s2,
            self.velocity_offset_rad_s,
            self.qd_max_rad_s,
        )
        with np.errstate(invalid="ignore"):
            rise = np.sqrt(np.maximum(0.0, k * (self.q_upper_bound_rad - q)))
            fall = np.sqrt(np.maximum(0.0, k * (q - self.q_lower_bound_rad)))
        # The tolerance shrinks the envelope towards zero, never past it: standing still
        # is within the limits at every position inside the position limits.
        upper = np.maximum(0.0, np.minimum(top, np.maximum(0.0, rise - offset)) - TOLERANCE_RAD_S)
        lower = np.minimum(0.0, np.maximum(-top, np.minimum(0.0, offset - fall)) + TOLERANCE_RAD_S)
        return lower, upper


@cache
def velocity_envelope(robot: str) -> VelocityEnvelope | None:
    """The robot's position-dependent velocity limits, or None if they are constant.

    Args:
        robot: ``"panda"`` (constant limits: None) or ``"fr3"``.
    """
    if robot != "fr3":
        return None
    names = [field.name for field in fields(VelocityEnvelope)]
    return VelocityEnvelope(**joint_table(f"{robot}_velocity_limits.csv", names))


def velocity_bounds(
    model: PenModel, q_rad: FloatArray, top_rad_s: FloatArray | None = None
) -> tuple[FloatArray, FloatArray]:
    """The joint velocity limits of ``model``'s robot at each row of ``q_rad`` [rad/s].

    Args:
        model: The model (its ``robot``, and its velocity limits by default).
        q_rad: Joint positions, (K, 7) [rad].
        top_rad_s: Constant limits to stay within, (7,) [rad/s]: the model's by default
            (scaled ones for a time law).

    Returns:
        ``(lower, upper)``, each (K, 7) [rad/s].
    """
    top = model.velocity_limits_rad_s if top_rad_s is None else top_rad_s
    return robot_velocity_bounds(model.robot, q_rad, top)


def robot_velocity_bounds(
    robot: str, q_rad: FloatArray, top_rad_s: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """The constant limits ``top_rad_s``, lowered by ``robot``'s envelope where it has one.

    Args:
        robot: ``"panda"`` or ``"fr3"``.
        q_rad: Joint positions, (K, 7) [rad].
        top_rad_s: Constant limits, (7,) [rad/s].

    Returns:
        ``(lower, upper)``, each (K, 7) [rad/s].
    """
    q = np.asarray(q_rad, dtype=np.float64)
    top = np.broadcast_to(np.asarray(top_rad_s, dtype=np.float64), q.shape)
    envelope = velocity_envelope(robot)
    if envelope is None:
        return -top, top
    lower, upper = envelope.bounds(q)
    return np.maximum(lower, -top), np.minimum(upper, top)


def velocity_fraction(model: PenModel, q_rad: FloatArray, qd_rad_s: FloatArray) -> FloatArray:
    """Velocities over their limit in their own direction at each row's position, (K, 7).

    1 at the upper limit, -1 at the lower; 0 standing still (even where a limit is zero,
    at a position limit), +-inf moving against a zero limit, inf for a velocity that is
    not a number.
    """
    lower, upper = velocity_bounds(model, q_rad)
    qd = np.asarray(qd_rad_s, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        fraction = np.where(qd >= 0.0, qd / upper, -qd / lower)
    fraction[qd == 0.0] = 0.0
    return np.asarray(np.nan_to_num(fraction, nan=np.inf, posinf=np.inf, neginf=-np.inf))


def joint_velocity_limits(model: PenModel, q_rad: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The limits to check velocities at ``q_rad`` against, in the shape they vary in.

    Returns:
        ``(lower, upper)`` [rad/s]: (7,) vectors for a robot with constant limits, (K, 7)
        arrays for one whose limits depend on the position (the FR3).
    """
    if velocity_envelope(model.robot) is None:
        velocity = np.asarray(model.velocity_limits_rad_s, dtype=np.float64)
        return -velocity, velocity
    return velocity_bounds(model, q_rad)
