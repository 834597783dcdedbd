"""A drawing: ordered pen strokes in board coordinates, and how it is placed on the board.

A ``Drawing`` is the one value every source produces (an SVG file, a line of Hershey
text, a circle, polylines of your own) and the path planner consumes. Each stroke is an
(n, 2) array of board coordinates (u right, v up) [m]. Sources are read and prepared
with vpype (``pandapen.drawing.sources``); this module holds the value and the geometry on it.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray, positive_float
from pandapen.drawing.layers import Layer, Pause
from pandapen.errors import InvalidParameterError

__all__ = [
    "DEFAULT_DRAWING_WIDTH_M",
    "Drawing",
    "drawing_from_polylines",
    "fit_drawing",
    "fit_scale",
]

DEFAULT_DRAWING_WIDTH_M = 0.15
"""Width a drawing is scaled to when neither width nor height is given [m]."""

MAX_STROKE_POINTS = 1_000_000
"""Most points a drawing may hold, over all its strokes (a bound on memory)."""


def polyline_length_m(points: FloatArray) -> float:
    """The length of a polyline, (n, 2) or (n, 3) points [m] (0 for one point)."""
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


@dataclass(frozen=True)
class Drawing:
    """Pen strokes in board coordinates, in the order they are drawn.

    Attributes:
        strokes: One (n, 2) array per stroke, n >= 2, board coordinates (u, v) [m].
        source: Where the drawing came from, for reports (a file name, the text).
        notes: What the source holds that is not drawn, in words (SVG text elements,
            fills), for the user to know.
        layers: Its layers (one pen each), drawn in this order; none for one pen.
        layer_of: Each stroke's layer, an index into ``layers`` that never decreases
            (empty when there are no layers).
        pauses: Where the drawing stops for the user, pen up (``drawing.pauses``).
    """

    strokes: tuple[FloatArray, ...]
    source: str = "polylines"
    notes: tuple[str, ...] = ()
    layers: tuple[Layer, ...] = ()
    layer_of: tuple[int, ...] = ()
    pauses: tuple[Pause, ...] = ()

    def __post_init__(self) -> None:
        if not self.strokes:
            raise InvalidParameterError("drawing", self.source, "at least one stroke to draw")
        if self.layers or self.layer_of:
            steps = np.diff(np.asarray((0, *self.layer_of)))
            if (
                len(self.layer_of) != len(self.strokes)
                or (steps < 0).any()
                or max(self.layer_of) >= len(self.layers)
            ):
                raise InvalidParameterError(
                    "drawing layers", self.source, "one layer per stroke, in the layers' order"
                )
        for pause in self.pauses:
            if not 0 < pause.before_stroke < len(self.strokes):
                raise InvalidParameterError(
                    "pause", pause.before_stroke, f"a stroke 1 to {len(self.strokes) - 1}"
                )
        total = sum(len(s) for s in self.strokes)
        if total > MAX_STROKE_POINTS:
            raise InvalidParameterError(
                "drawing", f"{total} points", f"at most {MAX_STROKE_POINTS} points"
            )
        for stroke in self.strokes:
            stroke.setflags(write=False)

    def bounds(self) -> tuple[float, float, float, float]:
        """The content's bounding box ``(u_min, v_min, u_max, v_max)`` [m]."""
        points = np.concatenate(self.strokes)
        low, high = points.min(axis=0), points.max(axis=0)
        return float(low[0]), float(low[1]), float(high[0]), float(high[1])

    @property
    def size_m(self) -> tuple[float, float]:
        """Width and height of the content's bounding box [m]."""
        u0, v0, u1, v1 = self.bounds()
        return u1 - u0, v1 - v0

    def ink_length_m(self) -> float:
        """Total length of the strokes [m]."""
        return float(sum(polyline_length_m(s) for s in self.strokes))

    def travel_length_m(self) -> float:
        """Total in-plane distance from each stroke's end to the next stroke's start [m]."""
        gaps = [
            float(np.linalg.norm(b[0] - a[-1]))
            for a, b in zip(self.strokes[:-1], self.strokes[1:], strict=True)
        ]
        return float(sum(gaps))

    def transformed(self, scale: float, rotate_rad: float, offset_m: FloatArray) -> Drawing:
        """Scale about the origin, rotate counter-clockwise, then translate."""
        cos, sin = math.cos(rotate_rad), math.sin(rotate_rad)
        matrix = scale * np.array([[cos, -sin], [sin, cos]])
        return Drawing(
            tuple(s @ matrix.T + offset_m for s in self.strokes), self.source, self.notes,
            self.layers, self.layer_of, self.pauses,
        )  # fmt: skip

    def __repr__(self) -> str:
        width, height = self.size_m
        return (
            f"Drawing({self.source!r}: {len(self.strokes)} strokes, "
            f"{width * 1e3:.1f} x {height * 1e3:.1f} mm, ink {self.ink_length_m():.3f} m)"
        )


