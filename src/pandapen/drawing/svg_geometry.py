"""An SVG shape's geometry: its subpaths as polylines, its dots, its area, its extent.

Straight segments stay exact (their two ends); curves (arcs, Bezier curves) are
flattened by bisection until every chord is within the tolerance of the curve. A
subpath of no length (``M12 8v0``), or much shorter than the stroke is wide
(``M12 8h.01``, as icon sets draw a dot), shows as a dot where its stroke has round or
square caps (SVG's rule for zero-length subpaths); with butt caps it shows nothing.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pandapen._validation import FloatArray

__all__ = ["DOT_CAPS", "DOT_SHARE", "extent", "flatten", "has_area", "split_dots"]


DOT_CAPS = ("round", "square")
"""The stroke caps that show a subpath of no length as a dot."""
DOT_SHARE = 0.5
"""A subpath shorter than this share of its stroke's width shows as a dot (with
``DOT_CAPS``): a mark at most 1.5 times as long as it is wide."""
MAX_DEPTH = 16
"""Bisections at most of one curve (2^16 chords): a bound on a degenerate curve's cost."""


def has_area(shape: Any) -> bool:
    """Whether a shape's fill covers anything (a filled line shows nothing)."""
    box = shape.bbox()
    return box is not None and box[2] - box[0] > 0.0 and box[3] - box[1] > 0.0


def extent(shapes: list[Any]) -> float:
    """The largest side of the shapes' bounding box, in the file's units."""
    boxes = np.array([box for box in (shape.bbox() for shape in shapes) if box is not None])
    if not boxes.size:
        return 0.0
    return float(max(boxes[:, 2].max() - boxes[:, 0].min(), boxes[:, 3].max() - boxes[:, 1].min()))


def flatten(
    svgelements: Any, shape: Any, tolerance: float, *, keep_points: bool = False
) -> list[FloatArray]:
    """A shape's subpaths as polylines: lines exact, curves bisected to the tolerance.

    Args:
        svgelements: The svgelements module.
        shape: The shape.
        tolerance: Largest distance of a chord from its curve [user units].
        keep_points: Keep a subpath of no length as its one point, (1, 2) (a lone move is
            no subpath); by default it is left out.
    """
    path = svgelements.Path(shape)
    if not path.transform.is_identity():  # a skew the reader could not fold into the shape
        path = abs(path)
    lines: list[FloatArray] = []
    points: list[tuple[float, float]] = []
    for segment in path:
        if isinstance(segment, svgelements.Move):
            if len(points) > 1:
                lines.append(np.array(points))
            points = [] if segment.end is None else [(segment.end.x, segment.end.y)]
            continue
        if segment.start is None or segment.end is None:
            continue
        if not points:
            points.append((segment.start.x, segment.start.y))
        if isinstance(segment, svgelements.Line | svgelements.Close):
            points.append((segment.end.x, segment.end.y))
        else:
            points += _bisect(segment, 0.0, 1.0, tolerance, 0)[1:]
    if len(points) > 1:
        lines.append(np.array(points))
    kept = [_drop_repeats(line) for line in lines]
    return [line for line in kept if len(line) > 1 or keep_points]


def split_dots(
    subpaths: list[FloatArray], stroke_width: float, linecap: str
) -> tuple[list[FloatArray], list[FloatArray]]:
    """A stroke's subpaths that draw lines, and the centres of those that show as dots.

    Args:
        subpaths: The stroke's subpaths (``flatten`` with ``points``) [user units].
        stroke_width: The stroke's width [user units].
        linecap: Its ``stroke-linecap`` (``butt``, ``round`` or ``square``).

    Returns:
        The subpaths with two points or more that are not dots, and each dot's centre,
        (2,) [user units], in the subpaths' order.
    """
    caps = linecap.strip().lower() in DOT_CAPS and stroke_width > 0.0
    lines: list[FloatArray] = []
    dots: list[FloatArray] = []
    for line in subpaths:
        steps = np.linalg.norm(np.diff(line, axis=0), axis=1) if len(line) > 1 else np.zeros(0)
        if caps and float(steps.sum()) < DOT_SHARE * stroke_width:
            dots.append(0.5 * (line[0] + line[-1]))
        elif len(line) > 1:
            lines.append(line)
    return lines, dots


def _bisect(
    segment: Any, a: float, b: float, tolerance: float, depth: int
) -> list[tuple[float, float]]:
    """Points of a curve from t = a to t = b whose chords are within ``tolerance`` of it.

    A chord is accepted when the curve's points at a quarter, half and three quarters
    of it are within the tolerance of the chord.
    """
    start, end = segment.point(a), segment.point(b)
    chord = (end.x - start.x, end.y - start.y)
    length = math.hypot(*chord)
    worst = 0.0
    for share in (0.25, 0.5, 0.75):
        point = segment.point(a + share * (b - a))
        dx, dy = point.x - start.x, point.y - start.y
        if length > 0.0:
            worst = max(worst, abs(dx * chord[1] - dy * chord[0]) / length)
        else:
            worst = max(worst, math.hypot(dx, dy))
    if worst <= tolerance or depth >= MAX_DEPTH:
        return [(start.x, start.y), (end.x, end.y)]
    middle = 0.5 * (a + b)
    left = _bisect(segment, a, middle, tolerance, depth + 1)
    return left + _bisect(segment, middle, b, tolerance, depth + 1)[1:]


def _drop_repeats(line: FloatArray) -> FloatArray:
    """The polyline without consecutive repeated points."""
    if len(line) < 2:
        return line
    keep = np.ones(len(line), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(line, axis=0), axis=1) > 1e-12
    return line[keep]
