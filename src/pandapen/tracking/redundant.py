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
before it loses it). ``track_redundant_many`` follows one path from many starts at once
(a start search's screening), every step of all of them as arrays (``sns``); one start
is a batch of one.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray, nonnegative_float, positive_float
from pandapen.errors import (
    BoundHeldError,
    InvalidParameterError,
    PandapenError,
    TrackingError,
)
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.robot.velocity_limits import velocity_bounds, velocity_envelope
from pandapen.tracking.checks import check_path_start, check_reach, check_tracking
from pandapen.tracking.sns import saturated_steps
from pandapen.tracking.square import (
    CORRECTED_ERROR,
    CORRECTION_ITERATIONS,
    CORRECTION_TOLERANCE,
    DEFAULT_MAX_CONDITION_NUMBER,
    DEFAULT_MAX_POSITION_ERROR_M,
)
from pandapen.tracking.task import TILT_LENGTH_M, at_bounds, pen_angles, pseudo_solve
from pandapen.tracking.trace import Trace

__all__ = ["DEFAULT_NULL_SPACE_GAIN", "track_redundant", "track_redundant_many"]

DEFAULT_NULL_SPACE_GAIN = 20.0
"""Gain of the pull towards mid-range per metre of path [1/m]: a joint at its limit is
pulled back by 20 mrad (per unit of half range) for each millimetre the pen moves, a
joint halfway there by 1/8 of that."""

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
    q = model.check_configuration(model.seed_start() if q_start is None else q_start)
    (found,) = track_redundant_many(
        model, path, [q], null_space_gain=null_space_gain,
        max_position_error_m=max_position_error_m, max_condition_number=max_condition_number,
        correct=correct, velocity_limited=velocity_limited, stop_early=stop_early,
    )  # fmt: skip
    if isinstance(found, PandapenError):
        raise found
    return found


def track_redundant_many(
    model: PenModel,
    path: PenPath,
    starts: Sequence[Sequence[float] | FloatArray],
    *,
    null_space_gain: float = DEFAULT_NULL_SPACE_GAIN,
    max_position_error_m: float = DEFAULT_MAX_POSITION_ERROR_M,
    max_condition_number: float = DEFAULT_MAX_CONDITION_NUMBER,
    correct: bool = True,
    velocity_limited: bool = True,
    stop_early: bool = False,
) -> list[Trace | PandapenError]:
    """``track_redundant`` from each of many starts, all followed at once.

    Returns:
        For each start its trace, or the error ``track_redundant`` raises from it (a
        start off the path's first pose: ``InvalidParameterError``).

    Raises:
        InvalidParameterError: If a parameter is out of range or a joint is locked.
        InfeasibleError: If the path leaves the arm's reach (from any start).
    """
    gain = nonnegative_float("null_space_gain", null_space_gain)
    tolerance = positive_float("max_position_error_m", max_position_error_m)
    max_condition = positive_float("max_condition_number", max_condition_number)
    if model.reduced.nv != len(JOINT_NAMES):
        raise InvalidParameterError(
            "locked_joints", dict(model.locked_joints), "none (all seven joints free)"
        )
    roll_free = bool(path.roll_free)
    check_reach(model, path)
    results: list[Trace | PandapenError | None] = [None] * len(starts)
    q = np.zeros((len(starts), 7))
    for b, start in enumerate(starts):
        try:
            q[b] = model.check_configuration(start)
            check_path_start(model, path, q[b], axis_only=roll_free)
        except PandapenError as error:
            results[b] = error
    live = np.array([b for b, r in enumerate(results) if r is None], dtype=np.int64)
    pose = _Pose(model, path, len(starts))
    n, dt = path.samples - 1, path.dt_s
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    middle, half4 = 0.5 * (lower + upper), (0.5 * (upper - lower)) ** 4
    speed = np.asarray(model.velocity_limits_rad_s, dtype=np.float64)
    varying = velocity_envelope(model.robot) is not None
    step_des = np.zeros((n + 1, 3))
    step_des[:-1] = np.diff(path.position_in_world, axis=0)
    step_des[-1] = path.velocity_in_world[-1] * dt
    travelled = np.linalg.norm(step_des, axis=1)  # the pull follows the path, not time
    dq_out = np.zeros((len(starts), n + 1, 7))
    compensation = np.zeros((len(starts), pose.rows))
    blocked: dict[int, tuple[int, tuple[str, ...]]] = {}
    stray: dict[int, int] = {}
    count = len(starts)
    with np.errstate(all="ignore"):
        for k in range(n + 1):
            if not live.size:
                break
            every = slice(None) if len(live) == count else live  # a slice costs less
            e, task = pose.measure(k, every, q)
            if correct:  # on the path: corrected to 1e-10
                near = np.flatnonzero(~(np.abs(e).max(axis=1) > tolerance))
                for _ in range(CORRECTION_ITERATIONS):
                    near = near[np.abs(e[near]).max(axis=1) > CORRECTION_TOLERANCE]
                    if not near.size:
                        break
                    moved = live[near]
                    q[moved] = np.clip(q[moved] + _least_norm(task[near], e[near]), lower, upper)
                    e[near], task[near] = pose.measure(k, moved, q)
            pose.keep(k, every)
            if stop_early:  # off the path: the checks below fail at k or before it
                off = ~(pose.position_error[every, k] <= tolerance)
                if off.any():
                    stray.update((int(b), k) for b in live[off])
                    live, e, task = live[~off], e[~off], task[~off]
                    every = live
            if k < n:
                compensation[every] += e
                goal = e + compensation[every]
                goal[:, :3] += step_des[k]
            else:
                goal = np.zeros_like(e)
                goal[:, :3] = step_des[k]
            goal[:, 3:] *= TILT_LENGTH_M
            at = q[every]
            pull = (-gain * travelled[k]) * (at - middle) ** 3 / half4
            low, high = LIMIT_APPROACH * (lower - at), LIMIT_APPROACH * (upper - at)
            if varying and velocity_limited:  # the FR3's velocity limits at these positions
                slowest, fastest = velocity_bounds(model, at)
                low, high = np.maximum(slowest * dt, low), np.minimum(fastest * dt, high)
            elif velocity_limited:
                low, high = np.maximum(-speed * dt, low), np.minimum(speed * dt, high)
            dq, held = saturated_steps(task, goal, pull, low, high)
            dq_out[every, k] = dq
            q[every] += dq
            stopped = np.asarray(~np.isfinite(dq).all(axis=1), dtype=bool)
            if stopped.any() or any(held):
                for i, b in enumerate(live.tolist()):
                    off_by = float(pose.position_error[b, k])
                    if stopped[i]:  # no least-squares step either
                        results[b] = TrackingError(
                            float(path.t_s[k]), k, off_by,
                            "the task cannot be met: no finite joint step reaches it",
                        )  # fmt: skip
                    elif held[i] and b not in blocked:
                        blocked[b] = (k, held[i])
                        if stop_early:
                            results[b] = BoundHeldError(float(path.t_s[k]), k, off_by, held[i])
                live = np.array([b for b in live.tolist() if results[b] is None], dtype=np.int64)
    finished: list[Trace | PandapenError] = []
    for b, result in enumerate(results):
        if result is None:
            limit = CORRECTED_ERROR if correct else tolerance
            where = (stray.get(b), blocked.get(b))
            result = _finished(model, path, pose, b, dq_out[b], where, limit, max_condition)
        finished.append(result)
    return finished


def _least_norm(task: FloatArray, error: FloatArray) -> FloatArray:
    """The least-norm steps ``J^T (J J^T)^-1 e`` of task errors (m, rad), (B, 7)."""
    scaled = error.copy()
    scaled[:, 3:] *= TILT_LENGTH_M
    if len(task) == 1:  # one: an Eigen Cholesky costs a fraction of numpy's batched solve
        return pseudo_solve(task[0], scaled[0])[None, :]
    transposed = np.swapaxes(task, 1, 2)
    return np.asarray(
        (transposed @ np.linalg.solve(task @ transposed, scaled[:, :, None]))[:, :, 0]
    )


def _finished(
    model: PenModel,
    path: PenPath,
    pose: _Pose,
    b: int,
    dq_out: FloatArray,
    where: tuple[int | None, tuple[int, tuple[str, ...]] | None],
    limit: float,
    max_condition: float,
) -> Trace | TrackingError:
    """Start ``b``'s trace, checked, or the error its checks raise."""
    stray, blocked = where
    jacobian, tasks, q_out = pose.jacobian[b], pose.task[b], pose.q[b]
    error, position_error, pen_axis = pose.error[b], pose.position_error[b], pose.pen_axis[b]
    if stray is not None:  # the rest as sample ``stray`` (off the path) for the checks
        for array in (jacobian, tasks, q_out, error, position_error, pen_axis):
            array[stray + 1 :] = array[stray]
    roll_free = bool(path.roll_free)
    axis_des = np.asarray(path.rotation_in_world, dtype=np.float64)[:, 2]
    orientation_error = pen_angles(pen_axis, axis_des, error, roll_free)
    off = np.flatnonzero(~(np.maximum(position_error, orientation_error) <= limit))
    try:
        if blocked is not None and off.size and off[0] >= blocked[0]:
            k = int(off[0])
            raise TrackingError(
                float(path.t_s[k]),
                k,
                float(position_error[k]),
                f"the pen is {position_error[k]:.3g} m off the path: from "
                f"t = {path.t_s[blocked[0]]:.3f} s the task cannot be met within the joint "
                f"limits ({', '.join(blocked[1])} held at a position or velocity bound)",
            )
        # Both within 1e-9 (m and rad), checked as one: the larger at each sample.
        check_tracking(
            path,
            True,
            tasks if roll_free else jacobian,
            np.maximum(position_error, orientation_error),
            limit,
            max_condition,
            joints_at_bounds=at_bounds(q_out, model.lower_limits_rad, model.upper_limits_rad),
        )
    except TrackingError as failure:
        return failure
    dq_out[:-1] = np.diff(q_out, axis=0)  # the steps taken, corrections included
    return Trace(
        path=path,
        closed_loop=True,
        joint_names=JOINT_NAMES,
        free_indices=model.free_indices,
        q_rad=q_out,
        qd_rad_s=dq_out / path.dt_s,
        pen_tip_in_world=path.position_in_world - error[:, :3],
        position_error_m=position_error,
        orientation_error_rad=orientation_error,
        jacobian=jacobian,
        task_jacobian=tasks if roll_free else None,
    )


class _Pose:
    """Each start's Jacobians, task rows, errors and joints at every sample so far."""

    def __init__(self, model: PenModel, path: PenPath, count: int) -> None:
        samples, self.rows = path.samples, 5 if path.roll_free else 6
        self.model, self.path = model, path
        self.data = model.reduced.createData()
        self.jacobian = np.empty((count, samples, 6, 7))
        self.task = np.empty((count, samples, self.rows, 7))
        self.error = np.empty((count, samples, self.rows))
        self.position_error = np.empty((count, samples))
        self.pen_axis = np.empty((count, samples, 3))
        self.q = np.full((count, samples, 7), np.nan)
        x, y, z = np.asarray(path.rotation_in_world, dtype=np.float64)[:, 2]
        self._skew = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])  # a @ it: a x axis

    def measure(
        self, k: int, starts: npt.NDArray[np.int64] | slice, q: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """The pose errors (B, rows) and task rows (B, rows, 7) of ``starts`` at sample k.

        Recorded as sample k's with the joints (until measured again at k).
        """
        import pinocchio as pin

        reduced, data, frame = self.model.reduced, self.data, self.model.pen_frame_id
        placement, world = data.oMf[frame], pin.LOCAL_WORLD_ALIGNED
        ids = range(len(q))[starts] if isinstance(starts, slice) else starts.tolist()
        rotation = np.empty((len(ids), 3, 3))
        position = np.empty((len(ids), 3))
        every = self.jacobian[:, k]
        for i, b in enumerate(ids):
            every[b] = pin.computeFrameJacobian(reduced, data, q[b], frame, world)
            rotation[i], position[i] = placement.rotation, placement.translation
        jacobian = every[starts]
        error = self.error[:, k]
        error[starts, :3] = self.path.position_in_world[k] - position
        task = self.task[:, k]
        task[starts, :3] = jacobian[:, :3]
        if self.path.roll_free:  # the axis's tilt about the pen's own x and y axes
            sideways = np.swapaxes(rotation[:, :, :2], 1, 2)
            task[starts, 3:] = TILT_LENGTH_M * (sideways @ jacobian[:, 3:])
            tilt = rotation[:, :, 2] @ self._skew  # the axis x the path's axis
            error[starts, 3:] = (sideways @ tilt[:, :, None])[:, :, 0]
        else:
            target = np.asarray(self.path.rotation_in_world, dtype=np.float64)
            task[starts, 3:] = TILT_LENGTH_M * jacobian[:, 3:]
            error[starts, 3:] = [pin.log3(target @ r.T) for r in rotation]
        self.pen_axis[starts, k] = rotation[:, :, 2]
        self.q[starts, k] = q[starts]
        return error[starts], task[starts]

    def keep(self, k: int, starts: npt.NDArray[np.int64] | slice) -> None:
        """Sample ``k`` of ``starts`` is final: its position error."""
        error = self.error[starts, k, :3]
        self.position_error[starts, k] = np.sqrt(np.einsum("ij,ij->i", error, error))
