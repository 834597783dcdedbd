"""The pieces of a drawing's path: lowering, stroke pieces, hops between strokes, lifting.

Each piece is a curve the pen follows from rest to rest. The pen comes down onto the
first stroke and goes up from the last along the board's normal (straight lines).
Between two strokes it hops: one smooth curve that leaves the board along its normal,
crosses at the lift height and comes down along the normal onto the next stroke's start
(its two corners rounded, ``hops.hop_curves``), so that the arm never stops in the air; before a
stroke the drawing pauses at, it goes up, across, rests above its start (the pause),
then down. A stroke is cut into pieces at its stops, its other corners rounded
(``stroke_pieces``). Each piece is a C2 cubic spline through its vertices (natural
ends), parametrised by arc length, so that the pen's velocity and acceleration are
continuous along it and a flattened curve is drawn as the curve it flattens. A piece of
two vertices is the line. ``Segment.grid`` samples a piece for the time laws: every
step, and closer where it bends tightly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import MissingDependencyError
from pandapen.path.hops import hop_curves, hop_height_m, up_across_down
from pandapen.path.smoothing import smoothest_curve
from pandapen.path.stroke_pieces import (
    DEFAULT_CORNER_TOLERANCE_M,
    PATH_TOLERANCE_M,
    stroke_pieces,
)

__all__ = ["DEFAULT_CORNER_TOLERANCE_M", "Segment", "drawing_segments"]

GRID_RADIUS_SHARE = 0.1
"""``Segment.grid`` spaces its points at most this share of the radius of curvature..."""
GRID_FINEST_M = 2e-5
"""...and at least this far apart [m]..."""
REFINED_STEP_M = 1e-3
"""...on grids of at most this step [m]; on coarser ones (a search's), at most..."""
COARSE_RADIUS_SHARE = 0.5
"""...this share of the radius of curvature apart."""

_BEND_STEP_M = 1e-5
"""Spacing at which ``Segment.grid`` reads a curve's bend [m]."""

_TABLE_STEPS = 16
"""Arc-length table entries per chord of a spline piece."""


@dataclass(frozen=True)
class Segment:
    """A curve the pen follows from rest to rest.

    Attributes:
        points: Its vertices in the world, (n, 3) [m].
        speed: Its cruise speed [m/s].
        pen_down: Whether the pen is on the board along it.
        stroke: The stroke it belongs to, -1 for pen-up moves.
        pause: Whether the pen rests at its end, up, until the user goes on
            (``Drawing.pauses``).
        touch: Whether it is a touch-down: the last of a lowering, down the normal onto
            the board through the band where the board may be, at a touch speed (its
            ``speed`` is that speed's cap for every time law).
    """

    points: FloatArray
    speed: float
    pen_down: bool
    stroke: int
    pause: bool = False
    touch: bool = False
    _curve: dict[str, Any] = field(default_factory=dict, init=False, repr=False, compare=False)

    def _table(self) -> tuple[Any, FloatArray, FloatArray]:
        """The spline (None for a line), and its arc-length table (u, s)."""
        if not self._curve:
            points = self.points
            chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
            u = np.concatenate([[0.0], np.cumsum(chords)])
            if len(points) == 2:
                self._curve.update(spline=None, u=u, s=u)
            else:
                try:
                    from scipy.interpolate import CubicSpline
                except ImportError:
                    raise MissingDependencyError("scipy", "draw", "drawing curves") from None

                spline = None
                if self.pen_down:  # a stroke: the smoothest curve within the tolerance
                    spline = smoothest_curve(u, points, PATH_TOLERANCE_M)
                if spline is None:
                    spline = CubicSpline(u, points, bc_type="natural")
                # _TABLE_STEPS points evenly along each chord's parameter span, then the end.
                step = np.diff(u)[:, None] / _TABLE_STEPS
                along = u[:-1, None] + np.arange(_TABLE_STEPS)[None, :] * step
                dense = np.concatenate([along.ravel(), u[-1:]])
                steps = np.linalg.norm(np.diff(spline(dense), axis=0), axis=1)
                self._curve.update(
                    spline=spline, u=dense, s=np.concatenate([[0.0], np.cumsum(steps)])
                )
        return self._curve["spline"], self._curve["u"], self._curve["s"]

    @property
    def length_m(self) -> float:
        """Arc length of the curve [m]."""
        return float(self._table()[2][-1])

    def at(self, s_m: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Points at arc lengths ``s_m``, the unit tangent there, and the curvature vector.

        Returns:
            ``(position [m], dx/ds, d2x/ds2 [1/m])``, each (len(s), 3).
        """
        spline, u_table, s_table = self._table()
        s = np.clip(np.asarray(s_m, dtype=np.float64), 0.0, s_table[-1])
        if spline is None:
            tangent = (self.points[1] - self.points[0]) / max(s_table[-1], 1e-300)
            return (
                self.points[0] + s[:, None] * tangent,
                np.repeat(tangent[None, :], len(s), axis=0),
                np.zeros((len(s), 3)),
            )
        u = np.interp(s, s_table, u_table)
        first, second = spline(u, 1), spline(u, 2)
        speed = np.linalg.norm(first, axis=1, keepdims=True)
        tangent = first / speed
        # d2x/ds2 = (x'' - (x'' . t) t) / |x'|^2 for the parameter u.
        normal = second - np.einsum("ij,ij->i", second, tangent)[:, None] * tangent
        return spline(u), tangent, normal / speed**2

    def grid(self, step_m: float) -> FloatArray:
        """Arc lengths that sample the curve for a time law [m].

        At most ``step_m`` apart, from 0 to the length, at least 5 points, and closer where
        it bends: for a grid of at most ``REFINED_STEP_M`` (the time laws') at most
        ``GRID_RADIUS_SHARE`` of the radius of curvature apart (not closer than
        ``GRID_FINEST_M``, and with ``END_SHARES`` of its first and last steps at its
        ends); for a coarser one (a search's) at most ``COARSE_RADIUS_SHARE`` of it (not
        closer than a quarter of the step).
        """
        key = f"grid {step_m!r}"
        if key not in self._curve:
            length = self.length_m
            _, _, s_table = self._table()
            if len(self.points) == 2:
                spacing = np.full(2, step_m)
                s_table = np.array([0.0, length])
            else:
                from scipy.ndimage import maximum_filter1d

                s_table = np.linspace(0.0, length, max(math.ceil(length / _BEND_STEP_M), 2) + 1)
                bend = np.linalg.norm(self.at(s_table)[2], axis=1)
                # The tightest bend within half a step either side sets the spacing there.
                width = 2 * math.ceil(0.5 * step_m / _BEND_STEP_M) + 1
                bend = maximum_filter1d(bend, width, mode="nearest")
                radius = 1.0 / np.maximum(bend, 1e-300)
                fine = step_m <= REFINED_STEP_M
                share, finest = (
                    (GRID_RADIUS_SHARE, GRID_FINEST_M)
                    if fine
                    else (COARSE_RADIUS_SHARE, 0.25 * step_m)
                )
                spacing = np.clip(share * radius, finest, step_m)
            # Points evenly spaced in the integral of 1 / spacing: where it is finer, closer.
            density = np.concatenate(
                [[0.0], np.cumsum(np.diff(s_table) / np.minimum(spacing[:-1], spacing[1:]))]
            )
            count = max(math.ceil(density[-1] - 1e-9), 4) + 1
            grid = np.interp(np.linspace(0.0, density[-1], count), density, s_table)
            grid[0], grid[-1] = 0.0, length
            if step_m <= REFINED_STEP_M:
                grid = _with_refined_ends(grid)
            self._curve[key] = grid
        return np.asarray(self._curve[key], dtype=np.float64)


def drawing_segments(
    board: Board,
    drawing: Drawing,
    *,
    lift_m: float,
    pen_speed_m_s: float,
    travel_speed_m_s: float,
    corner_deg: float,
    corner_tolerance_m: float = DEFAULT_CORNER_TOLERANCE_M,
    touch_band_m: float = 0.0,
    touch_speed_m_s: float = 0.01,
    hop_m: float = 0.0,
) -> list[Segment]:
    """Lower, stroke pieces, a hop between each two strokes, and lift, in drawing order.

    Args:
        board: Where the drawing is.
        drawing: Strokes in board coordinates [m].
        lift_m: Height of pen-up travel above the board [m]: a hop's height across, and
            the height of the first lowering and the last lift.
        pen_speed_m_s: Cruise speed of the stroke pieces [m/s].
        travel_speed_m_s: Cruise speed of the pen-up moves [m/s].
        corner_deg: A stroke's vertex that turns by more than this is a corner [deg]:
            rounded within ``corner_tolerance_m``, or a stop.
        corner_tolerance_m: How far a rounded corner may pass from its vertex [m]; 0 for
            a stop at every corner.
        touch_band_m: Every lowering ends with a touch-down over this band above the
            board, where the board may be [m] (0: none, the pen comes down at travel speed
            onto the board).
        touch_speed_m_s: The touch-down's speed [m/s].
        hop_m: A hop's least clearance over the band [m] (``hop_height_m``); 0: every
            hop rises to ``lift_m``.
    """
    segments: list[Segment] = []
    paused = {pause.before_stroke for pause in drawing.pauses}
    touch = touch_band_m
    for index, stroke in enumerate(drawing.strokes):
        if index == 0:
            lower = board.to_world(np.stack([stroke[0], stroke[0]]), np.array([lift_m, touch]))
            segments.append(Segment(lower, travel_speed_m_s, False, -1))
        elif index in paused:
            up, across, down = up_across_down(
                board, drawing.strokes[index - 1][-1], stroke[0], lift_m, touch
            )
            if across is not None:
                segments.append(Segment(up, travel_speed_m_s, False, -1))
            segments.append(
                Segment(up if across is None else across, travel_speed_m_s, False, -1, pause=True)
            )
            segments.append(Segment(down, travel_speed_m_s, False, -1))
        else:
            a, b = drawing.strokes[index - 1][-1], stroke[0]
            height = hop_height_m(float(np.linalg.norm(b - a)), lift_m, touch, hop_m)
            for hop in hop_curves(board, a, b, height, touch):
                segments.append(Segment(hop, travel_speed_m_s, False, -1))
        if touch > 0.0:
            down = board.to_world(np.stack([stroke[0], stroke[0]]), np.array([touch, 0.0]))
            segments.append(Segment(down, touch_speed_m_s, False, -1, touch=True))
        for part in stroke_pieces(stroke, corner_deg, corner_tolerance_m):
            segments.append(Segment(board.to_world(part), pen_speed_m_s, True, index))
    last = drawing.strokes[-1][-1]
    lift = board.to_world(np.stack([last, last]), np.array([0.0, lift_m]))
    segments.append(Segment(lift, travel_speed_m_s, False, -1))
    return [s for s in segments if s.length_m > 0.0]


END_SHARES = (0.01, 0.03, 0.1, 0.3)
"""A time law's grid also has points this share of its first and last steps from its
ends: the law starts and ends at rest, and the ramp from rest to a touch-down's or a
stroke's speed is a fraction of a step long (TOPP-RA's acceleration is constant over a
step, so a ramp held to a whole step takes up to twice as long as it needs)."""


def _with_refined_ends(grid: FloatArray) -> FloatArray:
    """The grid with ``END_SHARES`` of its first and last steps inserted at its ends."""
    if len(grid) < 3:
        return grid
    shares = np.asarray(END_SHARES)
    first, last = grid[1] - grid[0], grid[-1] - grid[-2]
    return np.concatenate(
        [
            grid[:1],
            grid[0] + shares * first,
            grid[1:-1],
            (grid[-1] - shares * last)[::-1],
            grid[-1:],
        ]
    )
