"""What an SVG's shapes cover, as a browser paints them: fill areas, stroke areas, occlusion.

A shape's fill covers the area its subpaths enclose by its fill rule (``nonzero``: where
their winding number is not zero; ``evenodd``: where it is odd), found exactly: the
subpaths' edges split the plane into faces (shapely's ``polygonize``) and each face is
in or out by the winding number at a point inside it. A stroke covers its lines widened
by half its width on each side. SVG paints in document order, so a shape hides what the
shapes before it put where it covers (its fill, and its stroke, even in the board's own
white); ``visible_parts`` walks the shapes from the last painted and keeps, of each, what
no later shape covers. A pen draws a stroke as its centre line, so strokes of one colour
never hide each other (a joint of two lines would open a gap); a stroke hides what is of
another colour beneath it, and a fill hides everything beneath it. A clip path limits
what a shape covers and shows.

Geometry stays in the file's user units (y down); shapely (the ``draw`` extra, through
vpype) does the set operations.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.hatching import outline

__all__ = ["FILL_RULES", "Painted", "Visible", "fill_area", "stroke_area", "visible_parts"]

FILL_RULES = ("nonzero", "evenodd")
"""SVG's fill rules."""


@dataclass(frozen=True)
class Painted:
    """One shape as painted, in paint order.

    Attributes:
        subpaths: Its flattened subpaths, (n, 2) each [user units].
        fill_rule: ``"nonzero"`` or ``"evenodd"``.
        stroke_ink: Whether its stroke is ink (shows on a whiteboard).
        fill_ink: Whether its fill is ink.
        stroke_covers: Whether its stroke hides what is beneath (any paint, white too).
        fill_covers: Whether its fill hides what is beneath.
        stroke_width: Its stroke's width [user units].
        clip: The area its clip path lets show (a shapely geometry), or None.
        stroke_colour: Its stroke's colour (``#rrggbb``).
        fill_colour: Its fill's colour.
        dots: Where its stroke shows dots (``svg_geometry.split_dots``), (2,) each
            [user units]; its subpaths hold the rest.
        dashes: Its stroke's lines where they are not its subpaths (a dash pattern:
            ``svg_dashes.dashed``); None: its subpaths.
    """

    subpaths: tuple[FloatArray, ...]
    fill_rule: str
    stroke_ink: bool
    fill_ink: bool
    stroke_covers: bool
    fill_covers: bool
    stroke_width: float
    clip: Any = None
    stroke_colour: str = "#000000"
    fill_colour: str = "#000000"
    dots: tuple[FloatArray, ...] = ()
    dashes: tuple[FloatArray, ...] | None = None

    @property
    def stroke_lines(self) -> tuple[FloatArray, ...]:
        """The lines its stroke paints: its dashes, or else its subpaths."""
        return self.subpaths if self.dashes is None else self.dashes


@dataclass(frozen=True)
class Visible:
    """What of one shape shows.

    Attributes:
        lines: Its stroke's visible lines, (n, 2) each (none when its stroke is no ink).
        region: Its fill's visible area (a shapely geometry; empty when it is no ink).
        edges: The visible part of its fill's own edge, (n, 2) each: its subpaths where
            nothing covers them (none when its fill is no ink or its stroke draws them).
        dots: Its stroke's dots that show (inside its clip, their centres not painted
            over), (2,) each.
    """

    lines: tuple[FloatArray, ...]
    region: Any
    edges: tuple[FloatArray, ...] = ()
    dots: tuple[FloatArray, ...] = ()


def fill_area(subpaths: Sequence[FloatArray], rule: str = "nonzero") -> Any:
    """The area the subpaths enclose by the fill rule (each subpath closed), shapely.

    Args:
        subpaths: Polylines, (n, 2) each; open ones are closed as SVG closes a fill.
        rule: ``"nonzero"`` or ``"evenodd"``.
    """
    import shapely

    rings = [_ring(p) for p in subpaths if len(p) >= 3]
    rings = [r for r in rings if abs(_signed_area(r)) > 0.0]
    if not rings:
        return shapely.Polygon()
    if len(rings) == 1:
        simple = shapely.Polygon(rings[0])
        if simple.is_valid:  # not crossing itself: both rules fill its inside
            return simple
    edges = shapely.unary_union([shapely.LineString(r) for r in rings])
    faces = list(shapely.polygonize(shapely.get_parts(edges)).geoms)
    kept = []
    for face in faces:
        point = face.representative_point()
        winding = sum(_winding(r, point.x, point.y) for r in rings)
        if (winding != 0) if rule != "evenodd" else (winding % 2 == 1):
            kept.append(face)
    return shapely.unary_union(kept) if kept else shapely.Polygon()


def stroke_area(subpaths: Sequence[FloatArray], width: float) -> Any:
    """The area a stroke of this width paints along the subpaths, shapely."""
    import shapely

    lines = [shapely.LineString(p) for p in subpaths if len(p) >= 2]
    if not lines or width <= 0.0:
        return shapely.Polygon()
    return shapely.MultiLineString(lines).buffer(0.5 * width, cap_style="flat")


