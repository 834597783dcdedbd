"""Where the arm starts: the seed's pose, a given one, or one found so the circle is feasible.

The task fixes the pen's pose at the start, S and the pen along +x; the arm configuration
that reaches it does not. With joint 3 locked, each lock value leaves a handful of
inverse-kinematics branches. ``find_start`` solves the pen pose for a grid of joint-3
lock values from several initial guesses (Pinocchio's damped Newton on the frame pose,
``log6`` error), traces the circle from every distinct solution, and keeps the one that
stays inside every position and velocity limit with the largest margin, preferring a
well-conditioned Jacobian.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._checks import FloatArray
from pandapen.errors import InfeasibleError, InvalidParameterError, PandapenError
from pandapen.feasibility import DEFAULT_HALT_CONDITION, motion_limit_violations
from pandapen.limits import LimitViolation
from pandapen.model import JOINT_NAMES, PenModel, load_model
from pandapen.motion import joint_motion
from pandapen.path import CircleSpec
from pandapen.tracking import trace_circle

__all__ = ["StartChoice", "find_start", "given_start", "pen_pose_target", "solve_start"]

_Q3 = JOINT_NAMES.index("q3")
START_TOLERANCE_M = 5e-3
"""A given start may miss S by this much; it is then refined onto S [m]."""
START_TOLERANCE_RAD = 0.05
"""... and the pen's orientation by this much [rad]."""


@dataclass(frozen=True)
class StartChoice:
    """A start configuration chosen by ``find_start`` and why.

    Attributes:
        q_rad: The full start configuration [rad], q3 at its lock value.
        margin_rad: Smallest distance to a position limit along the circle [rad].
        margin_joint: The joint that comes closest to its position limits.
        peak_speed_use: Largest |qd| / velocity limit along the circle.
        condition_max: Largest Jacobian condition number along the circle.
        candidates: Distinct configurations that reach the pen pose and were traced.
        feasible: How many of them keep the circle inside every position and velocity limit.
        reason: One sentence for the user.
    """

    q_rad: FloatArray
    margin_rad: float
    margin_joint: str
    peak_speed_use: float
    condition_max: float
    candidates: int
    feasible: int
    reason: str


def pen_pose_target(model: PenModel) -> tuple[FloatArray, FloatArray]:
    """The pen pose the task fixes: the one the seed's start pose (q3 = 0) gives.

    Args:
        model: The model; its geometry and pen decide the pose, whatever its locks.

    Returns:
        ``(position [m], rotation)`` of the pen tip in the world.
    """
    import pinocchio as pin

    data = model.full.createData()
    pin.framesForwardKinematics(model.full, data, np.array(model.start, dtype=np.float64))
    placement = data.oMf[model.full_pen_frame_id]
    return placement.translation.copy(), placement.rotation.copy()


def given_start(
    q_rad: Sequence[float] | FloatArray,
    *,
    pen_length_m: float = 0.1,
    pen_mass_kg: float = 0.0,
    geometry: str = "urdf",
) -> tuple[PenModel, FloatArray]:
    """Accept a user's start configuration if it puts the pen at the seed's pen pose.

    Joint 3 is locked at the value given. A configuration within 5 mm and 0.05 rad of
    the pose (rounded numbers, say) is refined onto it by inverse kinematics.

    Args:
        q_rad: Full start configuration [rad].
        pen_length_m: Pen length [m].
        pen_mass_kg: Pen mass [kg].
        geometry: ``"urdf"`` or ``"seed-dh"``.

    Returns:
        The model with joint 3 locked at ``q_rad[2]``, and the refined configuration.

    Raises:
        InvalidParameterError: If ``q_rad`` is malformed, q3 is outside its range, or the
            pen is not at the pose (the message says how far off it is).
    """
    from pandapen._checks import finite_vector

    q = finite_vector("start", q_rad, len(JOINT_NAMES))
    model = load_model(pen_length_m, pen_mass_kg, {"q3": float(q[_Q3])}, geometry)
    position, rotation = pen_pose_target(model)
    reached, orientation = model.pen_tip_pose(q)
    distance = float(np.linalg.norm(reached - position))
    cosine = (np.trace(rotation.T @ orientation) - 1.0) / 2.0
    angle = float(np.arccos(np.clip(cosine, -1.0, 1.0)))
    refined = None
    if distance <= START_TOLERANCE_M and angle <= START_TOLERANCE_RAD:
        refined = solve_start(model, q, position, rotation)
    if refined is None:
        target = ", ".join(f"{v:.4f}" for v in position)
        raise InvalidParameterError(
            "--start",
            ",".join(f"{v:g}" for v in q),
            f"a configuration with the pen tip at S = ({target}) m pointing along +x; "
            f"this one puts it {distance:.3g} m and {angle:.3g} rad away",
        )
    return model, refined


