"""The pen's way between two strokes: up the board's normal, across, down, corners rounded.

A hop leaves the board along its normal, crosses at its height and comes down along the
normal onto the next stroke's start, its two corners rounded so that the arm never stops
in the air (``hop_curves``); its height is the lift, or sized to the jump
(``hop_height_m``). Before a pause, the pen goes up, across and down (``up_across_down``).
"""

from __future__ import annotations

import math

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.path.stroke_pieces import BLEND_CHORD_SHARE, rounded_corner

__all__ = [
    "HOP_CORNER_SHARE",
    "HOP_RISE_SHARE",
    "HOP_SHORTEST",
    "HOP_STEP_M",
    "hop_curves",
    "hop_height_m",
    "up_across_down",
]

HOP_STEP_M = 5e-4
"""Spacing of the points a hop's spline is fitted through [m]."""
HOP_CORNER_SHARE = 0.45
"""A hop's corners are rounded over this share of the shorter of the lift and the jump."""
HOP_SHORTEST = 0.2
"""A jump shorter than this share of the lift goes straight up and down instead."""
HOP_RISE_SHARE = 0.1
"""A hop sized to its jump (``hop_m`` > 0) rises at least this share of the jump."""


def hop_height_m(jump_m: float, lift_m: float, touch_band_m: float, hop_m: float) -> float:
    """How high above the board a hop between two strokes rises [m].

    Sized to its jump: the band where the board may be, plus the larger of ``hop_m`` and
    ``HOP_RISE_SHARE`` of the jump, at most the lift. A short jump then rises a few
    millimetres instead of the whole lift: the normal is where the arm accelerates the
    pen least (joints 2 and 4), so the hop's time is mostly its rise and fall.

    Args:
        jump_m: The distance between the two strokes' ends on the board [m].
        lift_m: The highest a hop rises [m].
        touch_band_m: Where the board may be, either side of the planned one [m].
        hop_m: The least clearance over the band [m]; 0: the lift, whatever the jump.
    """
    if hop_m <= 0.0:
        return lift_m
    return min(lift_m, touch_band_m + max(hop_m, HOP_RISE_SHARE * jump_m))


def up_across_down(
    board: Board, from_uv: FloatArray, to_uv: FloatArray, lift_m: float, touch_m: float = 0.0
) -> tuple[FloatArray, FloatArray | None, FloatArray]:
    """Up the normal to ``lift_m``, across (None for no jump), down to ``touch_m`` above."""
    a, b = np.asarray(from_uv, dtype=np.float64), np.asarray(to_uv, dtype=np.float64)
    up = board.to_world(np.stack([a, a]), np.array([0.0, lift_m]))
    down = board.to_world(np.stack([b, b]), np.array([lift_m, touch_m]))
    across = None if np.linalg.norm(b - a) == 0.0 else np.stack([up[1], down[0]])
    return up, across, down


def hop_curves(
    board: Board, from_uv: FloatArray, to_uv: FloatArray, lift_m: float, touch_m: float = 0.0
) -> list[FloatArray]:
    """The pen's way between two strokes, in the world: one curve, or up and down.

    Straight up the normal to ``lift_m``, across at that height, straight down, its two
    corners rounded (``rounded_corner``, each taking ``HOP_CORNER_SHARE`` of the shorter of the
    lift and the jump): the pen never goes higher than the lift, crosses at the lift
    height but within the roundings, and moves only along the normal below them. A jump
    shorter than ``HOP_SHORTEST`` of the lift goes straight up, across and down (the pen
    stops above). It ends ``touch_m`` above the next stroke's start (where a touch-down
    takes over), the roundings taking their share of the lift above that.
    """
    jump = float(np.linalg.norm(np.asarray(to_uv) - np.asarray(from_uv)))
    up, across, down = up_across_down(board, from_uv, to_uv, lift_m, touch_m)
    if across is None:
        return [up, down]
    if jump < HOP_SHORTEST * lift_m:
        return [up, across, down]
    corners = [up[0], up[1], down[0], down[1]]
    reach = HOP_CORNER_SHARE * min(lift_m - touch_m, jump)
    points: list[FloatArray] = [corners[0][None, :]]
    for k in (1, 2):
        before, vertex, after = corners[k - 1], corners[k], corners[k + 1]
        h_in = (vertex - before) / np.linalg.norm(vertex - before)
        h_out = (after - vertex) / np.linalg.norm(after - vertex)
        arc = rounded_corner(vertex, h_in, h_out, reach / BLEND_CHORD_SHARE,
                       reach / BLEND_CHORD_SHARE, math.inf, min_radius_m=0.0)  # fmt: skip
        if arc is None:  # not for a right angle with room: the corner itself then
            arc = vertex[None, :]
        points.append(_line(points[-1][-1], arc[0]))
        points.append(arc[1:])
    points.append(_line(points[-1][-1], corners[3]))
    return [np.concatenate(points)]


def _line(start: FloatArray, end: FloatArray) -> FloatArray:
    """Points from ``start`` (excluded) to ``end`` at most ``HOP_STEP_M`` apart."""
    count = max(math.ceil(float(np.linalg.norm(end - start)) / HOP_STEP_M), 1)
    return np.asarray(start + np.outer(np.arange(1, count + 1) / count, end - start))
