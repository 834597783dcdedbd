"""Where a time law would break a rate, before the path is tracked at its rate.

The time-optimal laws are found on a grid of the pieces' arc length; between its points
the samples at the path's rate (1 kHz) can still break a joint's velocity, acceleration,
jerk or torque rate (a rounded corner's onset the grid barely shows). Tracking the whole
path at its rate to find out costs seconds, so the laws are first read on the joint path
itself: q(s(t)), the grid's joint positions through a cubic spline in s
(``tracking.along.piece_joint_paths``, as the timed trace reads them) evaluated at the
law's samples, differenced as the motion check differences a trace
(``checks.motion.rest_to_rest``), its torques the full dynamics with the pen's force on
the strokes. The pieces and arc lengths where a rate breaks are slowed down there.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pandapen._jobs import JobMap, in_order
from pandapen._validation import FloatArray
from pandapen.path.drawing_path import SegmentLaw
from pandapen.path.segments import Segment
from pandapen.robot.limits import published_limits
from pandapen.robot.model import PenModel
from pandapen.robot.velocity_limits import velocity_bounds
from pandapen.tracking.along import piece_joint_paths

__all__ = ["RateBreak", "breaking_arc_lengths", "predicted_breaks"]

MARGIN = 0.9
"""Share of each limit the prediction holds the law to: the tracked path differs from the
spline by a little..."""
TORQUE_RATE_MARGIN = 0.9
"""...and the torque rate more: the force's ramps at the strokes' ends add to it there."""


@dataclass(frozen=True)
class RateBreak:
    """Where a law breaks a rate.

    Attributes:
        piece: The piece's index.
        s_m: Arc lengths along it where a rate breaks [m].
    """

    piece: int
    s_m: FloatArray


def predicted_breaks(
    model: PenModel,
    pieces: Sequence[Segment],
    grids: Sequence[FloatArray],
    q_grid_rad: FloatArray,
    laws: Sequence[SegmentLaw],
    rate_hz: float,
    wrench: FloatArray,
    only: Sequence[int] | None = None,
    run: JobMap = in_order,
) -> list[RateBreak]:
    """The pieces' arc lengths where the laws would break a joint rate at their rate.

    Args:
        model: The model (its robot's limits).
        pieces: The drawing's pieces.
        grids: Each piece's grid of arc lengths [m].
        q_grid_rad: The joint path on the grids, one after the other sharing their ends,
            (K, 7) [rad].
        laws: Each piece's law, sampled at ``rate_hz``.
        rate_hz: The sample rate [Hz].
        wrench: The board's wrench on the pen while it is down, (6,) [N, Nm].
        only: The pieces to read (every piece by default): those whose laws are new.
        run: Runs the pieces' readings (independent of each other): here in order by
            default, or on a pool; the breaks are the same.

    Returns:
        One per piece where a rate breaks, in piece order.
    """
    paths = piece_joint_paths(grids, q_grid_rad)
    read = range(len(pieces)) if only is None else sorted(only)
    read = [k for k in read if len(laws[k].s_m) >= 4]
    jobs = [(model, pieces[k].pen_down, paths[k], laws[k], rate_hz, wrench) for k in read]
    found = zip(read, run(breaking_arc_lengths, jobs), strict=True)
    return [RateBreak(k, s_m) for k, s_m in found if s_m.size]


BreakJob = tuple[PenModel, bool, Any, SegmentLaw, float, FloatArray]
"""One piece's reading: the model, whether the pen is down, its joint path q(s), its law,
the rate [Hz] and the board's wrench."""


def breaking_arc_lengths(job: BreakJob) -> FloatArray:
    """The arc lengths of one piece's law where its samples break a rate [m] (maybe none)."""
    import pinocchio as pin

    model, pen_down, joint_path, law, rate_hz, wrench = job
    limits = published_limits(model.robot)
    full, data, frame = model.full, model.full.createData(), model.full_pen_frame_id
    dt = 1.0 / rate_hz
    q = joint_path(law.s_m)
    velocity = np.zeros_like(q)
    velocity[:-1] = np.diff(q, axis=0) / dt
    acceleration = np.diff(velocity, axis=0, prepend=0.0) / dt
    jerk = np.diff(acceleration, axis=0, prepend=0.0) / dt
    low, high = velocity_bounds(model, q)
    over = (velocity < MARGIN * low) | (velocity > MARGIN * high)
    over |= np.abs(acceleration) > MARGIN * limits.qdd_max_rad_s2
    over |= np.abs(jerk) > MARGIN * limits.jerk_max_rad_s3
    if model.has_inertia:
        qd = np.gradient(q, dt, axis=0)
        qdd = np.gradient(qd, dt, axis=0)
        torque = np.array(
            [pin.rnea(full, data, a, b, c) for a, b, c in zip(q, qd, qdd, strict=True)]
        )
        if pen_down:
            torque -= np.array(
                [
                    pin.computeFrameJacobian(full, data, a, frame, pin.LOCAL_WORLD_ALIGNED).T
                    @ wrench
                    for a in q
                ]
            )
        rate = np.diff(torque, axis=0, append=torque[-1:]) / dt
        over |= np.abs(rate) > TORQUE_RATE_MARGIN * limits.tau_rate_max_Nm_s
    samples = np.flatnonzero(over.any(axis=1))
    return np.asarray(law.s_m[samples], dtype=np.float64)
