"""The joint motion a Panda would execute, and Franka's published joint limits.

A trace gives joint positions at N + 1 samples. A real arm starts and ends at rest, so
the executed motion is those samples held still before t = 0 and after t = T; its
velocity, acceleration and jerk are finite differences of them, as a position-
controlled arm sees them. With the seed's constant timing the velocity jumps at both
ends, which shows as an acceleration of about (jump / dt): unbounded as dt shrinks.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from functools import cache

import numpy as np

from pandapen._checks import FloatArray
from pandapen._tables import joint_table
from pandapen.errors import InvalidParameterError
from pandapen.model import PenModel
from pandapen.trace import Trace

__all__ = ["ROBOTS", "JointMotion", "PublishedLimits", "joint_motion", "published_limits"]


@dataclass(frozen=True)
class JointMotion:
    """Joint positions and their time derivatives, from rest to rest; rows are samples.

    Attributes:
        t_s: Sample times, (N + 1,) [s].
        q_rad: Joint positions, (N + 1, 7) [rad].
        qd_rad_s: Velocity (q_{k+1} - q_k) / dt; zero at the last sample (at rest after T),
            (N + 1, 7) [rad/s].
        qdd_rad_s2: Acceleration, backward differences of the velocity from rest before
            t = 0, (N + 1, 7) [rad/s^2].
        jerk_rad_s3: Jerk, backward differences of the acceleration, (N + 1, 7) [rad/s^3].
    """

    t_s: FloatArray
    q_rad: FloatArray
    qd_rad_s: FloatArray
    qdd_rad_s2: FloatArray
    jerk_rad_s3: FloatArray


def joint_motion(model: PenModel, trace: Trace) -> JointMotion:
    """The motion that executes a trace, starting and ending at rest.

    Args:
        model: The model the trace was made with.
        trace: The trace.

    Returns:
        Positions, velocities, accelerations and jerks at the trace's samples.

    Raises:
        InvalidParameterError: If the trace is not one of ``model`` (its joints).
    """
    model.check_trace(trace)
    q = trace.q_rad
    dt = trace.path.dt_s
    velocity = np.zeros_like(q)
    velocity[:-1] = np.diff(q, axis=0) / dt
    acceleration = np.diff(velocity, axis=0, prepend=0.0) / dt
    jerk = np.diff(acceleration, axis=0, prepend=0.0) / dt
    return JointMotion(trace.t_s, q, velocity, acceleration, jerk)


@dataclass(frozen=True)
class PublishedLimits:
    """Franka's published joint limits for the Panda (joints 1 ... 7, URDF convention).

    Attributes:
        q_min_rad: Lower position limits [rad].
        q_max_rad: Upper position limits [rad].
        qd_max_rad_s: Velocity limits [rad/s].
        qdd_max_rad_s2: Acceleration limits [rad/s^2].
        jerk_max_rad_s3: Jerk limits [rad/s^3].
        tau_max_Nm: Torque limits [Nm].
        tau_rate_max_Nm_s: Torque-rate limits [Nm/s].
    """

    q_min_rad: FloatArray
    q_max_rad: FloatArray
    qd_max_rad_s: FloatArray
    qdd_max_rad_s2: FloatArray
    jerk_max_rad_s3: FloatArray
    tau_max_Nm: FloatArray
    tau_rate_max_Nm_s: FloatArray


ROBOTS = ("panda", "fr3")
"""The arms pandapen knows: the Panda, and the Franka Research 3 (the Panda's kinematics)."""


@cache
def published_limits(robot: str = "panda") -> PublishedLimits:
    """Read the limits shipped with pandapen (``pandapen/data/<robot>_joint_limits.csv``).

    For the Panda the URDF carries the position, velocity and torque limits; acceleration,
    jerk and torque-rate limits come only from this table. For the FR3 every limit does.

    Args:
        robot: ``"panda"`` or ``"fr3"``.

    Raises:
        InvalidParameterError: If the robot is unknown.
    """
    if robot not in ROBOTS:
        raise InvalidParameterError("robot", robot, " or ".join(ROBOTS))
    names = [field.name for field in fields(PublishedLimits)]
    return PublishedLimits(**joint_table(f"{robot}_joint_limits.csv", names))
