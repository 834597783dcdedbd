"""The planned motion as one timeline a page plays: approach, drawing, retreat.

``Timeline`` joins the plan's approach, its drawing and its retreat on one clock, with
the phase of each sample, the pen tip and whether it is down (the ink appears where it
is), and the joints' margins to their limits. A page plays it at any speed and jumps
anywhere: ``index_at`` finds the sample for a time; ``ink_until`` the ink drawn by then.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.planning import Plan
from pandapen.robot import JOINT_NAMES

__all__ = ["PHASES", "Timeline"]

PHASES = ("approach", "drawing", "retreat")
"""The phases of a timeline, by their number in ``Timeline.phase``."""
MAX_INK_SEGMENTS = 4000
"""The ink is shown with at most this many segments (a page draws it at every frame)."""


@dataclass(frozen=True)
class Timeline:
    """A plan's whole motion on one clock.

    Attributes:
        t_s: Sample times from the approach's start, (N,) [s].
        q_rad: The arm's joints, (N, 7) [rad].
        phase: Each sample's phase, an index into ``PHASES``, (N,).
        tip_in_world: The pen tip, (N, 3) [m].
        pen_down: Whether the pen is on the board, (N,).
        lower_rad: The joints' lower limits, (7,) [rad].
        upper_rad: Their upper limits, (7,) [rad].
    """

    t_s: FloatArray
    q_rad: FloatArray
    phase: np.ndarray
    tip_in_world: FloatArray
    pen_down: np.ndarray
    lower_rad: FloatArray
    upper_rad: FloatArray

    @classmethod
    def from_plan(cls, plan: Plan) -> Timeline:
        """The approach, the drawing and the retreat of a drawing's plan, one after the other."""
        trace, model = plan.trace, plan.model
        parts_t, parts_q, parts_phase, parts_tip, parts_down = [], [], [], [], []
        clock = 0.0
        pieces = [
            (plan.approach.t_s, plan.approach.q_rad, 0) if plan.approach is not None else None,
            (trace.t_s, trace.q_rad, 1),
            (plan.retreat.t_s, plan.retreat.q_rad, 2) if plan.retreat is not None else None,
        ]
        for piece in pieces:
            if piece is None:
                continue
            t_s, q_rad, phase = piece
            t = np.asarray(t_s, dtype=np.float64) - float(t_s[0])
            parts_t.append(t + clock)
            clock += float(t[-1]) + (float(t[1] - t[0]) if len(t) > 1 else 0.0)
            parts_q.append(np.asarray(q_rad, dtype=np.float64))
            parts_phase.append(np.full(len(t), phase))
            if phase == 1:
                parts_tip.append(np.asarray(trace.pen_tip_in_world))
                parts_down.append(np.asarray(trace.path.pen_down, dtype=bool))
            else:
                parts_tip.append(model.pen_tip_positions(np.asarray(q_rad)))
                parts_down.append(np.zeros(len(t), dtype=bool))
        return cls(
            np.concatenate(parts_t), np.concatenate(parts_q), np.concatenate(parts_phase),
            np.concatenate(parts_tip), np.concatenate(parts_down),
            model.lower_limits_rad, model.upper_limits_rad,
        )  # fmt: skip

    @property
    def duration_s(self) -> float:
        """The whole motion's time [s]."""
        return float(self.t_s[-1])

    def index_at(self, time_s: float) -> int:
        """The last sample at or before ``time_s`` (clamped to the timeline)."""
        k = int(np.searchsorted(self.t_s, time_s, side="right")) - 1
        return min(max(k, 0), len(self.t_s) - 1)

    def ink_until(self, index: int) -> tuple[FloatArray, np.ndarray]:
        """The pen tip and pen-down flags up to ``index``, thinned for a page to draw."""
        stride = max(1, int(np.ceil(len(self.t_s) / MAX_INK_SEGMENTS)))
        picks = np.arange(0, index + 1, stride)
        down = self.pen_down[picks].copy()
        # A thinned sample stands for the ones it skips: the pen is down up to it only
        # where it is down at every sample since the previous one kept.
        for j in range(1, len(picks)):
            down[j] = bool(self.pen_down[picks[j - 1] : picks[j] + 1].all())
        return self.tip_in_world[picks], down

    def margins_rad(self, index: int) -> FloatArray:
        """Each joint's distance to its nearer position limit at a sample, (7,) [rad]."""
        q = self.q_rad[index]
        return np.asarray(np.minimum(q - self.lower_rad, self.upper_rad - q), dtype=np.float64)

    def worst_margins_rad(self) -> FloatArray:
        """Each joint's smallest distance to a position limit over the motion, (7,) [rad]."""
        margins = np.minimum(self.q_rad - self.lower_rad, self.upper_rad - self.q_rad)
        return np.asarray(margins.min(axis=0), dtype=np.float64)

    def describe(self, index: int) -> str:
        """The sample's phase, time and the joint nearest its limit, in words."""
        margins = self.margins_rad(index)
        nearest = int(np.argmin(margins))
        return (
            f"{PHASES[int(self.phase[index])]}, t = {self.t_s[index]:.2f} of "
            f"{self.duration_s:.2f} s; nearest a limit: {JOINT_NAMES[nearest]} "
            f"{margins[nearest]:.2f} rad"
        )
