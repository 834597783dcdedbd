"""The smoothest curve within a tolerance of a stroke's polyline.

A drawing's polylines come from fonts on a coarse grid (Hershey's glyphs are drawn on
integer coordinates, a millimetre apart on 30 mm text) and from curves flattened into
chords. The C2 spline *through* their vertices follows every vertex's rounding: its
curvature swings from vertex to vertex, and at the pen's speed a curvature that changes
fast asks the arm for a jerk and a torque rate (d3q/ds3 v^3) it must slow down for. The
natural cubic smoothing spline (``scipy.interpolate.make_smoothing_spline``) trades
closeness to the vertices for a smaller bending energy (the integral of the squared
second derivative) by its parameter lam: the curve here takes the largest lam that
keeps it within the tolerance of the polyline at its vertices and along its chords, and
is then moved, by a straight line's worth, to start and end exactly where the polyline
does. Where no lam keeps it within the tolerance, the interpolating spline is used.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pandapen._validation import FloatArray

__all__ = ["SmoothCurve", "smoothest_curve"]

_LAM_RANGE = (-16.0, 2.0)
"""The bisection's range of log10 lam [m^3, for a curve of arc-length parameter]."""
_BISECTIONS = 10
"""Halvings of the range of log10 lam (then within 0.02 of a decade)."""
_FEWEST = 5
"""Points the smoothing spline needs (scipy's); fewer keep the spline through them."""
_CHORD_SHARES = (0.25, 0.5, 0.75)
"""Where along each chord the curve is held to the tolerance, as well as at the vertices."""


class SmoothCurve:
    """A smoothing spline of every coordinate, exact at both ends (``smoothest_curve``).

    Called as a ``scipy.interpolate.CubicSpline`` is: ``curve(u, nu)`` gives the
    ``nu``-th derivative along the parameter u [m], (len(u), dims).
    """

    def __init__(self, spline: Any, offsets: tuple[FloatArray, FloatArray], span_m: float) -> None:
        self._spline = spline
        self._start, self._end = offsets  # what each end is moved by [m]
        self._span = span_m

    def __call__(self, u: FloatArray, nu: int = 0) -> FloatArray:
        """The curve (``nu`` = 0) or its ``nu``-th derivative at parameters ``u`` [m]."""
        u = np.atleast_1d(np.asarray(u, dtype=np.float64))
        values = np.array(self._spline(u, nu), dtype=np.float64)
        if nu == 0:
            share = (u / self._span)[:, None]
            values += (1.0 - share) * self._start + share * self._end
        elif nu == 1:
            values += (self._end - self._start) / self._span
        return np.asarray(values, dtype=np.float64)


def smoothest_curve(u: FloatArray, points: FloatArray, tolerance_m: float) -> SmoothCurve | None:
    """The smoothest spline of ``points`` against ``u`` within ``tolerance_m`` of them.

    Args:
        u: The points' parameters (their chord lengths from the first), increasing, (n,) [m].
        points: The polyline, (n, dims) [m].
        tolerance_m: How far the curve may pass from the polyline, at its vertices and at
            a quarter, half and three quarters of each chord [m].

    Returns:
        The curve, or None for fewer than 5 points or where no smoothing keeps it within
        the tolerance (then the spline through the points is the one to use).
    """
    from scipy.interpolate import make_smoothing_spline

    u = np.asarray(u, dtype=np.float64)
    points = np.asarray(points, dtype=np.float64)
    span = float(u[-1])
    if len(points) < _FEWEST or not span > 0.0:
        return None
    share = np.asarray(_CHORD_SHARES)
    at = np.concatenate([u, (u[:-1, None] + share[None, :] * np.diff(u)[:, None]).ravel()])
    along = points[:-1, None, :] + share[None, :, None] * np.diff(points, axis=0)[:, None, :]
    held = np.concatenate([points, along.reshape(-1, points.shape[1])])

    def fitted(log_lam: float) -> SmoothCurve:
        lam = 10.0**log_lam
        # Every coordinate at once, about the first point (the fit's rounding scales with
        # the coordinates' size: a board's plane is kept to a picometre about it).
        spline = make_smoothing_spline(u, points - points[0], lam=lam)
        ends = spline(np.array([0.0, span]))  # about the first point
        return SmoothCurve(spline, (points[0] - ends[0], points[-1] - ends[1]), span)

    def within(curve: SmoothCurve) -> bool:
        stray = np.linalg.norm(curve(at) - held, axis=1)
        return bool(np.all(np.isfinite(stray))) and float(stray.max()) <= tolerance_m

    key = _shape_key(u, points, tolerance_m)
    known = _KNOWN_LAMS.get(key)
    if known is not None and within(curve := fitted(known)):
        return curve  # the same shape on another board: the same weight
    low, high = _LAM_RANGE
    best = fitted(low)
    if not within(best):
        return None
    for _ in range(_BISECTIONS):
        middle = 0.5 * (low + high)
        curve = fitted(middle)
        if within(curve):
            low, best = middle, curve
        else:
            high = middle
    if len(_KNOWN_LAMS) >= _KNOWN_MOST:
        _KNOWN_LAMS.clear()
    _KNOWN_LAMS[key] = low
    return best


_KNOWN_LAMS: dict[bytes, float] = {}
"""The weight (log10 lam) found for each shape: a search across boards builds the same
pieces again in other places, and the fit does not depend on where a shape lies."""
_KNOWN_MOST = 4096
"""Shapes kept at most (then forgotten at once)."""


def _shape_key(u: FloatArray, points: FloatArray, tolerance_m: float) -> bytes:
    """What the fit depends on, the same wherever the shape lies (a rigid motion of it).

    The tolerance, the chord lengths, the cosines between consecutive chords and the dot
    products of consecutive turns (whether the polyline turns on the same way), rounded
    to 1e-12: a key that misses only costs the search, and a weight is checked against
    the tolerance before it is used.
    """
    steps = np.diff(points, axis=0)
    if steps.shape[1] == 2:
        steps = np.column_stack([steps, np.zeros(len(steps))])
    lengths = np.linalg.norm(steps, axis=1)
    cosines = np.einsum("ij,ij->i", steps[:-1], steps[1:]) / (lengths[:-1] * lengths[1:])
    turns = np.cross(steps[:-1], steps[1:])
    same_way = np.einsum("ij,ij->i", turns[:-1], turns[1:])
    parts = [np.array([tolerance_m]), np.diff(u), cosines, same_way]
    return np.round(np.concatenate(parts), 12).tobytes()
