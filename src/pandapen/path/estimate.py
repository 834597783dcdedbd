"""A drawing's time before anything is planned: its pieces at their constant-speed laws.

Planning a drawing tracks every sample with the arm; its time, at constant pen speed, is
already fixed by the pieces (``segments``: lowering, strokes, lifts, hops) and their
ramps (``ramp_law``), with the force's rests at each stroke's ends and the first
touch-down's search (``StrokeTiming.touch_search_samples``). Only where the arm's
joints would be too fast does planning slow a piece down (``timing.caps``), and the
time-optimal law is faster. ``estimate_duration`` sums those laws in closed form, without
sampling them: a preview of a drawing of thousands of strokes in a fraction of a second.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.path.drawing_path import force_ramp_s, ramp_profile, segments
from pandapen.path.stroke_timing import StrokeTiming

__all__ = ["DurationEstimate", "estimate_duration"]


@dataclass(frozen=True)
class DurationEstimate:
    """A drawing's time at constant pen speed, as planning would sample it.

    Attributes:
        duration_s: The whole drawing [s].
        pen_down_s: Of it, with the pen on the board (strokes and the force's rests) [s].
        pen_up_s: Lowering, lifting and the hops between strokes [s].
        pieces: How many pieces it has.
    """

    duration_s: float
    pen_down_s: float
    pen_up_s: float
    pieces: int


def estimate_duration(
    board: Board, drawing: Drawing, timing: StrokeTiming | None = None, *, pen_force_N: float = 5.0
) -> DurationEstimate:
    """The drawing's time at constant pen speed, from its pieces, nothing tracked.

    Args:
        board: The board.
        drawing: The drawing.
        timing: Lift, speeds, acceleration and rate; ``StrokeTiming()`` by default.
        pen_force_N: The pen's force [N] (its ramps rest the pen at each stroke's ends).

    Returns:
        The time the constant-speed law samples, before any slow-down the arm's joints
        would need (a plan is this long, or longer where it is slowed).
    """
    timing = StrokeTiming() if timing is None else timing
    pieces = segments(board, drawing, timing)
    rate = timing.rate_hz
    dwell = round(force_ramp_s(pen_force_N) * rate) / rate
    down = up = 0.0
    if dwell > 0.0:  # the first touch-down's search, as the path rests it (0 without a band)
        up += timing.touch_search_samples / rate
    for index, piece in enumerate(pieces):
        speed, tau = ramp_profile(piece.speed, piece.length_m, timing.acceleration_m_s2)
        total = 2.0 * tau + (piece.length_m - speed * tau) / speed
        sampled = math.ceil(total * rate - 1e-9) / rate
        if piece.pen_down:
            first = index == 0 or not pieces[index - 1].pen_down
            last = index == len(pieces) - 1 or not pieces[index + 1].pen_down
            down += sampled + dwell * (first + last)
        else:
            up += sampled
    return DurationEstimate(down + up, down, up, len(pieces))
