"""Tracking with all seven joints: the pen's six-dimensional task within the joint limits.

With joint 3 free the 6 x 7 Jacobian leaves a one-dimensional null space. Each step asks
the pen to move as the closed-loop tracker does (``square.track_square``: the step
along the path plus pose feedback) and resolves the redundancy by saturation in the null
space (SNS, Flacco, De Luca and Khatib 2012), simplified:

1. the least-norm step ``dq = J^+ dx + (I - J^+ J) z``, where ``z`` pulls each joint
   towards the middle of its range (the gradient of sum ((q_i - mid_i) / half_i)^4),
   scaled by the pen's speed relative to its peak so that it follows the time law;
2. every joint has a box for this step: its velocity limit times dt, and at most a
   fraction of its distance to each position limit (so it slows down as it nears one);
3. while a joint leaves its box, the one that leaves it most is held at its bound and the
   task is solved again with the others.

If fewer than six joints remain free the task cannot be met within the limits; the step
is then clipped to the boxes and the pen leaves the path, which the tracking check
reports with the time and the reason.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pandapen._validation import FloatArray, nonnegative_float, positive_float
from pandapen.errors import InvalidParameterError, TrackingError
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.robot.velocity_limits import velocity_bounds, velocity_envelope
from pandapen.tracking.checks import check_path_start, check_reach, check_tracking
from pandapen.tracking.square import (
    CORRECTED_ERROR,
    CORRECTION_ITERATIONS,
    CORRECTION_TOLERANCE,
    DEFAULT_MAX_CONDITION_NUMBER,
    DEFAULT_MAX_POSITION_ERROR_M,
)
from pandapen.tracking.trace import Trace

__all__ = ["DEFAULT_NULL_SPACE_GAIN", "track_redundant"]

DEFAULT_NULL_SPACE_GAIN = 1.0
"""Gain of the pull towards mid-range [1/s]: a joint at its limit is pulled back at
1 rad/s per unit of half range, a joint halfway there at 1/8 of that."""

LIMIT_APPROACH = 0.2
"""Fraction of the distance to a position limit a joint may cover in one step."""


def track_redundant(
    model: PenModel,
    path: PenPath,
    *,
    q_start: Sequence[float] | FloatArray | None = None,
    null_space_gain: float = DEFAULT_NULL_SPACE_GAIN,
    max_position_error_m: float = DEFAULT_MAX_POSITION_ERROR_M,
    max_condition_number: float = DEFAULT_MAX_CONDITION_NUMBER,
) -> Trace:
    """Follow a pen path with all seven joints, within their position and velocity limits.

    Each step is the least-norm joint motion for the pen's (closed-loop) pose step plus a
    pull towards mid-range in the null space, every joint boxed by its velocity limit and
    its distance to its position limits (saturation in the null space). Each sample is
    then corrected onto the path by least-norm Newton steps, as in ``square.track_square``.

    Args:
        model: The model with no locked joint (``load_model(locked_joints={})``).
        path: The pen path; its first pose must be the pen's pose at ``q_start``.
        q_start: Full start configuration [rad]; defaults to the seed's start pose.
        null_space_gain: Gain of the joint-limit term [1/s]; 0 gives pure least norm.
        max_position_error_m: Largest position error accepted before the correction [m].
        max_condition_number: Largest condition number of the 6 x 7 Jacobian accepted.

    Returns:
        The trace; its Jacobians are 6 x 7.

    Raises:
        InvalidParameterError: If a parameter is out of range or a joint is locked.
        SingularityError: If the Jacobian loses rank along the path.
        TrackingError: If the pen leaves the path.
    """
    import pinocchio as pin

    gain = nonnegative_float("null_space_gain", null_space_gain)
    tolerance = positive_float("max_position_error_m", max_position_error_m)
    max_condition = positive_float("max_condition_number", max_condition_number)
    reduced = model.reduced
    if reduced.nv != len(JOINT_NAMES):
        raise InvalidParameterError(
            "locked_joints", dict(model.locked_joints), "none (all seven joints free)"
        )
    q = model.check_configuration(model.seed_start() if q_start is None else q_start).copy()
    check_path_start(model, path, q)
    check_reach(model, path)
    data = reduced.createData()
    frame, world_aligned = model.pen_frame_id, pin.LOCAL_WORLD_ALIGNED
    rotation_des = np.asarray(path.rotation_in_world, dtype=np.float64)

    n, dt = path.samples - 1, path.dt_s
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    middle, half = 0.5 * (lower + upper), 0.5 * (upper - lower)
    speed = model.velocity_limits_rad_s
    varying = velocity_envelope(model.robot) is not None
    # The pull follows the time law, so that with smooth timing it also starts from rest.
    pen_speed = np.linalg.norm(path.velocity_in_world, axis=1)
    pace = pen_speed / max(float(pen_speed.max()), 1e-300)
    x_des = path.position_in_world
    step_des = np.zeros((n + 1, 6))
    step_des[:-1, :3] = np.diff(x_des, axis=0)
    step_des[-1, :3] = path.velocity_in_world[-1] * dt
    q_out = np.empty((n + 1, 7))
    dq_out = np.empty((n + 1, 7))
    tip = np.empty((n + 1, 3))
    error = np.empty((n + 1, 6))
    jacobian = np.empty((n + 1, 6, 7))
    compensation = np.zeros(6)
    blocked: tuple[int, tuple[str, ...]] | None = None
    q_out[:] = np.nan

    def pose_error(e: FloatArray) -> None:
        placement = pin.updateFramePlacement(reduced, data, frame)
        e[:3] = x_des[k] - placement.translation
        e[3:] = pin.log3(rotation_des @ placement.rotation.T)

    with np.errstate(all="ignore"):
        for k in range(n + 1):
            jac = pin.computeFrameJacobian(reduced, data, q, frame, world_aligned)
            e = error[k]
            pose_error(e)
            if not np.abs(e).max() > tolerance:  # on the path: correct to 1e-10
                pseudo = np.linalg.pinv(jac)
                for _ in range(CORRECTION_ITERATIONS):
                    if not np.abs(e).max() > CORRECTION_TOLERANCE:
                        break
                    q = np.clip(q + pseudo @ e, lower, upper)
                    pin.forwardKinematics(reduced, data, q)
                    pose_error(e)
            jacobian[k], q_out[k] = jac, q
            tip[k] = x_des[k] - e[:3]
            if k < n:
                compensation += e
                task = step_des[k] + e + compensation
            else:
                task = step_des[k]
            pull = -gain * dt * pace[k] * (q - middle) ** 3 / half**4
            if varying:  # the FR3's velocity limits at this position
                slowest, fastest = (bound[0] for bound in velocity_bounds(model, q[None, :]))
            else:
                slowest, fastest = -speed, speed
            low = np.maximum(slowest * dt, LIMIT_APPROACH * (lower - q))
            high = np.minimum(fastest * dt, LIMIT_APPROACH * (upper - q))
            try:
                dq, held = _saturated_step(jac, task, pull, low, high)
            except np.linalg.LinAlgError:  # rank lost exactly: report it at this sample
                jacobian[k + 1 :] = jac
                error[k + 1 :] = e
                break
            if held and blocked is None:
                blocked = (k, held)
            dq_out[k] = dq
            q = q + dq

    position_error = np.linalg.norm(error[:, :3], axis=1)
    orientation_error = np.linalg.norm(error[:, 3:], axis=1)
    off = np.flatnonzero(~(np.maximum(position_error, orientation_error) <= CORRECTED_ERROR))
    if blocked is not None and off.size and off[0] >= blocked[0]:
        k = int(off[0])
        raise TrackingError(
            float(path.t_s[k]),
            k,
            float(position_error[k]),
            f"the pen is {position_error[k]:.3g} m off the path: from "
            f"t = {path.t_s[blocked[0]]:.3f} s the task cannot be met within the joint limits "
            f"({', '.join(blocked[1])} held at a position or velocity bound)",
        )
    # Both within 1e-9 (m and rad), checked as one: the larger at each sample.
    off = np.maximum(position_error, orientation_error)
    check_tracking(path, True, jacobian, off, CORRECTED_ERROR, max_condition)
    dq_out[:-1] = np.diff(q_out, axis=0)  # the steps taken, corrections included
    return Trace(
        path=path,
        closed_loop=True,
        joint_names=JOINT_NAMES,
        free_indices=model.free_indices,
        q_rad=q_out,
        qd_rad_s=dq_out / dt,
        pen_tip_in_world=tip,
        position_error_m=position_error,
        orientation_error_rad=orientation_error,
        jacobian=jacobian,
    )


def _saturated_step(
    jac: FloatArray, task: FloatArray, pull: FloatArray, low: FloatArray, high: FloatArray
) -> tuple[FloatArray, tuple[str, ...]]:
    """One SNS step: least norm plus ``pull`` in the null space, joints held in their boxes.

    Args:
        jac: The 6 x 7 Jacobian.
        task: The pen motion asked for this step, (6,).
        pull: The secondary joint motion, projected into the null space, (7,).
        low: Lower bound of each joint's step, (7,).
        high: Upper bound of each joint's step, (7,).

    Returns:
        The joint step, (7,), inside ``[low, high]``, and the joints held at a bound
        when the task could not be met (empty when it was).
    """
    free = np.ones(jac.shape[1], dtype=bool)
    held = np.zeros(jac.shape[1])
    while True:
        active = jac * free
        pseudo = np.linalg.pinv(active)
        step = held + pseudo @ (task - jac @ held)
        step += (pull - pseudo @ (active @ pull)) * free
        excess = np.maximum(low - step, step - high) / (high - low + 1e-12)
        excess[~free] = -np.inf
        worst = int(np.argmax(excess))
        if excess[worst] <= 1e-12:
            return step, ()
        if free.sum() <= 6:  # the task cannot be met inside the boxes
            names = tuple(JOINT_NAMES[j] for j in np.flatnonzero(~free))
            return np.asarray(np.clip(step, low, high), dtype=np.float64), names
        free[worst] = False
        held[worst] = np.clip(step[worst], low[worst], high[worst])
