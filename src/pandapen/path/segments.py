"""The pieces of a drawing's path: lowering, stroke pieces, lifting and travel.

Each piece is a curve the pen follows from rest to rest. Pen-up pieces are straight
lines (along the board's normal, or parallel to the board at the lift height). A stroke
is cut at every vertex sharper than the corner angle, where the pen must stop; each piece
between is a C2 cubic spline through its vertices (natural ends), parametrised by arc
length, so that the pen's velocity and acceleration are continuous along it and a
flattened curve is drawn as the curve it flattens. A piece of two vertices is the line.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import MissingDependencyError

__all__ = ["Segment", "drawing_segments"]

DENSE_STEP_M = 2e-3
"""Longest chord a spline piece is fitted through [m]."""
PATH_TOLERANCE_M = 2.5e-5
"""Farthest the pen's path may stray from a stroke's polyline [m]: with the curves'
flattening tolerance (``drawing.sources``), 0.05 mm from the drawing's true geometry."""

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
    """

    points: FloatArray
    speed: float
    pen_down: bool
    stroke: int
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

                spline = CubicSpline(u, points, bc_type="natural")
                dense = np.concatenate(
                    [
                        np.linspace(a, b, _TABLE_STEPS, endpoint=False)
                        for a, b in itertools.pairwise(u)
                    ]
                    + [u[-1:]]
                )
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


def drawing_segments(
    board: Board,
    drawing: Drawing,
    *,
    lift_m: float,
    pen_speed_m_s: float,
    travel_speed_m_s: float,
    corner_deg: float,
) -> list[Segment]:
    """Lower, stroke pieces, lift and travel, in drawing order.

    Args:
        board: Where the drawing is.
        drawing: Strokes in board coordinates [m].
        lift_m: Height of pen-up travel above the board [m].
        pen_speed_m_s: Cruise speed of the stroke pieces [m/s].
        travel_speed_m_s: Cruise speed of the pen-up moves [m/s].
        corner_deg: Strokes are cut at vertices that turn by more than this [deg].
    """
    segments: list[Segment] = []
    for index, stroke in enumerate(drawing.strokes):
        start = board.to_world(stroke[0])
        above_start = board.to_world(stroke[0], lift_m)
        if index > 0:
            previous_end = board.to_world(drawing.strokes[index - 1][-1], lift_m)
            segments.append(
                Segment(np.stack([previous_end, above_start]), travel_speed_m_s, False, -1)
            )
        segments.append(Segment(np.stack([above_start, start]), travel_speed_m_s, False, -1))
        for piece in _split_at_corners(stroke, corner_deg):
            for part in _faithful(piece):
                segments.append(Segment(board.to_world(part), pen_speed_m_s, True, index))
        end = board.to_world(stroke[-1])
        segments.append(
            Segment(
                np.stack([end, board.to_world(stroke[-1], lift_m)]), travel_speed_m_s, False, -1
            )
        )
    return [s for s in segments if s.length_m > 0.0]


def _faithful(piece: FloatArray) -> list[FloatArray]:
    """The piece, split where its spline would stray from its polyline by more than allowed.

    The piece's chords are first cut to at most ``DENSE_STEP_M`` (a spline through a long
    straight chord beside a curve bows); then the spline through the vertices is compared
    with the polyline at points along every chord, and where it strays by more than
    ``PATH_TOLERANCE_M`` the piece is cut at the vertex nearest the worst (the pen stops
    there), until every part keeps within it.
    """
    if len(piece) <= 2:
        return [piece]  # a line: the line itself
    points = _densified(piece)
    u = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    from scipy.interpolate import CubicSpline

    spline = CubicSpline(u, points, bc_type="natural")
    share = np.array([0.25, 0.5, 0.75])
    at = (u[:-1, None] + share[None, :] * np.diff(u)[:, None]).ravel()
    chord_points = points[:-1, None, :] + share[None, :, None] * np.diff(points, axis=0)[:, None, :]
    stray = np.linalg.norm(spline(at) - chord_points.reshape(-1, points.shape[1]), axis=1)
    worst = int(np.argmax(stray))
    if stray[worst] <= PATH_TOLERANCE_M:
        return [points]
    chord = worst // len(share)
    cut = chord + 1 if chord + 1 < len(points) - 1 else chord
    cut = min(max(cut, 1), len(points) - 2)
    return _faithful(points[: cut + 1]) + _faithful(points[cut:])


def _densified(piece: FloatArray) -> FloatArray:
    """The polyline with every chord longer than ``DENSE_STEP_M`` cut evenly."""
    parts = [piece[:1]]
    for a, b in itertools.pairwise(piece):
        count = max(math.ceil(float(np.linalg.norm(b - a)) / DENSE_STEP_M), 1)
        parts.append(a + np.outer(np.arange(1, count + 1) / count, b - a))
    return np.concatenate(parts)


def _split_at_corners(stroke: FloatArray, corner_deg: float) -> list[FloatArray]:
    """The stroke cut at every vertex where its direction turns by more than the angle."""
    steps = np.diff(stroke, axis=0)
    heading = steps / np.linalg.norm(steps, axis=1, keepdims=True)
    cosine = np.einsum("ij,ij->i", heading[:-1], heading[1:])
    corners = np.flatnonzero(cosine < math.cos(math.radians(corner_deg))) + 1
    bounds = [0, *corners.tolist(), len(stroke) - 1]
    return [stroke[a : b + 1] for a, b in itertools.pairwise(bounds)]
