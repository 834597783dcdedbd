"""Filling a region with ink: parallel lines at the pen's width, joined back and forth.

A pen draws a filled area as hatching: parallel lines ``spacing`` apart (the pen's width
covers the area when the spacing is at most the width), at an angle, crossed by a second
set at right angles when asked. Lines are joined boustrophedon: the end of one line
goes on to the nearer end of the next line's piece when the step between them lies
inside the region, so a convex region is one stroke and the pen lifts only where the
region's shape makes it. The region's outline is drawn too (``outline``), so that its
edge is as sharp as the file's.

Everything is in the units the region is given in; shapely does the geometry.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError

__all__ = ["LINE_WIDTH_RANGE_M", "check_line_width", "hatch", "join_back_and_forth", "outline"]

LINE_WIDTH_RANGE_M = (5e-5, 0.05)
"""A pen's width and a hatching's spacing are within these [m]: below, the lines of a
fill would be counted in hundreds of thousands; above, no pen draws that wide."""


def check_line_width(name: str, value_m: float) -> float:
    """``value_m`` if it is within ``LINE_WIDTH_RANGE_M``.

    Raises:
        InvalidParameterError: If it is not.
    """
    low, high = LINE_WIDTH_RANGE_M
    value = float(value_m)
    if not low <= value <= high:
        raise InvalidParameterError(name, value, f"{low:g} to {high:g} m")
    return value


JOIN_TOLERANCE = 0.05
"""How far outside the region a joining step may stray, in spacings (rounding). A step
inside the region inks what the hatching inks anyway, however long it is."""


def hatch(
    region: Any, spacing: float, angle_rad: float = math.radians(45.0), *, cross: bool = False
) -> list[FloatArray]:
    """Hatch lines that fill ``region``, joined into as few polylines as it allows.

    Args:
        region: A shapely (multi)polygon.
        spacing: Distance between neighbouring lines (> 0), in the region's units.
        angle_rad: Direction of the lines from the x axis [rad].
        cross: Add a second set at right angles.

    Returns:
        Polylines, (n, 2) each.
    """
    if region.is_empty or not spacing > 0.0:
        return []
    lines = _one_way(region, spacing, angle_rad)
    if cross:
        lines += _one_way(region, spacing, angle_rad + 0.5 * math.pi)
    return lines


def outline(region: Any) -> list[FloatArray]:
    """The region's boundary rings as closed polylines."""
    import shapely

    rings: list[FloatArray] = []
    for polygon in shapely.get_parts(region):
        if polygon.geom_type != "Polygon" or polygon.is_empty:
            continue
        for ring in (polygon.exterior, *polygon.interiors):
            points = np.asarray(ring.coords, dtype=np.float64)
            if len(points) >= 3:
                rings.append(points)
    return rings


def _one_way(region: Any, spacing: float, angle_rad: float) -> list[FloatArray]:
    """One set of parallel lines, each piece inside the region, joined back and forth."""
    import shapely
    from shapely import affinity
    from shapely.prepared import prep

    degrees = math.degrees(angle_rad)
    turned = affinity.rotate(region, -degrees, origin=(0.0, 0.0))
    x0, y0, x1, y1 = turned.bounds
    count = max(math.ceil((y1 - y0) / spacing - 1e-9), 1)  # each line inks +-spacing/2
    offsets = y0 + 0.5 * ((y1 - y0) - (count - 1) * spacing) + spacing * np.arange(count)
    rays = shapely.linestrings(
        np.stack(
            [np.full(len(offsets), x0 - spacing), offsets, np.full(len(offsets), x1 + spacing),
             offsets], axis=1,
        ).reshape(-1, 2, 2)
    )  # fmt: skip
    cut = shapely.intersection(rays, turned)
    inside = prep(turned.buffer(JOIN_TOLERANCE * spacing))
    rows = []
    for row, piece in enumerate(cut):
        y = float(offsets[row])
        runs = sorted(
            (
                sorted(np.asarray(part.coords)[:, 0].tolist())
                for part in shapely.get_parts(piece)
                if part.geom_type == "LineString" and part.length > 0.0
            ),
            key=lambda xs: xs[0],
        )
        rows.append([(np.array([xs[0], y]), np.array([xs[-1], y])) for xs in runs])

    def joinable(last: FloatArray, near: FloatArray, *_: FloatArray) -> bool:
        return bool(inside.covers(shapely.LineString([last, near])))

    strokes = join_back_and_forth(rows, joinable)
    radians = math.radians(degrees)
    turn = np.array(
        [[math.cos(radians), -math.sin(radians)], [math.sin(radians), math.cos(radians)]]
    )
    return [stroke @ turn.T for stroke in strokes]


def join_back_and_forth(
    rows: Sequence[Sequence[tuple[FloatArray, FloatArray]]],
    joinable: Callable[[FloatArray, FloatArray, FloatArray, FloatArray], bool],
) -> list[FloatArray]:
    """Parallel runs, row after row, joined back and forth into as few polylines as allowed.

    Each run of a row goes on from the end of a polyline that ended on the row before (the
    nearest first), entering at its nearer end, when ``joinable(last, near, far,
    previous)`` says so: ``last`` the polyline's end, ``near`` and ``far`` the run's ends,
    ``previous`` the start of the polyline's last run. A run no polyline takes starts one.

    Args:
        rows: Each row's runs, as their two ends (2,) each.
        joinable: Whether the step from ``last`` to ``near`` may be drawn.

    Returns:
        The polylines, (n, 2) each.
    """
    strokes: list[list[FloatArray]] = []
    ends: list[int] = []  # the polylines that ended on the previous row
    for runs in rows:
        free, reached = list(ends), []
        for a, b in runs:
            joined = None
            for index in sorted(free, key=lambda i: _nearest(strokes[i][-1], a, b)):
                last = strokes[index][-1]
                near, far = (a, b) if _gap(last, a) <= _gap(last, b) else (b, a)
                if joinable(last, near, far, strokes[index][-2]):
                    strokes[index] += [near, far]
                    joined = index
                    break
            if joined is None:
                strokes.append([a, b])
                joined = len(strokes) - 1
            else:
                free.remove(joined)
            reached.append(joined)
        ends = reached
    return [np.asarray(stroke, dtype=np.float64) for stroke in strokes]


def _nearest(last: FloatArray, a: FloatArray, b: FloatArray) -> float:
    return min(_gap(last, a), _gap(last, b))


def _gap(a: FloatArray, b: FloatArray) -> float:
    return math.hypot(float(a[0] - b[0]), float(a[1] - b[1]))
