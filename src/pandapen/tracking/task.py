"""The pen's task: its Jacobian rows, its error, and the least-norm step that meets it.

The task is the pen tip's position and its axis when the pen's roll is free (five
numbers), or its whole pose (six). The angular rows are scaled by ``TILT_LENGTH_M`` so
that every row is a speed of a point of the pen. Shared by the trackers
(``redundant``, ``along``).
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray
from pandapen.robot.model import PenModel

__all__ = [
    "TILT_LENGTH_M",
    "at_bounds",
    "cross",
    "in_task_rows",
    "least_norm_steps",
    "pen_angles",
    "pen_poses",
    "pen_tasks",
    "pseudo_solve",
    "solver",
    "task_jacobian",
]

TILT_LENGTH_M = 0.2
"""The length that turns the pen's tilt into a distance, for the task's conditioning [m]:
about the pen's reach from the wrist (the flange's 0.107 m and a 0.1 m pen). The task
Jacobian's angular rows are scaled by it, so that all its rows are a speed of a point of
the pen [m/s per rad/s] and its condition number does not depend on a choice of units."""


def task_jacobian(jacobian: FloatArray, rotation: FloatArray, roll_free: bool) -> FloatArray:
    """The pen's task rows of a world-aligned pen-tip Jacobian, angular rows scaled.

    Args:
        jacobian: The Jacobian (6, n), rows vx, vy, vz, wx, wy, wz in world axes.
        rotation: The pen tip's orientation (3, 3), its axes as columns.
        roll_free: Keep only the angular rates that tilt the pen (about its x and y
            axes): five rows. Otherwise all six.

    Returns:
        (5, n) or (6, n): the tip's velocity rows, then ``TILT_LENGTH_M`` times the
        angular rows (about the tip's x and y axes, or the world's three).
    """
    rows = 5 if roll_free else 6
    task = np.empty((rows, jacobian.shape[1]))
    task[:3] = jacobian[:3]
    if roll_free:
        np.matmul(rotation[:, :2].T, jacobian[3:], out=task[3:])
        task[3:] *= TILT_LENGTH_M
    else:
        np.multiply(jacobian[3:], TILT_LENGTH_M, out=task[3:])
    return task


def in_task_rows(error: FloatArray) -> FloatArray:
    """A task error (m, rad) in the units of the task Jacobian's rows (m, m)."""
    scaled = error.copy()
    scaled[3:] *= TILT_LENGTH_M
    return scaled


