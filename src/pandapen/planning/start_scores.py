"""How a drawing's start ranks: the margins its trace keeps, and its distance from rest.

A start's trace (coarse in the search's screening, fine when it is confirmed) is scored
by its worst normalised margin: to the position limits (``MARGIN_SCALE_RAD`` counts as
full), to the velocity limits at the drawing's speeds and to the conditioning's halt band;
among starts whose margins are alike, one near the rest pose (``NEAR_WEIGHT`` a radian)
ranks higher. Inside the limits first, then below the halt band, then the margins.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.path.drawing_path import grid_count
from pandapen.path.segments import Segment
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.robot.velocity_limits import velocity_bounds
from pandapen.tracking.trace import Trace

__all__ = ["MARGIN_SCALE_RAD", "NEAR_WEIGHT", "StartScore", "start_score"]

MARGIN_SCALE_RAD = 0.5
"""A position margin this large counts as full: beyond it more margin does not rank [rad]."""
NEAR_WEIGHT = 0.1
"""How much each radian from the rest pose costs a start, against its margins."""


@dataclass(frozen=True)
class StartScore:
    """What the search sees of a candidate's coarse or fine trace.

    Attributes:
        margin_rad: The least distance of any joint to its position limits [rad].
        margin_joint: The joint where it is least.
        speed_use: The highest share of a joint's velocity limit the drawing's speeds
            use along it.
        condition_max: The task Jacobian's largest condition number along it.
        distance_rad: Its start's largest joint distance from the rest pose [rad] (0
            with no rest pose).
    """

    margin_rad: float
    margin_joint: str
    speed_use: float
    condition_max: float
    distance_rad: float

    def worst(self, halt: float) -> float:
        """The worst of the normalised margins: position, velocity, conditioning."""
        return min(
            min(self.margin_rad, MARGIN_SCALE_RAD) / MARGIN_SCALE_RAD,
            1.0 - self.speed_use,
            1.0 - self.condition_max / halt,
        )

    def key(self, halt: float) -> tuple[bool, bool, float]:
        """Best first when sorted in reverse: inside the limits, below halt, then margins."""
        inside = self.margin_rad > 0.0
        return (
            inside,
            self.condition_max < halt,
            self.worst(halt) - NEAR_WEIGHT * self.distance_rad,
        )


def start_score(
    model: PenModel,
    trace: Trace,
    pieces: Sequence[Segment],
    step_m: float,
    timing: StrokeTiming,
    rest: FloatArray | None,
) -> StartScore:
    """Margins of a geometric trace: position, speed at the drawing's speeds, conditioning."""
    q = trace.q_rad
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    gap = np.minimum(q - lower, upper - q).min(axis=0)
    worst = int(np.argmin(gap))
    use = 0.0
    row = 0
    for piece in pieces:
        count = grid_count(piece, step_m)
        part = q[row : row + count]
        row += count - 1
        speed = timing.pen_speed_m_s if piece.pen_down else timing.travel_speed_m_s
        ds = np.maximum(np.diff(piece.grid(step_m)), 1e-12)[:, None]
        rate = np.abs(np.diff(part, axis=0)) / ds * speed
        low, high = velocity_bounds(model, part[:-1])
        use = max(use, float((rate / np.maximum(high, -low)).max()))
    distance = 0.0 if rest is None else float(np.abs(q[0] - rest).max())
    return StartScore(
        float(gap[worst]),
        JOINT_NAMES[worst],
        use,
        float(trace.task_condition_number.max()),
        distance,
    )
