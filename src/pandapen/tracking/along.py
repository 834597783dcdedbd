"""Tracking a timed drawing on the joint path its time law was found on.

A time-optimal drawing's law is found on a joint path q(s): the pen's path tracked at
every millimetre of each piece's arc length (``redundant.track_redundant``, the start
search's confirmation). The timed path at 1 kHz goes along the same curve, so its joint
positions are that path's, read through a cubic spline in s at each sample's arc length
(as ``timing.prediction`` reads them), then corrected onto the pen's pose by least-norm
Newton steps to 1e-10, all samples at once. The time laws and the trace then see one and
the same joint motion, and no step-by-step tracking is repeated at the sample rate.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from pandapen._jobs import JobMap, in_order
from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError, TrackingError
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.record import Record, finished_trace
from pandapen.tracking.square import (
    CORRECTED_ERROR,
    CORRECTION_ITERATIONS,
    CORRECTION_TOLERANCE,
    DEFAULT_MAX_CONDITION_NUMBER,
)
from pandapen.tracking.task import least_norm_steps, pen_poses, pen_tasks
from pandapen.tracking.trace import Trace

__all__ = ["POSE_CHUNK", "chunk_poses", "joint_path_at", "piece_joint_paths", "track_along"]

POSE_CHUNK = 20_000
"""Samples whose poses one job computes, when they are many (``track_along``'s ``run``)."""


def chunk_poses(job: tuple[PenModel, FloatArray]) -> tuple[FloatArray, ...]:
    """``task.pen_poses`` of a job's configurations, (B, 7) [rad], wherever it runs."""
    model, q = job
    return pen_poses(model, model.reduced.createData(), q)


def piece_joint_paths(grids: Sequence[FloatArray], q_grid_rad: FloatArray) -> list[Any]:
    """The joint path q(s) of each piece: a cubic spline through its rows of the grid's.

    Args:
        grids: Each piece's grid of arc lengths, increasing from 0 [m].
        q_grid_rad: The joint path on the grids one after the other, each sharing its
            last row with the next one's first, (K, 7) [rad].

    Returns:
        One ``scipy.interpolate.CubicSpline`` per piece, of s [m] to q [rad].
    """
    from scipy.interpolate import CubicSpline

    splines, row = [], 0
    for grid in grids:
        splines.append(CubicSpline(grid, q_grid_rad[row : row + len(grid)]))
        row += len(grid) - 1
    return splines


def joint_path_at(
    grids: Sequence[FloatArray],
    q_grid_rad: FloatArray,
    piece: npt.NDArray[np.int64],
    s_m: FloatArray,
) -> FloatArray:
    """Joint positions of a joint path on the pieces' grids, at arc lengths along them.

    Args:
        grids: Each piece's grid of arc lengths, increasing from 0 [m].
        q_grid_rad: The joint path on the grids (``piece_joint_paths``), (K, 7) [rad].
        piece: The piece of each point, (N,).
        s_m: The arc length of each point along its piece, (N,) [m].

    Returns:
        (N, 7): each piece's joint path at each point [rad].
    """
    q = np.empty((len(s_m), q_grid_rad.shape[1]))
    for index, spline in enumerate(piece_joint_paths(grids, q_grid_rad)):
        rows = np.flatnonzero(piece == index)
        if rows.size:
            q[rows] = spline(s_m[rows])
    return q


def track_along(
    model: PenModel,
    path: PenPath,
    grids: Sequence[FloatArray],
    q_grid_rad: FloatArray,
    *,
    max_condition_number: float = DEFAULT_MAX_CONDITION_NUMBER,
    run: JobMap = in_order,
) -> Trace:
    """A drawing's timed path, its joint positions read on a joint path along its pieces.

    Args:
        model: The model with no locked joint.
        path: The timed path (``drawing_path``): its samples' pieces and arc lengths.
        grids: Each piece's grid of arc lengths [m].
        q_grid_rad: The joint path tracked on the grids, (K, 7) [rad].
        max_condition_number: Largest condition number of the task Jacobian accepted.
        run: Runs the pen's poses of ``POSE_CHUNK`` samples at a time (independent of each
            other): here in order by default, or on a pool; the trace is the same.

    Returns:
        The trace, as ``redundant.track_redundant`` returns one.

    Raises:
        InvalidParameterError: If the model locks a joint, or the path does not say
            where its samples lie along its pieces, or the joint path does not match the
            grids.
        SingularityError: If the task Jacobian loses rank along the path.
        TrackingError: If a sample cannot be corrected onto the pen's pose.
    """
    if model.reduced.nv != len(JOINT_NAMES):
        raise InvalidParameterError(
            "locked_joints", dict(model.locked_joints), "none (all seven joints free)"
        )
    if path.piece is None or path.piece_s_m is None:
        raise InvalidParameterError("path", repr(path), "a drawing's path (its pieces known)")
    rows_needed = sum(len(g) for g in grids) - len(grids) + 1
    if q_grid_rad.shape != (rows_needed, len(JOINT_NAMES)):
        raise InvalidParameterError(
            "q_grid_rad", q_grid_rad.shape, f"({rows_needed}, 7), the grids' rows"
        )
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    q = np.clip(joint_path_at(grids, q_grid_rad, path.piece, path.piece_s_m), lower, upper)
    pose = _Pose(model, path, run)
    todo = np.arange(len(q))
    for _ in range(CORRECTION_ITERATIONS + 1):
        pose.measure(q, todo)
        todo = todo[np.abs(pose.error[todo]).max(axis=1) > CORRECTION_TOLERANCE]
        if not todo.size:
            break
        step = least_norm_steps(pose.task[todo], pose.error[todo])
        q[todo] = np.clip(q[todo] + step, lower, upper)
    else:
        pose.measure(q, todo)
    position_error = np.linalg.norm(pose.error[:, :3], axis=1)
    record = Record(
        pose.jacobian, pose.task, q, pose.error, position_error, pose.pen_axis, np.zeros_like(q)
    )
    found = finished_trace(
        model, path, record, (None, None), CORRECTED_ERROR, float(max_condition_number)
    )
    if isinstance(found, TrackingError):
        raise found
    return found


class _Pose:
    """The pen's Jacobians, task rows and pose errors at every sample, updated in place."""

    def __init__(self, model: PenModel, path: PenPath, run: JobMap) -> None:
        count, rows = path.samples, 5 if path.roll_free else 6
        self.model, self.path, self.run = model, path, run
        self.data = model.reduced.createData()
        self.jacobian = np.empty((count, 6, 7))
        self.task = np.empty((count, rows, 7))
        self.error = np.empty((count, rows))
        self.pen_axis = np.empty((count, 3))

    def measure(self, q: FloatArray, samples: npt.NDArray[np.int64]) -> None:
        """The Jacobian, task rows, pen axis and error at each of ``samples``."""
        if len(samples) < 2 * POSE_CHUNK:
            blocks = [samples]
            found = [pen_poses(self.model, self.data, q[samples])]
        else:  # each block's poses a job; the task rows then made block by block
            blocks = np.array_split(samples, math.ceil(len(samples) / POSE_CHUNK))
            found = self.run(chunk_poses, [(self.model, q[rows]) for rows in blocks])
        rotation_in_world = np.asarray(self.path.rotation_in_world, dtype=np.float64)
        for rows, (jacobian, rotation, position) in zip(blocks, found, strict=True):
            self.jacobian[rows] = jacobian
            self.pen_axis[rows] = rotation[:, :, 2]
            self.task[rows], self.error[rows] = pen_tasks(
                jacobian, rotation, position, self.path.position_in_world[rows],
                rotation_in_world, bool(self.path.roll_free),
            )  # fmt: skip
