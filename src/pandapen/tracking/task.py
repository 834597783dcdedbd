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

__all__ = [
    "TILT_LENGTH_M",
    "at_bounds",
    "cross",
    "in_task_rows",
    "pen_angles",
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
