"""Franka's published joint limits, shipped with pandapen (``robot/data``).

For the Panda the URDF carries the position, velocity and torque limits; acceleration,
jerk and torque-rate limits come only from these tables. For the FR3 every limit does.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from functools import cache

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError
from pandapen.robot._tables import joint_table

__all__ = ["ROBOTS", "PublishedLimits", "published_limits"]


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
    """Read the limits shipped with pandapen (``robot/data/<robot>_joint_limits.csv``).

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