def solve_start(
    model: PenModel,
    guess_rad: Sequence[float] | FloatArray,
    position_in_world: FloatArray,
    rotation_in_world: FloatArray,
    *,
    iterations: int = 200,
    tolerance: float = 1e-11,
) -> FloatArray | None:
    """Inverse kinematics of the pen pose with the model's locked joints at their values.

    Damped Newton steps on the frame error ``log6(oMf^-1 oMdes)`` with the local frame
    Jacobian, clamped to the position limits.

    Args:
        model: The model, joint 3 locked at the value wanted.
        guess_rad: Full initial configuration [rad].
        position_in_world: Pen-tip position to reach [m].
        rotation_in_world: Pen-tip orientation to reach.
        iterations: Newton iterations at most.
        tolerance: Pose error accepted (norm of the 6-vector log) [m, rad].

    Returns:
        The full configuration, or None if the iterations did not converge.
    """
    import pinocchio as pin

    reduced, frame = model.reduced, model.pen_frame_id
    data = reduced.createData()
    target = pin.SE3(np.asarray(rotation_in_world), np.asarray(position_in_world))
    lower, upper = reduced.lowerPositionLimit, reduced.upperPositionLimit
    q = np.clip(model.free(model.check_configuration(guess_rad, "guess")), lower, upper)
    for _ in range(iterations):
        pin.framesForwardKinematics(reduced, data, q)
        offset = data.oMf[frame].actInv(target)
        error = pin.log6(offset).vector
        if np.linalg.norm(error) < tolerance:
            full = model.seed_start()
            for name, value in model.locked_joints:
                full[JOINT_NAMES.index(name)] = value
            full[list(model.free_indices)] = q
            return full
        jacobian = pin.computeFrameJacobian(reduced, data, q, frame, pin.LOCAL)
        jacobian = pin.Jlog6(offset.inverse()) @ jacobian
        step = np.linalg.solve(jacobian.T @ jacobian + 1e-10 * np.eye(len(q)), jacobian.T @ error)
        q = np.clip(q + step, lower, upper)
    return None


