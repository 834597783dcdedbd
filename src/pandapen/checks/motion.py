"""The joint motion a Panda would execute: the samples from rest to rest, differenced.

A trace gives joint positions at N + 1 samples. A real arm starts and ends at rest, so
the executed motion is those samples held still before t = 0 and after t = T; its
velocity, acceleration and jerk are finite differences of them, as a position-
controlled arm sees them. With the seed's constant timing the velocity jumps at both
ends, which shows as an acceleration of about (jump / dt): unbounded as dt shrinks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace

__all__ = ["JointMotion", "joint_motion", "rest_rates", "rest_to_rest"]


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
    return rest_to_rest(trace.t_s, trace.q_rad)


def rest_to_rest(t_s: FloatArray, q_rad: FloatArray) -> JointMotion:
    """Joint samples at a uniform rate held at rest before and after, differenced.

    Args:
        t_s: Sample times, uniform, (K,) [s].
        q_rad: Joint positions, (K, 7) [rad].

    Returns:
        The motion: forward differences for the velocity (zero at the last sample),
        backward ones from rest for the acceleration and the jerk.
    """
    q = np.asarray(q_rad, dtype=np.float64)
    dt = float((t_s[-1] - t_s[0]) / max(len(t_s) - 1, 1)) if len(t_s) > 1 else 1.0
    velocity = np.zeros_like(q)
    velocity[:-1] = np.diff(q, axis=0) / dt
    acceleration = np.diff(velocity, axis=0, prepend=0.0) / dt
    jerk = np.diff(acceleration, axis=0, prepend=0.0) / dt
    return JointMotion(np.asarray(t_s, dtype=np.float64), q, velocity, acceleration, jerk)


def rest_rates(q_rad: FloatArray, dt_s: float) -> tuple[FloatArray, FloatArray]:
    """Joint velocities and accelerations of samples that start and end at rest.

    Central differences between the ends, zero at the first and the last sample, where
    the arm stands still (a forward difference there would give the first step's speed).

    Args:
        q_rad: Joint positions, (K, 7) [rad].
        dt_s: Sample period [s].

    Returns:
        ``(qd [rad/s], qdd [rad/s^2])``, each (K, 7).
    """
    q = np.asarray(q_rad, dtype=np.float64)
    velocity = np.zeros_like(q)
    acceleration = np.zeros_like(q)
    if len(q) > 2:
        velocity[1:-1] = (q[2:] - q[:-2]) / (2.0 * dt_s)
        acceleration[1:-1] = (q[2:] - 2.0 * q[1:-1] + q[:-2]) / dt_s**2
    return velocity, acceleration