def drawing_from_polylines(
    polylines: Iterable[Sequence[Sequence[float]] | FloatArray],
    source: str = "polylines",
    *,
    layers: Sequence[Layer] = (),
    layer_of: Sequence[int] = (),
) -> Drawing:
    """A drawing from polylines in board coordinates, kept as given (no placement).

    Args:
        polylines: Each an (n, 2) sequence of (u, v) [m], n >= 2; consecutive repeated
            points are dropped.
        source: A name for reports.
        layers: The drawing's layers, in drawing order (none for one pen).
        layer_of: Each polyline's layer, an index into ``layers``, never decreasing.

    Raises:
        InvalidParameterError: If a polyline is not (n, 2) finite numbers, or none has
            any length.
    """
    strokes, kept = [], []
    for index, line in enumerate(polylines):
        points = np.asarray(line, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 2:
            raise InvalidParameterError(
                f"polyline {index}", np.shape(points), "an (n, 2) array of board coordinates"
            )
        if not np.isfinite(points).all():
            raise InvalidParameterError(f"polyline {index}", "non-finite", "finite coordinates")
        if len(points) > 1:
            keep = np.ones(len(points), dtype=bool)
            keep[1:] = np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-12
            points = points[keep]
        if len(points) >= 2:
            strokes.append(points)
            kept.append(index)
    if not strokes:
        raise InvalidParameterError(source, "nothing to draw", "at least one stroke with length")
    if not layers:
        return Drawing(tuple(strokes), source)
    if len(layer_of) <= max(kept):
        raise InvalidParameterError("layer_of", len(layer_of), "one layer per polyline")
    used = sorted({layer_of[k] for k in kept})
    renumber = {old: new for new, old in enumerate(used)}
    return Drawing(
        tuple(strokes), source, layers=tuple(layers[k] for k in used),
        layer_of=tuple(renumber[layer_of[k]] for k in kept),
    )  # fmt: skip


def fit_scale(drawing: Drawing, width_m: float | None, height_m: float | None) -> float:
    """The uniform scale that fits the content's bounding box to a width and/or height.

    Inside both when both are given; ``DEFAULT_DRAWING_WIDTH_M`` wide (or high, for a
    vertical line) when neither is.

    Raises:
        InvalidParameterError: If a size is not positive, or the drawing has no extent to
            scale (a single point).
    """
    width, height = drawing.size_m
    scales = []
    if width_m is not None:
        target = positive_float("width", width_m)
        if width > 0.0:
            scales.append(target / width)
    if height_m is not None:
        target = positive_float("height", height_m)
        if height > 0.0:
            scales.append(target / height)
    if width_m is None and height_m is None:
        extent = width if width > 0.0 else height
        scales.append(DEFAULT_DRAWING_WIDTH_M / extent if extent > 0.0 else math.nan)
    scale = min(scales) if scales else math.nan
    if not (math.isfinite(scale) and scale > 0.0):
        raise InvalidParameterError(
            "drawing", drawing.source, "content with a width or height to scale"
        )
    return scale


SIZE_SLACK = 0.005
"""A size within this share of the asked one is the one that binds."""


def fit_drawing(
    drawing: Drawing,
    *,
    width_m: float | None = None,
    height_m: float | None = None,
    rotate_deg: float = 0.0,
) -> Drawing:
    """Rotate the drawing, then centre its content on the board origin and scale it.

    The content is rotated counter-clockwise by ``rotate_deg`` in the board plane, then
    its bounding box (not an SVG's page) is centred on the origin and scaled uniformly by
    ``fit_scale`` to ``width_m`` and/or ``height_m``: the sizes are those of the drawing
    as it lies on the board.

    Args:
        drawing: The drawing, in any units consistent in u and v.
        width_m: Width to fit [m].
        height_m: Height to fit [m].
        rotate_deg: Rotation in the board plane, counter-clockwise seen from the robot [deg].

    Returns:
        The placed drawing [m].

    Raises:
        InvalidParameterError: If a size is not positive, the rotation not finite, or the
            drawing has no extent to scale.
    """
    if not math.isfinite(rotate_deg):
        raise InvalidParameterError("rotate", rotate_deg, "a finite angle [deg]")
    turned = drawing.transformed(1.0, math.radians(rotate_deg), np.zeros(2))
    u0, v0, u1, v1 = turned.bounds()
    centred = turned.transformed(1.0, 0.0, -np.array([0.5 * (u0 + u1), 0.5 * (v0 + v1)]))
    placed = centred.transformed(fit_scale(centred, width_m, height_m), 0.0, np.zeros(2))
    if width_m is None or height_m is None:
        return placed
    # Both sizes: the drawing fits inside both, and the one that binds is said.
    width, height = placed.size_m
    if width < (1.0 - SIZE_SLACK) * width_m:
        note = f"the height binds: {width * 1e3:.1f} x {height * 1e3:.1f} mm, narrower than"
    elif height < (1.0 - SIZE_SLACK) * height_m:
        note = f"the width binds: {width * 1e3:.1f} x {height * 1e3:.1f} mm, lower than"
    else:
        return placed
    sizes = f"--width {width_m:g} and --height {height_m:g}"
    return dataclasses.replace(
        placed,
        notes=(*placed.notes, f"{sizes}: the drawing fits inside both, keeping its shape; "
               f"{note} asked"),
    )  # fmt: skip
