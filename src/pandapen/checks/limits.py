"""The Panda's joint limits, checked along a trajectory."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.checks.motion import JointMotion
from pandapen.checks.statics import TorqueProfile
from pandapen.robot.limits import published_limits
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.robot.velocity_limits import joint_velocity_limits
from pandapen.tracking.trace import Trace

__all__ = [
    "LimitReport",
    "LimitViolation",
    "check_effort_limits",
    "check_motion_limits",
    "find_violations",
    "joint_limit_violations",
    "torque_rate_of",
]


@dataclass(frozen=True)
class LimitViolation:
    """One joint quantity outside its limits somewhere along a trajectory.

    Attributes:
        joint: Joint name, ``q1`` ... ``q7``.
        quantity: ``"position"``, ``"velocity"``, ``"acceleration"``, ``"jerk"`` or
            ``"effort"``.
        unit: Unit of the values (``rad``, ``rad/s``, ``rad/s^2``, ``rad/s^3``, ``Nm``).
        lower: Lower limit (where the limits depend on the position: at the first time).
        upper: Upper limit (likewise).
        first_time_s: First time the quantity is outside the limits [s].
        worst_value: The value farthest outside the limits.
        worst_time_s: When the worst value is reached [s].
        position_dependent: Whether the limits depend on the joint position (the FR3's
            velocity limits near its position limits).
    """

    joint: str
    quantity: str
    unit: str
    lower: float
    upper: float
    first_time_s: float
    worst_value: float
    worst_time_s: float
    position_dependent: bool = False

    def describe(self) -> str:
        """One line for a user, e.g. ``q5 position reaches 6.283 rad ...``."""
        where = " (its limits at that position)" if self.position_dependent else ""
        return (
            f"{self.joint} {self.quantity} leaves [{self.lower:g}, {self.upper:g}] {self.unit}"
            f"{where} at t = {self.first_time_s:.3f} s and reaches {self.worst_value:.4g} "
            f"{self.unit} at t = {self.worst_time_s:.3f} s"
        )


@dataclass(frozen=True)
class LimitReport:
    """The limit violations found along a trajectory.

    Attributes:
        violations: Every violation, in joint order.
    """

    violations: tuple[LimitViolation, ...]

    @property
    def ok(self) -> bool:
        """True when every checked quantity stays within its limits."""
        return not self.violations

    def joints(self, quantity: str | None = None) -> tuple[str, ...]:
        """Names of the joints that break a limit (of one ``quantity``, or of any)."""
        names = {v.joint for v in self.violations if quantity in (None, v.quantity)}
        return tuple(name for name in JOINT_NAMES if name in names)


def check_motion_limits(model: PenModel, trace: Trace) -> LimitReport:
    """Check joint positions and velocities along a trace against the robot's limits.

    Velocities are the trace's own rates, against the model's limits and, for an FR3,
    its position-dependent ones (``robot.velocity_limits``).

    Args:
        model: The model the trace was made with.
        trace: The traced trajectory.

    Returns:
        Position and velocity violations, per joint.
    """
    from pandapen.robot.velocity_limits import joint_velocity_limits

    model.check_trace(trace)
    low, high = joint_velocity_limits(model, trace.q_rad)
    return LimitReport(
        find_violations(
            trace.t_s,
            trace.q_rad,
            model.lower_limits_rad,
            model.upper_limits_rad,
            "position",
            "rad",
        )
        + find_violations(trace.t_s, trace.qd_rad_s, low, high, "velocity", "rad/s")
    )


def check_effort_limits(model: PenModel, profile: TorqueProfile) -> LimitReport:
    """Check joint torques against the URDF's effort limits.

    Args:
        model: The model the torques were computed with.
        profile: The torque profile.

    Returns:
        Effort violations, per joint.
    """
    effort = model.effort_limits_Nm
    return LimitReport(
        find_violations(profile.t_s, profile.tau_Nm, -effort, effort, "effort", "Nm")
    )


def joint_limit_violations(
    model: PenModel, motion: JointMotion, full_torque_Nm: FloatArray | None = None
) -> tuple[LimitViolation, ...]:
    """Every joint limit along a rest-to-rest motion, in the order they are checked.

    Position and velocity against the robot's limits (an FR3's velocity limits at each
    sample's position), acceleration and jerk against Franka's published ones, and, given
    the torques of the full dynamics, the effort limits and the torque rate (forward
    differences over one sample, as the robot's controller sees them).

    Args:
        model: The model (its robot's limits).
        motion: The motion, from rest to rest (``motion.rest_to_rest``).
        full_torque_Nm: Joint torques of the full dynamics at each sample, (K, 7) [Nm].

    Returns:
        The violations, per quantity in the order above, each in joint order.
    """
    published = published_limits(model.robot)
    t = motion.t_s
    low, high = joint_velocity_limits(model, motion.q_rad)
    acceleration, jerk = published.qdd_max_rad_s2, published.jerk_max_rad_s3
    found = (
        find_violations(
            t, motion.q_rad, model.lower_limits_rad, model.upper_limits_rad, "position", "rad"
        )
        + find_violations(t, motion.qd_rad_s, low, high, "velocity", "rad/s")
        + find_violations(
            t, motion.qdd_rad_s2, -acceleration, acceleration, "acceleration", "rad/s^2"
        )
        + find_violations(t, motion.jerk_rad_s3, -jerk, jerk, "jerk", "rad/s^3")
    )
    if full_torque_Nm is not None:
        effort, torque_rate = model.effort_limits_Nm, published.tau_rate_max_Nm_s
        found += find_violations(t, full_torque_Nm, -effort, effort, "effort", "Nm")
        found += find_violations(
            t, torque_rate_of(t, full_torque_Nm), -torque_rate, torque_rate, "effort rate", "Nm/s"
        )
    return found


def torque_rate_of(t_s: FloatArray, torque_Nm: FloatArray) -> FloatArray:
    """The torque's rate of change, forward differences over one sample [Nm/s]."""
    dt = float((t_s[-1] - t_s[0]) / max(len(t_s) - 1, 1)) if len(t_s) > 1 else 1.0
    return np.diff(torque_Nm, axis=0, append=torque_Nm[-1:]) / dt


def find_violations(
    t_s: FloatArray,
    values: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
    quantity: str,
    unit: str,
) -> tuple[LimitViolation, ...]:
    """Per-joint violations of ``lower <= values <= upper``.

    Args:
        t_s: Sample times, (K,) [s].
        values: One column per joint ``q1 ... q7``, (K, 7).
        lower: Lower limits, (7,), or (K, 7) for limits that vary along the samples.
        upper: Upper limits, likewise.
        quantity: What the values are, e.g. ``"position"``.
        unit: Their unit, e.g. ``"rad"``.

    Returns:
        One violation per joint that leaves its limits, in joint order.
    """
    found = []
    varying = np.ndim(lower) == 2 or np.ndim(upper) == 2
    lows = np.broadcast_to(lower, np.shape(values))
    highs = np.broadcast_to(upper, np.shape(values))
    excess = np.maximum(lows - values, values - highs)
    for j, name in enumerate(JOINT_NAMES):
        outside = np.flatnonzero(excess[:, j] > 0.0)
        if outside.size == 0:
            continue
        worst, first = int(np.argmax(excess[:, j])), int(outside[0])
        found.append(
            LimitViolation(
                joint=name,
                quantity=quantity,
                unit=unit,
                lower=float(lows[first, j]),
                upper=float(highs[first, j]),
                first_time_s=float(t_s[first]),
                worst_value=float(values[worst, j]),
                worst_time_s=float(t_s[worst]),
                position_dependent=varying,
            )
        )
    return tuple(found)