def find_start(
    spec: CircleSpec | None = None,
    *,
    pen_length_m: float = 0.1,
    pen_mass_kg: float = 0.0,
    geometry: str = "urdf",
    lock_values_rad: Sequence[float] | None = None,
    guesses_per_lock: int = 8,
    halt_condition: float = DEFAULT_HALT_CONDITION,
    seed: int = 0,
) -> tuple[PenModel, StartChoice]:
    """Search the start configurations that put the pen at the seed's pose for a feasible one.

    Args:
        spec: The circle to draw; defaults to ``CircleSpec()``.
        pen_length_m: Pen length [m].
        pen_mass_kg: Pen mass [kg].
        geometry: ``"urdf"`` or ``"seed-dh"``.
        lock_values_rad: Joint-3 lock values to try [rad]; by default 15 values across
            its range (0, the seed's, among them).
        guesses_per_lock: Random initial guesses per lock value, besides the seed's pose.
        halt_condition: Condition numbers below this are preferred.
        seed: Seed of the random guesses (the search is deterministic).

    Returns:
        The model with joint 3 locked at the chosen value, and the choice.

    Raises:
        InfeasibleError: If no start keeps the circle inside the limits; the message
            names the limit that fails first for the best candidate.
    """
    spec = CircleSpec() if spec is None else spec
    reference = load_model(pen_length_m, pen_mass_kg, geometry=geometry)
    position, rotation = pen_pose_target(reference)
    q3_lower, q3_upper = (
        reference.full.lowerPositionLimit[_Q3],
        reference.full.upperPositionLimit[_Q3],
    )
    values = (
        np.linspace(q3_lower + 0.1, q3_upper - 0.1, 15)
        if lock_values_rad is None
        else np.asarray(lock_values_rad, dtype=np.float64)
    )
    rng = np.random.default_rng(seed)
    screening = CircleSpec(spec.radius_m, spec.period_s, min(spec.steps, 250), spec.timing)
    found: list[tuple[tuple[bool, float, float], PenModel, FloatArray]] = []
    closest: tuple[float, LimitViolation] | None = None
    tried = 0
    for value in values:
        try:
            model = load_model(pen_length_m, pen_mass_kg, {"q3": float(value)}, geometry)
        except InvalidParameterError:
            continue
        solutions: list[FloatArray] = []
        guesses = [model.seed_start()] + [
            rng.uniform(model.lower_limits_rad, model.upper_limits_rad)
            for _ in range(guesses_per_lock)
        ]
        for guess in guesses:
            guess[_Q3] = value
            q = solve_start(model, guess, position, rotation)
            if q is None or any(np.abs(q - other).max() < 1e-3 for other in solutions):
                continue
            solutions.append(q)
        for q in solutions:
            tried += 1
            screened = _screen(model, screening, q)
            if screened is None:
                continue
            if screened.violations:
                first = min(screened.violations, key=lambda v: v.first_time_s)
                if closest is None or first.first_time_s > closest[0]:
                    closest = (first.first_time_s, first)
                continue
            condition = screened.condition_max
            found.append(((condition < halt_condition, screened.margin_rad, -condition), model, q))
    # The best candidates first; each is confirmed at the full resolution of the circle.
    for _, model, q in sorted(found, key=lambda item: item[0], reverse=True):
        confirmed = _screen(model, spec, q)
        if confirmed is None or confirmed.violations:
            continue
        reason = (
            f"joint 3 locked at {q[_Q3]:+.3f} rad: of {tried} configurations that put the pen "
            f"at S pointing along +x, {len(found)} keep the circle inside every position and "
            f"velocity limit; this one has the largest margin to the position limits "
            f"({confirmed.margin_rad:.3f} rad, {confirmed.margin_joint}), peak speed "
            f"{confirmed.peak_speed_use:.0%} of the limit and condition number at most "
            f"{confirmed.condition_max:.3g}"
        )
        return model, StartChoice(
            q,
            confirmed.margin_rad,
            confirmed.margin_joint,
            confirmed.peak_speed_use,
            confirmed.condition_max,
            tried,
            len(found),
            reason,
        )
    detail = "" if closest is None else f"; the best start fails first: {closest[1].describe()}"
    raise InfeasibleError(
        f"no start configuration keeps the circle (r = {spec.radius_m:g} m, "
        f"T = {spec.period_s:g} s) inside the position and velocity limits: "
        f"{tried} configurations reaching the pen pose tried{detail}"
    )


@dataclass(frozen=True)
class _Screened:
    """What the search looks at in a trace from one candidate start."""

    violations: tuple[LimitViolation, ...]
    margin_rad: float
    margin_joint: str
    peak_speed_use: float
    condition_max: float


def _screen(model: PenModel, spec: CircleSpec, q: FloatArray) -> _Screened | None:
    """Trace the circle from ``q``; its position and velocity violations, margin, speed.

    Returns None when the circle cannot be traced from ``q`` at all.
    """
    try:
        trace = trace_circle(model, spec, q_start=q)
    except PandapenError:
        return None
    motion = joint_motion(trace)
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    velocity = model.velocity_limits_rad_s
    violations = motion_limit_violations(model, motion)
    free = list(model.free_indices)
    gap = np.minimum(motion.q_rad - lower, upper - motion.q_rad)[:, free].min(axis=0)
    worst = int(np.argmin(gap))
    return _Screened(
        violations,
        float(gap[worst]),
        JOINT_NAMES[free[worst]],
        float((np.abs(motion.qd_rad_s) / velocity).max()),
        float(trace.condition_number.max()),
    )
