"""Could a real Panda execute this trace? Every joint limit, and the Jacobian's conditioning.

Position, velocity and torque limits are the URDF's (in the model's joint convention);
acceleration, jerk and torque-rate limits are Franka's published ones. The motion is checked as
executed from rest to rest (``checks.motion.joint_motion``); torques are the full inverse
dynamics, quasi-static part plus inertial part, with the board's wrench on the pen.
Conditioning is judged like MoveIt Servo: a slow-down band from a condition number of
about 17, a halt from about 30.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.checks.collisions import DEFAULT_FLOOR_Z_M, CollisionReport, check_collisions
from pandapen.checks.limits import (
    LimitViolation,
    find_violations,
    joint_limit_violations,
    torque_rate_of,
)
from pandapen.checks.motion import JointMotion, joint_motion
from pandapen.checks.statics import TorqueProfile, Wrench, torque_profile
from pandapen.errors import InvalidParameterError
from pandapen.robot.limits import published_limits
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.robot.velocity_limits import joint_velocity_limits, velocity_fraction
from pandapen.tracking.conditioning import (
    DEFAULT_HALT_CONDITION,
    DEFAULT_SLOWDOWN_CONDITION,
    Conditioning,
    condition_band,
    conditioning,
)
from pandapen.tracking.trace import Trace

__all__ = [
    "FeasibilityReport",
    "JointUsage",
    "check_feasibility",
    "motion_limit_violations",
]


@dataclass(frozen=True)
class JointUsage:
    """What one joint uses of its limits along the motion (peaks are absolute values).

    Attributes:
        joint: ``q1`` ... ``q7``.
        q_min_rad: Lowest position reached [rad].
        q_max_rad: Highest position reached [rad].
        q_lower_rad: Lower position limit [rad].
        q_upper_rad: Upper position limit [rad].
        qd_peak_rad_s: Peak speed [rad/s].
        qd_limit_rad_s: Velocity limit [rad/s].
        qdd_peak_rad_s2: Peak acceleration [rad/s^2].
        qdd_limit_rad_s2: Acceleration limit [rad/s^2].
        jerk_peak_rad_s3: Peak jerk [rad/s^3].
        jerk_limit_rad_s3: Jerk limit [rad/s^3].
        tau_peak_Nm: Peak torque of the full dynamics, NaN without masses [Nm].
        tau_limit_Nm: Torque limit [Nm].
        tau_rate_peak_Nm_s: Peak rate of change of that torque, NaN without masses [Nm/s].
        tau_rate_limit_Nm_s: Torque-rate limit [Nm/s].
    """

    joint: str
    q_min_rad: float
    q_max_rad: float
    q_lower_rad: float
    q_upper_rad: float
    qd_peak_rad_s: float
    qd_limit_rad_s: float
    qdd_peak_rad_s2: float
    qdd_limit_rad_s2: float
    jerk_peak_rad_s3: float
    jerk_limit_rad_s3: float
    tau_peak_Nm: float
    tau_limit_Nm: float
    tau_rate_peak_Nm_s: float
    tau_rate_limit_Nm_s: float


@dataclass(frozen=True)
class FeasibilityReport:
    """Everything a real Panda would object to along a trace.

    Attributes:
        joints: Per-joint usage of every limit.
        violations: Every limit broken, with the first time it is broken.
        conditioning: The Jacobian's conditioning along the path.
        motion: The motion checked, from rest to rest.
        velocity_fraction: Each sample's velocity as a fraction of its limit in its
            direction at that position (the FR3's depend on it), (N + 1, 7): 1 at the
            upper limit, -1 at the lower.
        torques: The torques checked, or None for a model without masses.
        collisions: The floor, self-collision and board clearances, or None when not
            checked (a model without collision geometry, or not asked for).
        robot: The arm whose limits were checked, as it is called (``"Panda"``, ``"FR3"``).
    """

    joints: tuple[JointUsage, ...]
    violations: tuple[LimitViolation, ...]
    conditioning: Conditioning
    motion: JointMotion
    velocity_fraction: FloatArray
    torques: TorqueProfile | None
    collisions: CollisionReport | None = None
    robot: str = "Panda"

    def joint(self, name: str) -> JointUsage:
        """The usage of joint ``name`` (``"q5"``).

        Raises:
            InvalidParameterError: If there is no such joint.
        """
        for usage in self.joints:
            if usage.joint == name:
                return usage
        raise InvalidParameterError("joint", name, ", ".join(u.joint for u in self.joints))

    @property
    def peak_velocity_fraction(self) -> tuple[float, str, float]:
        """The largest velocity against its limit at its position: (fraction, joint, t [s])."""
        used = np.abs(self.velocity_fraction)
        k, j = np.unravel_index(int(np.argmax(used)), used.shape)
        return float(used[k, j]), JOINT_NAMES[int(j)], float(self.motion.t_s[k])

    @property
    def feasible(self) -> bool:
        """True when no limit is broken, nothing collides, and no halt-band conditioning."""
        collides = self.collisions is not None and not self.collisions.ok
        return not self.violations and not collides and self.conditioning.first_halt_time_s is None

    @property
    def first_failure(self) -> str | None:
        """The limit that fails first, in words, or None when the motion is feasible."""
        first = self._first()
        return None if first is None else first[1]

    @property
    def first_failure_kind(self) -> str | None:
        """What kind of check fails first, or None when the motion is feasible.

        A quantity (``"position"``, ``"velocity"``, ``"acceleration"``, ``"jerk"``,
        ``"effort"``, ``"effort rate"``), ``"conditioning"``, or a collision
        (``"floor collision"``, ``"self collision"``, ``"board collision"``).
        """
        first = self._first()
        return None if first is None else first[0]

    def _first(self) -> tuple[str, str] | None:
        order = ("position", "velocity", "acceleration", "jerk", "effort", "effort rate")
        events = [
            (v.first_time_s, order.index(v.quantity), v.quantity, v.describe())
            for v in self.violations
        ]
        halt = self.conditioning.first_halt_time_s
        if halt is not None:
            events.append(
                (
                    halt,
                    len(order),
                    "conditioning",
                    f"the Jacobian's condition number reaches {self.conditioning.halt_condition:g}"
                    f" (halt) at t = {halt:.3f} s",
                )
            )
        if self.collisions is not None and self.collisions.first_collision is not None:
            hit = self.collisions.first_collision
            kind = f"{hit.kind} collision"
            events.append((hit.time_s, len(order) + 1, kind, f"{kind}: {hit.describe()}"))
        if not events:
            return None
        _, _, kind, words = min(events)
        return kind, words


def check_feasibility(
    model: PenModel,
    trace: Trace,
    wrench: Wrench | None = None,
    *,
    slowdown_condition: float = DEFAULT_SLOWDOWN_CONDITION,
    halt_condition: float = DEFAULT_HALT_CONDITION,
    collisions: bool = True,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
) -> FeasibilityReport:
    """Check a trace against every joint limit and the Jacobian's conditioning.

    Args:
        model: The model the trace was made with.
        trace: The traced circle.
        wrench: The board's wrench on the pen, for the torques; the seed's by default.
        slowdown_condition: Condition number where the slow-down band starts.
        halt_condition: Condition number where a controller halts.
        collisions: Check the floor, self-collisions and the board (``check_collisions``;
            skipped for a model without collision geometry).
        floor_z_m: Height of the floor [m].

    Returns:
        The report. Torques are left out (NaN, no effort check) for a model without masses.

    Raises:
        InvalidParameterError: If a threshold is not positive or slow-down exceeds halt.
    """
    slowdown, halt = condition_band(slowdown_condition, halt_condition)
    motion = joint_motion(model, trace)
    published = published_limits(model.robot)
    t = motion.t_s
    velocity, effort = model.velocity_limits_rad_s, model.effort_limits_Nm
    acceleration, jerk = published.qdd_max_rad_s2, published.jerk_max_rad_s3
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    torques = torque_profile(model, trace, wrench) if model.has_inertia else None
    tau_peak = np.full(len(JOINT_NAMES), math.nan)
    tau_rate_peak = np.full(len(JOINT_NAMES), math.nan)
    torque_rate = published.tau_rate_max_Nm_s
    full = None if torques is None else torques.full_dynamics_Nm
    violations = joint_limit_violations(model, motion, full)
    if full is not None:
        tau_peak = np.abs(full).max(axis=0)
        tau_rate_peak = np.abs(torque_rate_of(t, full)).max(axis=0)

    def peak(values: FloatArray) -> FloatArray:
        return np.asarray(np.abs(values).max(axis=0), dtype=np.float64)

    usage = tuple(
        JointUsage(
            joint=name,
            q_min_rad=float(motion.q_rad[:, j].min()),
            q_max_rad=float(motion.q_rad[:, j].max()),
            q_lower_rad=float(lower[j]),
            q_upper_rad=float(upper[j]),
            qd_peak_rad_s=float(peak(motion.qd_rad_s)[j]),
            qd_limit_rad_s=float(velocity[j]),
            qdd_peak_rad_s2=float(peak(motion.qdd_rad_s2)[j]),
            qdd_limit_rad_s2=float(acceleration[j]),
            jerk_peak_rad_s3=float(peak(motion.jerk_rad_s3)[j]),
            jerk_limit_rad_s3=float(jerk[j]),
            tau_peak_Nm=float(tau_peak[j]),
            tau_limit_Nm=float(effort[j]),
            tau_rate_peak_Nm_s=float(tau_rate_peak[j]),
            tau_rate_limit_Nm_s=float(torque_rate[j]),
        )
        for j, name in enumerate(JOINT_NAMES)
    )
    order = {name: j for j, name in enumerate(JOINT_NAMES)}
    violations = tuple(sorted(violations, key=lambda v: (order[v.joint], v.first_time_s)))
    clearances = None
    if collisions and model.geometry == "urdf":
        clearances = check_collisions(model, trace, floor_z_m=floor_z_m)
    return FeasibilityReport(
        usage,
        violations,
        conditioning(trace, slowdown, halt),
        motion,
        velocity_fraction(model, motion.q_rad, motion.qd_rad_s),
        torques,
        clearances,
        {"panda": "Panda", "fr3": "FR3"}.get(model.robot, model.robot),
    )


def motion_limit_violations(model: PenModel, motion: JointMotion) -> tuple[LimitViolation, ...]:
    """Position and velocity violations of a rest-to-rest motion, against the robot's limits.

    Velocities are checked against the model's limits and, for an FR3, its
    position-dependent ones at each sample's position (``robot.velocity_limits``).
    """
    low, high = joint_velocity_limits(model, motion.q_rad)
    return find_violations(
        motion.t_s, motion.q_rad, model.lower_limits_rad, model.upper_limits_rad, "position", "rad"
    ) + find_violations(motion.t_s, motion.qd_rad_s, low, high, "velocity", "rad/s")