def visible_parts(shapes: Sequence[Painted], *, occlusion: bool = True) -> list[Visible]:
    """What of each shape shows, in the shapes' order.

    The covers are indexed by their bounding boxes (shapely's ``STRtree``): a shape is
    tested against the later covers near it only, and a cover's stroke area is made only
    when one is, so that thousands of shapes that do not overlap cost little.

    Args:
        shapes: The shapes in paint order.
        occlusion: Hide what later shapes cover (False: every shape as if alone).
    """
    import shapely

    areas = [_area(shape) for shape in shapes]
    covers: list[tuple[int, str, str]] = []  # (shape, "fill" or "stroke", its colour)
    boxes = []
    if occlusion:
        for index, shape in enumerate(shapes):
            if shape.fill_covers and not areas[index].is_empty:
                covers.append((index, "fill", shape.fill_colour))
                boxes.append(shapely.box(*areas[index].bounds))
            if shape.stroke_covers and shape.stroke_lines and shape.stroke_width > 0.0:
                points = np.vstack(shape.stroke_lines)  # its dots cover next to nothing
                low, high = points.min(axis=0), points.max(axis=0)
                half = 0.5 * shape.stroke_width
                covers.append((index, "stroke", shape.stroke_colour))
                boxes.append(shapely.box(*(low - half), *(high + half)))
    tree = shapely.STRtree(boxes) if boxes else None
    painted: dict[int, Any] = {}

    def cover_of(k: int) -> Any:
        index, kind, _ = covers[k]
        if kind == "fill":
            return areas[index]
        if k not in painted:
            shape = shapes[index]
            band = stroke_area(shape.stroke_lines, shape.stroke_width)
            painted[k] = band if shape.clip is None else band.intersection(shape.clip)
        return painted[k]

    def hiding(index: int, near: Any, colour: str) -> Any:
        """What later shapes paint over ``near``: fills, strokes of other colours."""
        if tree is None or near.is_empty:
            return shapely.Polygon()
        found = [
            cover_of(int(k)) for k in tree.query(near)
            if covers[int(k)][0] > index
            and (covers[int(k)][1] == "fill" or covers[int(k)][2] != colour)
        ]  # fmt: skip
        return shapely.unary_union(found) if found else shapely.Polygon()

    shown: list[Visible] = []
    for index, shape in enumerate(shapes):
        area = areas[index]
        lines: tuple[FloatArray, ...] = ()
        dots: tuple[FloatArray, ...] = ()
        if shape.stroke_ink:
            ink = shapely.GeometryCollection(
                [shapely.LineString(p) for p in shape.stroke_lines if len(p) >= 2]
                + [shapely.Point(dot) for dot in shape.dots]
            )
            cover = hiding(index, ink, shape.stroke_colour)
            lines = _visible_lines(shape.stroke_lines, cover, shape.clip)
            dots = tuple(
                dot for dot in shape.dots
                if not cover.covers(shapely.Point(dot))
                and (shape.clip is None or shape.clip.covers(shapely.Point(dot)))
            )  # fmt: skip
        region: Any = shapely.Polygon()
        edges: tuple[FloatArray, ...] = ()
        if shape.fill_ink:
            cover = hiding(index, area, shape.fill_colour)
            whole = shape.clip is None and (cover.is_empty or not area.intersects(cover))
            region = area if whole else area.difference(cover)
            if shape.clip is not None:  # the clip's edge shows too: the region's outline
                edges = tuple(outline(region))
            elif not shape.stroke_ink:  # a stroke that is ink draws the edge already
                edges = _visible_lines(shape.subpaths, cover, None)
        shown.append(Visible(lines, region, edges, dots))
    return shown


def _area(shape: Painted) -> Any:
    """The area a shape's fill covers, clipped."""
    area = fill_area(shape.subpaths, shape.fill_rule)
    return area if shape.clip is None else area.intersection(shape.clip)


def _visible_lines(subpaths: Sequence[FloatArray], cover: Any, clip: Any) -> tuple[FloatArray, ...]:
    """The parts of the subpaths inside ``clip`` (None: everywhere) and outside ``cover``."""
    import shapely

    lines = [shapely.LineString(p) for p in subpaths if len(p) >= 2]
    if not lines:
        return ()
    kept = shapely.MultiLineString(lines)
    if clip is None and (cover.is_empty or not kept.intersects(cover)):
        return tuple(subpaths)  # nothing hides it: the file's own lines, in its order
    if clip is not None:
        kept = kept.intersection(clip)
    if not cover.is_empty:
        kept = kept.difference(cover)
    merged = shapely.line_merge(kept) if kept.geom_type == "MultiLineString" else kept
    return tuple(
        np.asarray(part.coords, dtype=np.float64)
        for part in shapely.get_parts(merged)
        if part.geom_type == "LineString" and len(part.coords) >= 2 and part.length > 0.0
    )


def _ring(points: FloatArray) -> FloatArray:
    """The polyline closed: its first point repeated exactly at its end."""
    if np.allclose(points[0], points[-1], rtol=0.0, atol=1e-9 * (1.0 + np.abs(points).max())):
        points = points[:-1]
    return np.vstack([points, points[:1]])


def _signed_area(ring: FloatArray) -> float:
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * float(np.dot(x[:-1], y[1:]) - np.dot(x[1:], y[:-1]))


def _winding(ring: FloatArray, x: float, y: float) -> int:
    """The winding number of a closed ring about (x, y)."""
    a, b = ring[:-1], ring[1:]
    upward = (a[:, 1] <= y) & (b[:, 1] > y)
    downward = (a[:, 1] > y) & (b[:, 1] <= y)
    side = (b[:, 0] - a[:, 0]) * (y - a[:, 1]) - (x - a[:, 0]) * (b[:, 1] - a[:, 1])
    return int(np.count_nonzero(upward & (side > 0)) - np.count_nonzero(downward & (side < 0)))
