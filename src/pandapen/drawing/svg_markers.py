"""A stroke's markers (``marker-start``, ``marker-end``: arrowheads) as shapes of their own.

A browser draws a ``<marker>``'s content at the path's first vertex and at its last: its
``refX``, ``refY`` (in its ``viewBox``) on the vertex, turned along the path there
(``orient``: ``auto``, ``auto-start-reverse`` or an angle), its ``viewBox`` fitted into
``markerWidth`` x ``markerHeight`` (3 x 3 by default) in units of the stroke's width
(``markerUnits``: ``strokeWidth``, or ``userSpaceOnUse``). The SVG reader leaves markers
out, so each is built here as the shapes a browser would paint, right after the path,
its ``context-stroke`` and ``context-fill`` the path's colours. Markers on the inner
vertices (``marker-mid``) are left out: diagrams put arrowheads on the ends.
"""

from __future__ import annotations

import math
import re
from typing import Any

from pandapen.drawing.svg_paint import paint_colour

__all__ = ["marker_nodes", "marker_shapes"]

SVG_NS = "{http://www.w3.org/2000/svg}"
_STEP = 1e-3
"""Where along a curve its direction at an end is read (a share of the segment)."""


def marker_nodes(root: Any) -> dict[str, Any]:
    """The document's ``<marker>`` elements by id (none without an XML root)."""
    if root is None:
        return {}
    return {n.get("id"): n for n in root.iter(SVG_NS + "marker") if n.get("id")}


def marker_shapes(svgelements: Any, markers: dict[str, Any], shape: Any) -> list[Any]:
    """The shapes of a stroked shape's start and end markers, in the document's units.

    Args:
        svgelements: The svgelements module.
        markers: The document's markers (``marker_nodes``).
        shape: The shape, as the reader gives it.
    """
    if not markers:
        return []
    values = getattr(shape, "values", {})
    ends = _ends(svgelements, shape)
    if ends is None:
        return []
    found: list[Any] = []
    for which, (vertex, direction) in zip(("start", "end"), ends, strict=True):
        reference = values.get(f"marker-{which}") or values.get("marker")
        name = re.fullmatch(r"\s*url\(\s*['\"]?#([^'\")]+)['\"]?\s*\)\s*", str(reference or ""))
        node = None if name is None else markers.get(name.group(1))
        if node is not None:
            found += _painted(svgelements, node, shape, vertex, direction, which == "start")
    return found


def _ends(svgelements: Any, shape: Any) -> tuple[tuple[Any, Any], tuple[Any, Any]] | None:
    """The path's first and last vertex, each with the path's direction there."""
    path = svgelements.Path(shape)
    if not path.transform.is_identity():
        path = abs(path)
    drawn = [s for s in path if not isinstance(s, svgelements.Move) and s.start is not None
             and s.end is not None]  # fmt: skip
    if not drawn:
        return None
    first, last = drawn[0], drawn[-1]
    start_dir = (first.point(_STEP) - first.start) if not _line(svgelements, first) else (
        first.end - first.start
    )  # fmt: skip
    end_dir = (last.end - last.point(1.0 - _STEP)) if not _line(svgelements, last) else (
        last.end - last.start
    )  # fmt: skip
    return (first.start, start_dir), (last.end, end_dir)


def _line(svgelements: Any, segment: Any) -> bool:
    return isinstance(segment, svgelements.Line | svgelements.Close)


def _painted(
    svgelements: Any, node: Any, shape: Any, vertex: Any, direction: Any, at_start: bool
) -> list[Any]:
    """One marker's content placed at a vertex, parsed as the shapes a browser paints."""
    import io
    from xml.etree import ElementTree

    orient = str(node.get("orient", "0")).strip()
    angle = math.degrees(math.atan2(float(direction.y), float(direction.x)))
    if orient == "auto-start-reverse":
        angle += 180.0 if at_start else 0.0
    elif orient != "auto":
        angle = _number(orient.removesuffix("deg"), 0.0)
    width = float(getattr(shape, "stroke_width", 1.0) or 1.0)
    if node.get("markerUnits") == "userSpaceOnUse":
        matrix = svgelements.Matrix(str(getattr(shape, "values", {}).get("transform", "") or ""))
        width = math.sqrt(abs(float(matrix.determinant))) or 1.0
    box_w, box_h = _number(node.get("markerWidth"), 3.0), _number(node.get("markerHeight"), 3.0)
    view = [_number(v, 0.0) for v in re.split(r"[\s,]+", str(node.get("viewBox", "")).strip()) if v]
    sx = sy = 1.0
    if len(view) == 4 and view[2] > 0.0 and view[3] > 0.0:
        sx, sy = box_w / view[2], box_h / view[3]
        if str(node.get("preserveAspectRatio", "")).split()[:1] != ["none"]:
            sx = sy = min(sx, sy)
    ref_x, ref_y = _number(node.get("refX"), 0.0), _number(node.get("refY"), 0.0)
    content = "".join(ElementTree.tostring(child, encoding="unicode") for child in node)
    content = content.replace("context-stroke", paint_colour(shape.stroke)).replace(
        "context-fill", paint_colour(shape.fill)
    )  # fmt: skip
    transform = (
        f"translate({float(vertex.x):.9g} {float(vertex.y):.9g}) rotate({angle:.9g}) "
        f"scale({width * sx:.9g} {width * sy:.9g}) translate({-ref_x:.9g} {-ref_y:.9g})"
    )
    text = (
        f'<svg xmlns="http://www.w3.org/2000/svg" xmlns:ns0="http://www.w3.org/2000/svg">'
        f'<g transform="{transform}">{content}</g></svg>'
    )
    try:
        document = svgelements.SVG.parse(io.StringIO(text))
    except Exception:  # a marker the reader cannot read is left out, as before
        return []
    return [e for e in document.elements() if isinstance(e, svgelements.Shape)]


def _number(text: Any, default: float) -> float:
    """A number attribute, or the default."""
    try:
        return float(str(text).strip())
    except (TypeError, ValueError):
        return default
