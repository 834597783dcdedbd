"""What a tracking records at each sample, and the trace it makes once checked.

Shared by the trackers that follow a path step by step (``redundant``, ``batch``) and
the one that reads a timed drawing on its joint path (``along``): the record's arrays,
the checks of reach, error and conditioning on them, and the ``Trace``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import TrackingError
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.checks import check_tracking
from pandapen.tracking.task import at_bounds, pen_angles
from pandapen.tracking.trace import Trace

__all__ = ["Record", "finished_trace"]


class Record(NamedTuple):
    """What a tracking records at each sample of a path: the trace's arrays.

    Attributes:
        jacobian: The pen tip's world-aligned Jacobians, (K, 6, 7).
        tasks: The task rows, (K, rows, 7).
        q: The joints, (K, 7) [rad].
        error: The pose errors, (K, rows) [m, rad].
        position_error: Their position part's norms, (K,) [m].
        pen_axis: The pen's axis, (K, 3).
        dq: The joint steps, (K, 7) [rad] (made the samples' differences at the end).
    """

    jacobian: FloatArray
    tasks: FloatArray
    q: FloatArray
    error: FloatArray
    position_error: FloatArray
    pen_axis: FloatArray
    dq: FloatArray


def finished_trace(
    model: PenModel,
    path: PenPath,
    record: Record,
    where: tuple[int | None, tuple[int, tuple[str, ...]] | None],
    limit: float,
    max_condition: float,
) -> Trace | TrackingError:
    """A tracked start's trace, checked, or the error its checks raise.

    Args:
        model: The model.
        path: The path tracked.
        record: What the tracking recorded at every sample.
        where: The sample it stopped at off the path (a screening's), and the first
            sample whose task could not be met with the joints held then (or None).
        limit: The largest pose error accepted [m, rad].
        max_condition: The largest condition number accepted.
    """
    stray, blocked = where
    jacobian, tasks, q_out, error, position_error, pen_axis, dq_out = record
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
        # Returned, not raised: without its frames, which hold the whole record's arrays.
        return failure.with_traceback(None)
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
