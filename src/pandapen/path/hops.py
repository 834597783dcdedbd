"""The pen's way between two strokes: off the board along its normal, over, onto the next.

A hop is one smooth curve that leaves the board along its normal and lands on the next
stroke's start along it (``hop_curves``): a Bezier curve whose control points stand on
the two normals, so that its curvature changes continuously and the arm never stops in
the air (with a touch band, the pen rises straight through it first); its height is the
lift, or sized to the jump (``hop_height_m``). Before a pause, the pen goes up, across and
down (``up_across_down``).
"""

from __future__ import annotations

import math

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board

__all__ = [
    "HOP_RISE_SHARE",
    "HOP_SHORTEST",
    "HOP_STEP_M",
    "hop_curves",
    "hop_height_m",
    "up_across_down",
]

HOP_STEP_M = 5e-4
"""Spacing of the points a hop's spline is fitted through [m]."""
HOP_SHORTEST = 0.2
"""A jump shorter than this share of the lift goes straight up and down instead."""
HOP_RISE_SHARE = 0.1
"""A hop sized to its jump (``hop_m`` > 0) rises at least this share of the jump."""
_FINE = 2000
"""Points of the curve's parameter its arc length is measured on."""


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

    From the board at ``from_uv`` to ``touch_m`` above ``to_uv`` (where a touch-down
    takes over), never higher than ``lift_m``: a cubic Bezier curve with its inner
    control points on the two normals. It leaves and lands along the normal, rises to
    ``lift_m`` midway, and its curvature changes continuously, so the pen slows only as
    much as the curve's one bend needs. (The rounded right angles this replaces bent
    over a millimetre or two, where the bend's torque rate held the pen back: the 16
    characters' hops at 0.1 m/s, k = 1, ``--hop 2 --corner-tolerance 0.127`` took 7.2 s,
    4.8 s as curves.) With a touch band the pen first rises straight through it, where
    the board may be, and stops at its top; the curve goes from there to the band's top
    over the next stroke (two curves). A jump shorter than ``HOP_SHORTEST`` of the lift
    goes straight up, across and down (the pen stops above).
    """
    a, b = np.asarray(from_uv, dtype=np.float64), np.asarray(to_uv, dtype=np.float64)
    jump = float(np.linalg.norm(b - a))
    up, across, down = up_across_down(board, a, b, lift_m, touch_m)
    if across is None:
        return [up, down]
    if jump < HOP_SHORTEST * lift_m:
        return [up, across, down]
    t = np.linspace(0.0, 1.0, _FINE + 1)
    bump = 3.0 * t * (1.0 - t)  # the control points' heights 0, c, c, 0 above the band
    along = t**2 * (3.0 - 2.0 * t)  # and their shares of the jump 0, 0, 1, 1
    height = touch_m + (lift_m - touch_m) * bump / bump.max()
    fine = board.to_world(a + np.outer(along, b - a), height)
    length = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(fine, axis=0), axis=1))])
    count = max(math.ceil(length[-1] / HOP_STEP_M), 2)
    picked = np.interp(np.linspace(0.0, length[-1], count + 1), length, np.arange(len(t)))
    rows = np.unique(np.append(np.round(picked).astype(np.int64), _FINE // 2))  # the top
    curve = fine[rows]
    if touch_m > 0.0:
        return [np.concatenate([up[:1], _line(up[0], curve[0])]), curve]
    return [curve]


def _line(start: FloatArray, end: FloatArray) -> FloatArray:
    """Points from ``start`` (excluded) to ``end`` at most ``HOP_STEP_M`` apart."""
    count = max(math.ceil(float(np.linalg.norm(end - start)) / HOP_STEP_M), 1)
    return np.asarray(start + np.outer(np.arange(1, count + 1) / count, end - start))
