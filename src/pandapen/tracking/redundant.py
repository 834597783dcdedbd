"""Tracking with all seven joints: the pen's task within the joint limits, margins kept.

The pen's task is its tip's position and its axis, five numbers, when its roll about its
own axis is free (a drawing's pen is round: ``PenPath.roll_free``), or its whole pose,
six, when it is held (the seed's circle). Seven joints leave a null space of two (or
one) dimensions. Each step asks the pen to move as the closed-loop tracker does (the
step along the path plus pose feedback) and resolves the redundancy by saturation in the
null space (SNS, Flacco, De Luca and Khatib 2012), simplified:

1. the least-norm step ``dq = J^+ dx + (I - J^+ J) z``, where ``z`` pulls each joint
   towards the middle of its range (the gradient of sum ((q_i - mid_i) / half_i)^4),
   in proportion to the path's length covered by the step (so that the joint path
   q(s) does not depend on the time law: at rest nothing is pulled);
2. every joint has a box for this step: its velocity limit (an FR3's at its position)
   times dt, and at most a fraction of its distance to each position limit (so it slows
   down as it nears one);
3. while a joint leaves its box, the one that leaves it most is held at its bound and the
   task is solved again with the others.

Each sample is then corrected onto the path by least-norm Newton steps (as the square
tracker does) to 1e-10. If fewer joints remain free than the task has rows, the task
cannot be met within the limits; the step is clipped to the boxes and the pen leaves the
path, which the tracking check reports with the time, the joint and the reason.

The pseudo-inverse is J^T (J J^T)^-1, solved on the 5 x 5 (or 6 x 6) J J^T: a fraction
of an SVD's cost, exact while J has full rank (the conditioning check stops the trace well
before it loses it). ``batch.track_redundant_many`` follows one path from many starts at
once (a start search's screening) with the same steps as arrays.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from pandapen._validation import FloatArray, nonnegative_float, positive_float
from pandapen.errors import BoundHeldError, InvalidParameterError, TrackingError
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.robot.velocity_limits import velocity_bounds, velocity_envelope
from pandapen.tracking.checks import check_path_start, check_reach
from pandapen.tracking.record import Record, finished_trace
from pandapen.tracking.sns import saturated_step
from pandapen.tracking.square import (
    CORRECTED_ERROR,
    CORRECTION_ITERATIONS,
    CORRECTION_TOLERANCE,
    DEFAULT_MAX_CONDITION_NUMBER,
    DEFAULT_MAX_POSITION_ERROR_M,
)
from pandapen.tracking.task import (
    cross,
    in_task_rows,
    pseudo_solve,
    task_jacobian,
)
from pandapen.tracking.trace import Trace

__all__ = [
    "DEFAULT_NULL_SPACE_GAIN",
    "LIMIT_APPROACH",
    "path_steps",
    "step_box",
    "track_redundant",
    "tracking_bounds",
]

DEFAULT_NULL_SPACE_GAIN = 20.0
"""Gain of the pull towards mid-range per metre of path [1/m]: a joint at its limit is
pulled back by 20 mrad (per unit of half range) for each millimetre the pen moves, a
joint halfway there by 1/8 of that."""

LIMIT_APPROACH = 0.2
"""Fraction of the distance to a position limit a joint may cover in one step."""


def tracking_bounds(
    model: PenModel, null_space_gain: float, max_position_error_m: float, max_condition: float
) -> tuple[float, float, float]:
    """The null-space gain, error and condition bounds checked, all seven joints free.

    Raises:
        InvalidParameterError: If one is out of range or the model locks a joint.
    """
    gain = nonnegative_float("null_space_gain", null_space_gain)
    tolerance = positive_float("max_position_error_m", max_position_error_m)
    condition = positive_float("max_condition_number", max_condition)
    if model.reduced.nv != len(JOINT_NAMES):
        raise InvalidParameterError(
            "locked_joints", dict(model.locked_joints), "none (all seven joints free)"
        )
    return gain, tolerance, condition


def path_steps(path: PenPath) -> tuple[FloatArray, FloatArray]:
    """Each sample's step along the path, (K, 3) [m], and their lengths (K,) [m].

    The step to the next sample (the last one's: its velocity times the period); the pull
    to mid-range follows their lengths, not time.
    """
    step = np.zeros((path.samples, 3))
    step[:-1] = np.diff(path.position_in_world, axis=0)
    step[-1] = path.velocity_in_world[-1] * path.dt_s
    return step, np.linalg.norm(step, axis=1)


def step_box(
    model: PenModel, dt_s: float, velocity_limited: bool
) -> Callable[[FloatArray], tuple[FloatArray, FloatArray]]:
    """Each joint's box for one step, from its position q, (7,) or (K, 7) [rad].

    ``LIMIT_APPROACH`` of its distance to each position limit, and with
    ``velocity_limited`` its velocity limit (an FR3's at its position) times ``dt_s``.
    """
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    speed = np.asarray(model.velocity_limits_rad_s, dtype=np.float64) * dt_s
    varying = velocity_envelope(model.robot) is not None

    def box(q: FloatArray) -> tuple[FloatArray, FloatArray]:
        low, high = LIMIT_APPROACH * (lower - q), LIMIT_APPROACH * (upper - q)
        if varying and velocity_limited:
            slowest, fastest = (
                v.reshape(q.shape) for v in velocity_bounds(model, q.reshape(-1, 7))
            )
            return np.maximum(slowest * dt_s, low), np.minimum(fastest * dt_s, high)
        if velocity_limited:
            return np.maximum(-speed, low), np.minimum(speed, high)
        return low, high

    return box


def track_redundant(
    model: PenModel,
    path: PenPath,
    *,
    q_start: Sequence[float] | FloatArray | None = None,
    null_space_gain: float = DEFAULT_NULL_SPACE_GAIN,
    max_position_error_m: float = DEFAULT_MAX_POSITION_ERROR_M,
    max_condition_number: float = DEFAULT_MAX_CONDITION_NUMBER,
    correct: bool = True,
    velocity_limited: bool = True,
    stop_early: bool = False,
) -> Trace:
    """Follow a pen path with all seven joints, within their position and velocity limits.

    Args:
        model: The model with no locked joint (``load_model(locked_joints={})``).
        path: The pen path; its first pose must be the pen's pose at ``q_start`` (its
            axis only, when the path leaves the pen's roll free).
        q_start: Full start configuration [rad]; defaults to the seed's start pose.
        null_space_gain: Gain of the joint-limit term per metre of path [1/m]; 0 gives
            pure least norm.
        max_position_error_m: Largest position error accepted before the correction [m].
        max_condition_number: Largest condition number of the task Jacobian accepted.
        correct: Correct each sample onto the path (False: the feedback alone, a quick
            coarse trace within ``max_position_error_m``).
        velocity_limited: Hold each step within the joint velocity limits times the
            sample period (False for a path whose time is a mere index: a drawing
            sampled on its arc length, whose time law comes after).
        stop_early: A screening trace: stop at the first step whose task cannot be met
            within the joint bounds (``BoundHeldError``: a start whose path runs into a
            joint's bound has no margin there), and at the first sample the pen is off
            the path by more than ``max_position_error_m`` (the error the whole trace
            would raise, raised there).

    Returns:
        The trace; its Jacobians are 6 x 7, its ``task_jacobian`` 5 x 7 or 6 x 7.

    Raises:
        InvalidParameterError: If a parameter is out of range or a joint is locked.
        SingularityError: If the task Jacobian loses rank along the path.
        TrackingError: If the pen leaves the path (naming the joints held at a bound).
    """
    import pinocchio as pin

    gain, tolerance, max_condition = tracking_bounds(
        model, null_space_gain, max_position_error_m, max_condition_number
    )
    reduced = model.reduced
    q = model.check_configuration(model.seed_start() if q_start is None else q_start).copy()
    roll_free = bool(path.roll_free)
    check_path_start(model, path, q, axis_only=roll_free)
    check_reach(model, path)
    data = reduced.createData()
    frame, world_aligned = model.pen_frame_id, pin.LOCAL_WORLD_ALIGNED
    rotation_des = np.asarray(path.rotation_in_world, dtype=np.float64)
    axis_des = rotation_des[:, 2]
    rows = 5 if roll_free else 6

    n, dt = path.samples - 1, path.dt_s
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    middle, half4 = 0.5 * (lower + upper), (0.5 * (upper - lower)) ** 4
    box = step_box(model, dt, velocity_limited)
    x_des = path.position_in_world
    step_des, travelled = path_steps(path)
    q_out = np.empty((n + 1, 7))
    dq_out = np.empty((n + 1, 7))
    error = np.empty((n + 1, rows))
    position_error = np.empty(n + 1)
    pen_axis = np.empty((n + 1, 3))
    jacobian = np.empty((n + 1, 6, 7))
    tasks = np.empty((n + 1, rows, 7))
    compensation = np.zeros(rows)
    blocked: tuple[int, tuple[str, ...]] | None = None
    q_out[:] = np.nan
    placement = data.oMf[frame]

    def measure(k: int, q: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The Jacobian at ``q`` and the pose error there (``placement`` follows it)."""
        jac = pin.computeFrameJacobian(reduced, data, q, frame, world_aligned)
        e = np.empty(rows)
        e[:3] = x_des[k] - placement.translation
        rotation = placement.rotation
        if roll_free:
            e[3:] = rotation[:, :2].T @ cross(rotation[:, 2], axis_des)
        else:
            e[3:] = pin.log3(rotation_des @ rotation.T)
        return jac, e

    stray: int | None = None
    with np.errstate(all="ignore"):
        for k in range(n + 1):
            jac, e = measure(k, q)
            task = task_jacobian(jac, placement.rotation, roll_free)
            if correct and not np.abs(e).max() > tolerance:  # on the path: correct to 1e-10
                for _ in range(CORRECTION_ITERATIONS):
                    if not np.abs(e).max() > CORRECTION_TOLERANCE:
                        break
                    q = np.clip(q + pseudo_solve(task, in_task_rows(e)), lower, upper)
                    jac, e = measure(k, q)
                    task = task_jacobian(jac, placement.rotation, roll_free)
            jacobian[k], tasks[k], q_out[k], error[k] = jac, task, q, e
            position_error[k] = math.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
            pen_axis[k] = placement.rotation[:, 2]
            if stop_early and not position_error[k] <= tolerance:
                stray = k  # off the path: the checks below fail at k or before it
                break
            if k < n:
                compensation += e
                goal = e + compensation
                goal[:3] += step_des[k]
            else:
                goal = np.zeros(rows)
                goal[:3] = step_des[k]
            pull = (-gain * travelled[k]) * (q - middle) ** 3 / half4
            low, high = box(q)
            try:
                dq, held = saturated_step(task, in_task_rows(goal), pull, low, high)
            except np.linalg.LinAlgError:  # no least-squares step either (not finite)
                raise TrackingError(
                    float(path.t_s[k]),
                    k,
                    float(position_error[k]),
                    "the task cannot be met: no finite joint step reaches it",
                ) from None
            if held and blocked is None:
                blocked = (k, held)
                if stop_early:
                    raise BoundHeldError(float(path.t_s[k]), k, float(position_error[k]), held)
            dq_out[k] = dq
            q = q + dq

    limit = CORRECTED_ERROR if correct else tolerance
    record = Record(jacobian, tasks, q_out, error, position_error, pen_axis, dq_out)
    found = finished_trace(model, path, record, (stray, blocked), limit, max_condition)
    if isinstance(found, TrackingError):
        raise found
    return found
