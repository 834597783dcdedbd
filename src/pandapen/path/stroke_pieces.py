"""A stroke's pieces: cut at its stops, its other corners rounded, each kept faithful.

A stroke's vertex sharper than the corner angle is rounded by a smooth curve that passes
within the corner tolerance of it (``rounded_corner``), so that the pen keeps moving
through it; where that rounding would be tighter than ``BLEND_MIN_RADIUS_M`` the stroke is
cut there instead and the pen stops. A piece is then cut again wherever the C2 spline
through its vertices would stray from its polyline by more than ``PATH_TOLERANCE_M``.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from pandapen._validation import FloatArray

DENSE_STEP_M = 2e-3
"""Longest chord a spline piece is fitted through [m]."""
PATH_TOLERANCE_M = 2.5e-5
"""Farthest the pen's path may stray from a stroke's polyline [m]: with the curves'
flattening tolerance (``drawing.sources``), 0.05 mm from the drawing's true geometry."""

DEFAULT_CORNER_TOLERANCE_M = 5e-5
"""How far a rounded corner may pass from its vertex, the spline's own stray included
[m] (0.05 mm, the pen plotters' convention)."""
BLEND_MIN_RADIUS_M = 2e-4
"""A corner whose rounding within the tolerance would be tighter than this is a stop [m]."""
BLEND_CHORD_SHARE = 0.45
"""A rounding takes at most this share of each chord beside its vertex."""
_BLEND_POINTS = 41
"""Points a rounding is sampled at (its spline follows it within micrometres)."""


def stroke_pieces(stroke: FloatArray, corner_deg: float, tolerance_m: float) -> list[FloatArray]:
    """The stroke's pieces, each drawn from rest to rest, in order.

    Args:
        stroke: The stroke's polyline, (n, 2) or (n, 3) [m].
        corner_deg: A vertex that turns by more than this is a corner [deg].
        tolerance_m: How far a rounded corner may pass from its vertex [m]; 0 for a stop
            at every corner.
    """
    return [
        part for piece in _split_at_corners(stroke, corner_deg, tolerance_m)
        for part in _faithful(piece)
    ]  # fmt: skip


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


def _split_at_corners(
    stroke: FloatArray, corner_deg: float, tolerance_m: float
) -> list[FloatArray]:
    """The stroke cut at every corner that cannot be rounded, the others rounded.

    A corner is a vertex where the stroke's direction turns by more than the angle.
    """
    steps = np.diff(stroke, axis=0)
    chords = np.linalg.norm(steps, axis=1)
    heading = steps / chords[:, None]
    cosine = np.clip(np.einsum("ij,ij->i", heading[:-1], heading[1:]), -1.0, 1.0)
    corners = np.flatnonzero(cosine < math.cos(math.radians(corner_deg))) + 1
    budget = tolerance_m - PATH_TOLERANCE_M  # the spline's own stray is the rest
    parts: list[FloatArray] = []
    current: list[FloatArray] = []
    corner = set(corners.tolist())
    for k in range(len(stroke)):
        if k not in corner:
            current.append(stroke[k][None, :])
            continue
        arc = rounded_corner(
            stroke[k], heading[k - 1], heading[k], chords[k - 1], chords[k], budget
        )
        if arc is None:  # a stop: the stroke is cut here
            current.append(stroke[k][None, :])
            parts.append(np.concatenate(current))
            current = [stroke[k][None, :]]
        else:
            current.append(arc)
    parts.append(np.concatenate(current))
    return parts


def rounded_corner(
    vertex: FloatArray,
    heading_in: FloatArray,
    heading_out: FloatArray,
    chord_in: float,
    chord_out: float,
    deviation_m: float,
    min_radius_m: float = BLEND_MIN_RADIUS_M,
) -> FloatArray | None:
    """Points of a smooth rounding of a corner within ``deviation_m`` of its vertex.

    The quintic Bezier curve with control points ``v - L (1 - i / 3) h_in`` (i = 0, 1, 2)
    and ``v + L j / 3 h_out`` (j = 1, 2, 3) leaves the incoming chord and meets the
    outgoing one tangentially with zero curvature, so that the pen's acceleration builds up
    and dies away smoothly; it passes 0.2396 L |h_out - h_in| from the vertex at its middle
    (its nearest), and takes L of each chord, at most ``BLEND_CHORD_SHARE`` of it (it then
    passes nearer). None where its tightest radius would be under ``min_radius_m`` or the
    turn is over 135 deg.
    """
    if deviation_m <= 0.0:
        return None
    gap = float(np.linalg.norm(heading_out - heading_in))  # 2 sin(a / 2)
    if gap < 1e-6:  # no corner to round
        return np.asarray(vertex[None, :], dtype=np.float64)
    reach = min(deviation_m / (0.2396 * gap), BLEND_CHORD_SHARE * min(chord_in, chord_out))
    if gap > 2.0 * math.sin(math.radians(67.5)):
        return None
    control = np.array(
        [vertex - reach * (1.0 - i / 3.0) * heading_in for i in range(3)]
        + [vertex + reach * j / 3.0 * heading_out for j in range(1, 4)]
    )
    t = np.linspace(0.0, 1.0, 41)
    first = _bernstein(4, t) @ (5.0 * np.diff(control, axis=0))
    second = _bernstein(3, t) @ (20.0 * np.diff(control, n=2, axis=0))
    speed = np.linalg.norm(first, axis=1)
    dot = np.einsum("ij,ij->i", first, second)
    area = np.sqrt(np.maximum(speed**2 * np.einsum("ij,ij->i", second, second) - dot**2, 0.0))
    bend = area / speed**3  # |x' x x''| / |x'|^3, in the plane or in space
    if 1.0 / bend.max() < min_radius_m:
        return None
    return np.asarray(
        _bernstein(5, np.linspace(0.0, 1.0, _BLEND_POINTS)) @ control, dtype=np.float64
    )


def _bernstein(degree: int, t: FloatArray) -> FloatArray:
    """The Bernstein polynomials of a degree at parameters ``t``, (len(t), degree + 1)."""
    return np.column_stack(
        [math.comb(degree, i) * t**i * (1.0 - t) ** (degree - i) for i in range(degree + 1)]
    )
