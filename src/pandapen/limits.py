"""The Panda's joint limits, checked along a trajectory."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pandapen._checks import FloatArray
from pandapen.model import JOINT_NAMES, PenModel
from pandapen.statics import TorqueProfile
from pandapen.tracking import Trace

__all__ = [
    "LimitReport",
    "LimitViolation",
    "check_effort_limits",
    "check_motion_limits",
    "find_violations",
]


@dataclass(frozen=True)
class LimitViolation:
    """One joint quantity outside its limits somewhere along a trajectory.

    Attributes:
        joint: Joint name, ``q1`` ... ``q7``.
        quantity: ``"position"``, ``"velocity"``, ``"acceleration"``, ``"jerk"`` or
            ``"effort"``.
        unit: Unit of the values (``rad``, ``rad/s``, ``rad/s^2``, ``rad/s^3``, ``Nm``).
        lower: Lower limit.
        upper: Upper limit.
        first_time_s: First time the quantity is outside the limits [s].
        worst_value: The value farthest outside the limits.
        worst_time_s: When the worst value is reached [s].
    """

    joint: str
    quantity: str
    unit: str
    lower: float
    upper: float
    first_time_s: float
    worst_value: float
    worst_time_s: float

    def describe(self) -> str:
        """One line for a user, e.g. ``q5 position reaches 6.283 rad ...``."""
        return (
            f"{self.joint} {self.quantity} leaves [{self.lower:g}, {self.upper:g}] {self.unit} "
            f"at t = {self.first_time_s:.3f} s and reaches {self.worst_value:.4g} {self.unit} "
            f"at t = {self.worst_time_s:.3f} s"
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
    """Check joint positions and velocities along a trace against the URDF's limits.

    Args:
        model: The model the trace was made with.
        trace: The traced trajectory.

    Returns:
        Position and velocity violations, per joint.
    """
    velocity = model.velocity_limits_rad_s
    return LimitReport(
        find_violations(
            trace.t_s,
            trace.q_rad,
            model.lower_limits_rad,
            model.upper_limits_rad,
            "position",
            "rad",
        )
        + find_violations(trace.t_s, trace.qd_rad_s, -velocity, velocity, "velocity", "rad/s")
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
        lower: Lower limits, (7,).
        upper: Upper limits, (7,).
        quantity: What the values are, e.g. ``"position"``.
        unit: Their unit, e.g. ``"rad"``.

    Returns:
        One violation per joint that leaves its limits, in joint order.
    """
    found = []
    excess = np.maximum(lower - values, values - upper)
    for j, name in enumerate(JOINT_NAMES):
        outside = np.flatnonzero(excess[:, j] > 0.0)
        if outside.size == 0:
            continue
        worst = int(np.argmax(excess[:, j]))
        found.append(
            LimitViolation(
                joint=name,
                quantity=quantity,
                unit=unit,
                lower=float(lower[j]),
                upper=float(upper[j]),
                first_time_s=float(t_s[outside[0]]),
                worst_value=float(values[worst, j]),
                worst_time_s=float(t_s[worst]),
            )
        )
    return tuple(found)