def pen_angles(
    pen_axis: FloatArray, axis: FloatArray, error: FloatArray, roll_free: bool
) -> FloatArray:
    """The orientation error at each sample [rad].

    Of the pen's axis alone when its roll is free (the pen's axes (K, 3) against the
    path's), else the rotation error's log.

    From the sine and the cosine (atan2): an arccos of the cosine alone loses its last
    eight digits near zero.
    """
    if not roll_free:
        return np.asarray(np.linalg.norm(error[:, 3:], axis=1), dtype=np.float64)
    tilt = np.cross(pen_axis, axis)
    return np.asarray(np.arctan2(np.linalg.norm(tilt, axis=1), pen_axis @ axis), dtype=np.float64)


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """A x b for two 3-vectors (numpy's cross costs 40 times more on so few numbers)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def at_bounds(q: FloatArray, lower: FloatArray, upper: FloatArray) -> npt.NDArray[np.bool_]:
    """Whether each joint is within 1 mrad of a position limit at each sample, (K, 7)."""
    return np.asarray((q - lower < 1e-3) | (upper - q < 1e-3), dtype=bool)


def pseudo_solve(task: FloatArray, goal: FloatArray) -> FloatArray:
    """The least-norm solution of ``task @ dq = goal``: J^T (J J^T)^-1 goal."""
    llt = solver(len(goal))
    llt.compute(task @ task.T)
    return np.asarray(task.T @ llt.solve(goal), dtype=np.float64)


@functools.cache
def solver(size: int) -> Any:
    """An Eigen Cholesky factorisation of this size (eigenpy), made once and reused."""
    import eigenpy

    return eigenpy.LLT(size)


def pen_poses(model: PenModel, data: Any, q: FloatArray) -> tuple[FloatArray, ...]:
    """The pen tip's world-aligned Jacobian, orientation and position at B configurations.

    Args:
        model: The model (its reduced model and pen frame).
        data: Pinocchio data of the reduced model, used as scratch.
        q: Configurations of the reduced model, (B, nv) [rad].

    Returns:
        ``(jacobian (B, 6, nv), rotation (B, 3, 3), position (B, 3) [m])``.
    """
    import pinocchio as pin

    reduced, frame, world = model.reduced, model.pen_frame_id, pin.LOCAL_WORLD_ALIGNED
    placement = data.oMf[frame]  # computeFrameJacobian updates it
    jacobian = np.empty((len(q), 6, reduced.nv))
    rotation = np.empty((len(q), 3, 3))
    position = np.empty((len(q), 3))
    for i, joints in enumerate(q):
        jacobian[i] = pin.computeFrameJacobian(reduced, data, joints, frame, world)
        rotation[i], position[i] = placement.rotation, placement.translation
    return jacobian, rotation, position


def pen_tasks(
    jacobian: FloatArray,
    rotation: FloatArray,
    position: FloatArray,
    position_des: FloatArray,
    rotation_des: FloatArray,
    roll_free: bool,
) -> tuple[FloatArray, FloatArray]:
    """``task_jacobian`` and the pose errors of B measurements at once.

    Args:
        jacobian: World-aligned pen-tip Jacobians, (B, 6, n).
        rotation: The pen tip's orientations, (B, 3, 3).
        position: The pen tip's positions, (B, 3) [m].
        position_des: The positions asked for, (B, 3) or (3,) [m].
        rotation_des: The orientation asked for, (3, 3) (its axis only when the roll is
            free).
        roll_free: Five rows (the tip and the axis's tilt about the pen's own x and y
            axes) or six (the whole pose).

    Returns:
        The task rows (B, rows, n), and the errors (B, rows) [m, rad]: the position's,
        then the tilt of the axis (its cross product with the one asked for, in the pen's
        x and y axes) or the rotation error's log.
    """
    count, rows = len(jacobian), 5 if roll_free else 6
    task = np.empty((count, rows, jacobian.shape[2]))
    error = np.empty((count, rows))
    task[:, :3] = jacobian[:, :3]
    error[:, :3] = position_des - position
    if roll_free:
        sideways = np.swapaxes(rotation[:, :, :2], 1, 2)
        task[:, 3:] = TILT_LENGTH_M * (sideways @ jacobian[:, 3:])
        x, y, z = rotation_des[:, 2]
        skew = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])  # a @ skew: a x axis
        error[:, 3:] = (sideways @ (rotation[:, :, 2] @ skew)[:, :, None])[:, :, 0]
    else:
        import pinocchio as pin

        task[:, 3:] = TILT_LENGTH_M * jacobian[:, 3:]
        error[:, 3:] = [pin.log3(rotation_des @ r.T) for r in rotation]
    return task, error


def least_norm_steps(task: FloatArray, error: FloatArray) -> FloatArray:
    """``pseudo_solve`` of B task errors (m, rad) at once: ``J^T (J J^T)^-1 e``, (B, n)."""
    scaled = error.copy()
    scaled[:, 3:] *= TILT_LENGTH_M
    if len(task) == 1:  # one: an Eigen Cholesky costs a fraction of numpy's batched solve
        return pseudo_solve(task[0], scaled[0])[None, :]
    transposed = np.swapaxes(task, 1, 2)
    return np.asarray(
        (transposed @ np.linalg.solve(task @ transposed, scaled[:, :, None]))[:, :, 0]
    )
