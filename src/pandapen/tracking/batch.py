"""Following one pen path from many starts at once: a start search's screening.

``track_redundant_many`` is ``redundant.track_redundant`` for B starts together: each
step measures every start's pose (one Pinocchio call each) and takes all their SNS steps
as arrays (``sns.saturated_steps``), so that the cost of numpy's calls is paid once per
step rather than once per start. The starts are independent; each one's trace, or its
error, is what ``track_redundant`` gives from it alone (a test holds them to 1e-10 rad).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray
from pandapen.errors import BoundHeldError, PandapenError, TrackingError
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import PenModel
from pandapen.tracking.checks import check_path_start, check_reach
from pandapen.tracking.record import Record, finished_trace
from pandapen.tracking.redundant import (
    DEFAULT_NULL_SPACE_GAIN,
    path_steps,
    step_box,
    tracking_bounds,
)
from pandapen.tracking.sns import saturated_steps
from pandapen.tracking.square import (
    CORRECTED_ERROR,
    CORRECTION_ITERATIONS,
    CORRECTION_TOLERANCE,
    DEFAULT_MAX_CONDITION_NUMBER,
    DEFAULT_MAX_POSITION_ERROR_M,
)
from pandapen.tracking.task import TILT_LENGTH_M, least_norm_steps, pen_poses, pen_tasks
from pandapen.tracking.trace import Trace

__all__ = ["track_redundant_many"]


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
    gain, tolerance, max_condition = tracking_bounds(
        model, null_space_gain, max_position_error_m, max_condition_number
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
    box = step_box(model, dt, velocity_limited)
    step_des, travelled = path_steps(path)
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
                    q[moved] = np.clip(
                        q[moved] + least_norm_steps(task[near], e[near]), lower, upper
                    )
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
            low, high = box(at)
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
            record = Record(
                pose.jacobian[b], pose.task[b], pose.q[b], pose.error[b],
                pose.position_error[b], pose.pen_axis[b], dq_out[b],
            )  # fmt: skip
            where = (stray.get(b), blocked.get(b))
            result = finished_trace(model, path, record, where, limit, max_condition)
        finished.append(result)
    return finished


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

    def measure(
        self, k: int, starts: npt.NDArray[np.int64] | slice, q: FloatArray
    ) -> tuple[FloatArray, FloatArray]:
        """The pose errors (B, rows) and task rows (B, rows, 7) of ``starts`` at sample k.

        Recorded as sample k's with the joints (until measured again at k).
        """
        jacobian, rotation, position = pen_poses(self.model, self.data, q[starts])
        self.jacobian[starts, k] = jacobian
        task, error = pen_tasks(
            jacobian, rotation, position, self.path.position_in_world[k],
            np.asarray(self.path.rotation_in_world, dtype=np.float64), bool(self.path.roll_free),
        )  # fmt: skip
        self.task[starts, k], self.error[starts, k] = task, error
        self.pen_axis[starts, k] = rotation[:, :, 2]
        self.q[starts, k] = q[starts]
        return error, task

    def keep(self, k: int, starts: npt.NDArray[np.int64] | slice) -> None:
        """Sample ``k`` of ``starts`` is final: its position error."""
        error = self.error[starts, k, :3]
        self.position_error[starts, k] = np.sqrt(np.einsum("ij,ij->i", error, error))
