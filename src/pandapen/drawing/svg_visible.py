"""What of an SVG's shapes shows: each flattened, dashed, its dots found, its clip applied.

A shape is handed to ``regions.visible_parts`` as painted: its subpaths, its stroke's
dashes (``svg_dashes``) and dots (``svg_geometry.split_dots``), its fill rule, what of it is
ink and what covers, its width, its colours and the area its ``clip-path`` lets show.
"""

from __future__ import annotations

from typing import Any

from pandapen.drawing.regions import FILL_RULES, Painted, Visible, fill_area, visible_parts
from pandapen.drawing.svg_dashes import dash_pattern, dashed
from pandapen.drawing.svg_geometry import flatten, split_dots
from pandapen.drawing.svg_paint import paint_colour

__all__ = ["visible_ink"]


def visible_ink(
    svgelements: Any,
    document: Any,
    order: list[tuple[Any, bool, bool]],
    tolerance: float,
    by_stroke: set[int],
    fill_ink: set[int],
    occlusion: bool,
    dashes: bool = True,
) -> list[Visible]:
    """What of each shape in ``order`` shows (``regions.visible_parts``).

    Args:
        svgelements: The svgelements module.
        document: The parsed document (clip paths are found in it by id).
        order: The shapes in paint order, each with whether its stroke and its fill
            cover what is beneath.
        tolerance: Largest distance of a chord from its curve [user units].
        by_stroke: The ``id()`` of the shapes whose stroke is ink.
        fill_ink: The ``id()`` of the shapes whose fill is ink.
        occlusion: Hide what later shapes paint over.
        dashes: Cut a dashed stroke into its dashes (False: draw it solid).
    """
    clips: dict[str, Any] = {}
    painted = []
    for shape, covers_stroke, covers_fill in order:
        values = getattr(shape, "values", {})
        rule = str(values.get("fill-rule", "nonzero")).strip().lower()
        width = float(getattr(shape, "stroke_width", 0.0) or 0.0)
        whole = flatten(svgelements, shape, tolerance, keep_points=True)
        stroked = id(shape) in by_stroke
        dashing = dashes and (stroked or covers_stroke)
        pattern = dash_pattern(svgelements, shape) if dashing else None
        lines = dashed(whole, *pattern) if pattern else whole
        cap = str(values.get("stroke-linecap", "butt")) if stroked else "butt"
        stroke_lines, dots = split_dots(lines, width, cap)
        subpaths = stroke_lines if pattern is None else [x for x in whole if len(x) > 1]
        painted.append(
            Painted(
                tuple(subpaths),
                rule if rule in FILL_RULES else "nonzero",
                id(shape) in by_stroke, id(shape) in fill_ink, covers_stroke, covers_fill,
                width, _clip(svgelements, document, values.get("clip-path"), tolerance, clips),
                paint_colour(shape.stroke), paint_colour(shape.fill), tuple(dots),
                None if pattern is None else tuple(stroke_lines),
            )
        )  # fmt: skip
    return visible_parts(painted, occlusion=occlusion)


def _clip(
    svgelements: Any, document: Any, reference: Any, tolerance: float, known: dict[str, Any]
) -> Any:
    """The area a ``clip-path: url(#id)`` lets show, or None (none, or not found).

    The clip path's shapes are taken in the document's coordinates, as the reader gives
    them (a clip path used under a transform of its own is not moved with it).
    """
    import re

    found = re.fullmatch(r"\s*url\(\s*['\"]?#([^'\")]+)['\"]?\s*\)\s*", str(reference or ""))
    if found is None:
        return None
    name = found.group(1)
    if name not in known:
        import shapely

        element = document.get_element_by_id(name)
        shapes = [] if element is None else _shapes_in(svgelements, element)
        areas = [
            fill_area(flatten(svgelements, e, tolerance),
                      str(getattr(e, "values", {}).get("clip-rule", "nonzero")))
            for e in shapes
        ]  # fmt: skip
        known[name] = shapely.unary_union(areas) if areas else None
    return known[name]


def _shapes_in(svgelements: Any, element: Any) -> list[Any]:
    """The shapes an element holds (a clip path's, its groups' too)."""
    if isinstance(element, svgelements.Shape):
        return [element]
    found: list[Any] = []
    if isinstance(element, list):
        for child in element:
            found += _shapes_in(svgelements, child)
    return found
