"""A candidate start of the locked search screened: its trace's violations and margins.

The square 6 x 6 tracker follows the path from the candidate; the search ranks what it
sees: the position and velocity limits broken, the least margin to the position limits,
the highest share of the velocity limits used and the worst conditioning.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.checks.feasibility import motion_limit_violations
from pandapen.checks.limits import LimitViolation
from pandapen.checks.motion import joint_motion
from pandapen.errors import PandapenError
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.robot.velocity_limits import velocity_fraction
from pandapen.tracking.track import track

__all__ = ["ScreenedStart", "screen_start"]


@dataclass(frozen=True)
class ScreenedStart:
    """What the search looks at in a trace from one candidate start.

    Attributes:
        violations: The position and velocity limits the trace breaks.
        margin_rad: Its least distance of a free joint to its position limits [rad].
        margin_joint: The joint where it is least.
        peak_speed_use: The largest share of a velocity limit it uses (an FR3's envelope).
        condition_max: The Jacobian's largest condition number along it.
    """

    violations: tuple[LimitViolation, ...]
    margin_rad: float
    margin_joint: str
    peak_speed_use: float
    condition_max: float


def screen_start(
    model: PenModel, path: PenPath, q: FloatArray, *, correct: bool = True
) -> ScreenedStart | None:
    """Trace ``path`` from ``q``; its position and velocity violations, margin, speed.

    Screening traces skip the per-sample correction (``correct=False``): the feedback
    alone holds a coarse path within a millimetre, enough to rank candidates, and the
    chosen one is confirmed with it. Returns None when the path cannot be traced from
    ``q`` at all.
    """
    try:
        trace = track(model, path, q_start=q, correct=correct)
    except PandapenError:
        return None
    motion = joint_motion(model, trace)
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    speed_use = velocity_fraction(model, motion.q_rad, motion.qd_rad_s)  # an FR3's envelope
    violations = motion_limit_violations(model, motion)
    free = list(model.free_indices)
    gap = np.minimum(motion.q_rad - lower, upper - motion.q_rad)[:, free].min(axis=0)
    worst = int(np.argmin(gap))
    return ScreenedStart(
        violations,
        float(gap[worst]),
        JOINT_NAMES[free[worst]],
        float(np.abs(speed_use).max()),
        float(trace.condition_number.max()),
    )
