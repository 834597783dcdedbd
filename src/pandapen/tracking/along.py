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

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.checks import check_tracking
from pandapen.tracking.square import (
    CORRECTED_ERROR,
    CORRECTION_ITERATIONS,
    CORRECTION_TOLERANCE,
    DEFAULT_MAX_CONDITION_NUMBER,
)
from pandapen.tracking.task import TILT_LENGTH_M, at_bounds, pen_angles
from pandapen.tracking.trace import Trace

__all__ = ["joint_path_at", "track_along"]


def joint_path_at(
    grids: Sequence[FloatArray],
    q_grid_rad: FloatArray,
    piece: npt.NDArray[np.int64],
    s_m: FloatArray,
) -> FloatArray:
    """Joint positions of a joint path on the pieces' grids, at arc lengths along them.

    Args:
        grids: Each piece's grid of arc lengths, increasing from 0 [m].
        q_grid_rad: The joint path on the grids one after the other, each sharing its
            last row with the next one's first, (K, 7) [rad].
        piece: The piece of each point, (N,).
        s_m: The arc length of each point along its piece, (N,) [m].

    Returns:
        (N, 7): the cubic spline through each piece's rows, at each point [rad].
    """
    from scipy.interpolate import CubicSpline

    q = np.empty((len(s_m), q_grid_rad.shape[1]))
    row = 0
    for index, grid in enumerate(grids):
        rows = np.flatnonzero(piece == index)
        if rows.size:
            q[rows] = CubicSpline(grid, q_grid_rad[row : row + len(grid)])(s_m[rows])
        row += len(grid) - 1
    return q


def track_along(
    model: PenModel,
    path: PenPath,
    grids: Sequence[FloatArray],
    q_grid_rad: FloatArray,
    *,
    max_condition_number: float = DEFAULT_MAX_CONDITION_NUMBER,
) -> Trace:
    """A drawing's timed path, its joint positions read on a joint path along its pieces.

    Args:
        model: The model with no locked joint.
        path: The timed path (``drawing_path``): its samples' pieces and arc lengths.
        grids: Each piece's grid of arc lengths [m].
        q_grid_rad: The joint path tracked on the grids, (K, 7) [rad].
        max_condition_number: Largest condition number of the task Jacobian accepted.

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
    roll_free = bool(path.roll_free)
    pose = _Pose(model, path)
    todo = np.arange(len(q))
    for _ in range(CORRECTION_ITERATIONS + 1):
        pose.measure(q, todo)
        todo = todo[np.abs(pose.error[todo]).max(axis=1) > CORRECTION_TOLERANCE]
        if not todo.size:
            break
        goal = pose.error[todo].copy()
        goal[:, 3:] *= TILT_LENGTH_M
        task = pose.task[todo]
        gram = task @ np.swapaxes(task, 1, 2)
        step = np.swapaxes(task, 1, 2) @ np.linalg.solve(gram, goal[:, :, None])
        q[todo] = np.clip(q[todo] + step[:, :, 0], lower, upper)
    else:
        pose.measure(q, todo)
    position_error = np.linalg.norm(pose.error[:, :3], axis=1)
    axis = np.asarray(path.rotation_in_world, dtype=np.float64)[:, 2]
    orientation_error = pen_angles(pose.pen_axis, axis, pose.error, roll_free)
    check_tracking(
        path,
        True,
        pose.task if roll_free else pose.jacobian,
        np.maximum(position_error, orientation_error),
        CORRECTED_ERROR,
        float(max_condition_number),
        joints_at_bounds=at_bounds(q, lower, upper),
    )
    qd = np.zeros_like(q)
    qd[:-1] = np.diff(q, axis=0) / path.dt_s
    return Trace(
        path=path,
        closed_loop=True,
        joint_names=JOINT_NAMES,
        free_indices=model.free_indices,
        q_rad=q,
        qd_rad_s=qd,
        pen_tip_in_world=path.position_in_world - pose.error[:, :3],
        position_error_m=position_error,
        orientation_error_rad=orientation_error,
        jacobian=pose.jacobian,
        task_jacobian=pose.task if roll_free else None,
    )


class _Pose:
    """The pen's Jacobians, task rows and pose errors at every sample, updated in place."""

    def __init__(self, model: PenModel, path: PenPath) -> None:
        count, rows = path.samples, 5 if path.roll_free else 6
        self.model, self.path = model, path
        self.data = model.reduced.createData()
        self.jacobian = np.empty((count, 6, 7))
        self.task = np.empty((count, rows, 7))
        self.error = np.empty((count, rows))
        self.pen_axis = np.empty((count, 3))

    def measure(self, q: FloatArray, samples: npt.NDArray[np.int64]) -> None:
        """The Jacobian, task rows, pen axis and error at each of ``samples``."""
        import pinocchio as pin

        reduced, data, frame = self.model.reduced, self.data, self.model.pen_frame_id
        placement = data.oMf[frame]
        jacobian = np.empty((len(samples), 6, 7))
        rotation = np.empty((len(samples), 3, 3))
        position = np.empty((len(samples), 3))
        world = pin.LOCAL_WORLD_ALIGNED
        for i, k in enumerate(samples.tolist()):
            jacobian[i] = pin.computeFrameJacobian(reduced, data, q[k], frame, world)
            rotation[i], position[i] = placement.rotation, placement.translation
        target = np.asarray(self.path.rotation_in_world, dtype=np.float64)
        self.jacobian[samples] = jacobian
        self.pen_axis[samples] = rotation[:, :, 2]
        self.error[samples, :3] = self.path.position_in_world[samples] - position
        task = np.empty((len(samples), self.task.shape[1], 7))
        task[:, :3] = jacobian[:, :3]
        if self.path.roll_free:  # the axis's tilt about the pen's own x and y axes
            sideways = np.swapaxes(rotation[:, :, :2], 1, 2)
            task[:, 3:] = TILT_LENGTH_M * (sideways @ jacobian[:, 3:])
            tilt = np.cross(rotation[:, :, 2], target[:, 2])
            self.error[samples, 3:] = (sideways @ tilt[:, :, None])[:, :, 0]
        else:
            task[:, 3:] = TILT_LENGTH_M * jacobian[:, 3:]
            self.error[samples, 3:] = [pin.log3(target @ r.T) for r in rotation]
        self.task[samples] = task
