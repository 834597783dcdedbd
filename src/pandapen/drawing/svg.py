"""An SVG file's ink: what a browser shows as a line, as polylines true to the geometry.

svgelements reads the file (its CSS, ``<use>``, transforms and inherited styles; it
leaves out what ``display: none`` hides and what lives in ``<defs>``, masks and clip
paths). A shape's stroke is ink when it shows: a colour (not ``none``, not white: a
white line on a white board is no line), some opacity (its own, its stroke's, its
groups'), a width, and not ``visibility: hidden``. A visible fill is ink as ``fills``
says: ``"hatch"`` (default) fills its area with hatching and draws its outline, as a
browser shows it filled; ``"outline"`` draws its outline alone; ``"none"`` leaves it out.
Text is drawn in a single-stroke font where a browser puts it (``svg_text``); raster
``<image>`` elements are not drawn (a picture is drawn from its own file:
``picture.picture_drawing``), and counted.

Straight segments stay exact (their two ends); curves (arcs, Bezier curves) are
flattened by bisection until every chord is within the tolerance of the curve, on the
board. A dot a stroke shows (a subpath of no length with round or square caps:
``svg_geometry.split_dots``) is drawn as the pen's own dot: a mark ``dot_length`` long.
The content's extent is that of the ink alone, not the page's nor an invisible frame's.
Each polyline belongs to a layer, numbered as vpype numbers them
(``layers``: top-level groups; the shapes outside any group are layer 1).
"""

from __future__ import annotations

import collections
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.drawing import polyline_length_m
from pandapen.drawing.hatching import hatch as hatch_region
from pandapen.drawing.layers import Layer, layer_number
from pandapen.drawing.svg_dashes import dash_pattern
from pandapen.drawing.svg_document import SvgDocument, parse_svg, svgelements_package
from pandapen.drawing.svg_geometry import extent, has_area
from pandapen.drawing.svg_markers import marker_nodes, marker_shapes
from pandapen.drawing.svg_notes import IMAGE_ADVICE, ink_notes
from pandapen.drawing.svg_paint import fill_shows, hex_colour, paints, shows
from pandapen.drawing.svg_text import TEXTS, match_text_nodes, text_ink
from pandapen.drawing.svg_visible import visible_ink
from pandapen.errors import InvalidParameterError

__all__ = ["FILLS", "Hatch", "SvgInk", "read_svg_ink"]

FILLS = ("hatch", "outline", "none")
"""What a visible fill gives: ``hatch``, hatching at the pen's width and its outline;
``outline``, its outline; ``none``, nothing."""


@dataclass(frozen=True)
class Hatch:
    """How a fill is hatched, in the file's units.

    Attributes:
        spacing: Distance between hatch lines (the pen's width, on the board).
        angle_deg: Their direction from the board's u axis, counter-clockwise [deg]
            (in the file, y down, clockwise).
        cross: A second set at right angles.
    """

    spacing: float
    angle_deg: float = 45.0
    cross: bool = False


@dataclass(frozen=True)
class SvgInk:
    """The ink of an SVG file, in its own user units, y down.

    Attributes:
        polylines: One (n, 2) array per subpath, in the file's order.
        strokes: How many shapes' strokes were taken.
        outlines: How many visible fills' outlines were taken.
        notes: What the file holds that is not drawn, in words.
        layer_of: Each polyline's layer number.
        layers: The layers that have ink, by number.
        page_px: The document's physical size [px], if it says (see below).
        hatched: How many fills were hatched (see below).
        hatch_length: Their hatching's length (see below).
    """

    polylines: tuple[FloatArray, ...]
    strokes: int
    outlines: int
    notes: tuple[str, ...]
    layer_of: tuple[int, ...] = ()
    layers: tuple[Layer, ...] = ()
    page_px: tuple[float, float] | None = None
    """The document's width and height in the same units (CSS px, 96 per inch), when
    its ``width`` and ``height`` give a physical size; None otherwise."""
    hatched: int = 0
    """How many visible fills were hatched."""
    hatch_length: float = 0.0
    """The hatching's ink, in the file's units."""
    dots: int = 0
    """How many of the polylines are dots' marks."""
    dashed: int = 0
    """How many strokes were cut into their dashes."""


def read_svg_ink(
    path: Path | str | SvgDocument,
    *,
    tolerance_per_unit: float | None = None,
    fills: str = "hatch",
    hatch: Hatch | None = None,
    occlusion: bool = True,
    dot_length: float | None = None,
    dashes: bool = True,
    text: str = "hershey",
) -> SvgInk:
    """The visible ink of an SVG file as polylines in its user units.

    Args:
        path: The SVG file, or the file parsed once (``parse_svg``).
        tolerance_per_unit: Largest distance of a chord from its curve, in the file's
            units; by default a thousandth of the ink's extent.
        fills: ``"hatch"``, ``"outline"`` or ``"none"`` (``FILLS``).
        hatch: How ``"hatch"`` fills, its spacing in the file's units; None: fills are
            drawn as their outlines only (an extent's first read).
        occlusion: Leave out what a later shape paints over (``regions.visible_parts``).
        dot_length: The length of the mark a dot is drawn as, along the file's x axis,
            in its units (the pen's width, on the board); by default the tolerance.
        dashes: Draw a dashed stroke (``stroke-dasharray``) as its dashes, as a browser
            shows it (``svg_dashes``); False: as one solid line.
        text: ``"hershey"``: each ``<text>`` drawn in a single-stroke font where it shows
            (``svg_text``; drawn over the shapes, neither hiding them nor hidden);
            ``"none"``: left out and counted (``TEXTS``).

    Raises:
        InvalidParameterError: If the file is not an SVG document, ``fills`` or ``text``
            is unknown,
            or nothing in it shows.
        ReaderError: If the SVG reader (svgelements) fails on a well-formed document.
        MissingDependencyError: If svgelements (the draw extra) is not installed.
    """
    svgelements = svgelements_package()
    if fills not in FILLS:
        raise InvalidParameterError("fills", fills, " or ".join(FILLS))
    if text not in TEXTS:
        raise InvalidParameterError("text", text, " or ".join(TEXTS))
    parsed = path if isinstance(path, SvgDocument) else parse_svg(path)
    source, page, document = parsed.source, parsed.page_px, parsed.document
    stroked, filled, texts, images, hidden, painted = [], [], 0, 0, 0, 0
    labels: list[Any] = []  # the <text> elements drawn in a Hershey font
    covering: list[tuple[Any, bool, bool]] = []  # (shape, its stroke covers, its fill covers)
    markers, owner = marker_nodes(parsed.root), dict[int, Any]()
    queue = collections.deque(parsed.elements)
    while queue:
        element = queue.popleft()
        if isinstance(element, svgelements.Text):
            values = getattr(element, "values", {})
            if values.get("tag", "text") != "text":  # a tspan: read with its <text>
                continue
            opacity = values.get("opacity")
            visible = str(values.get("visibility", "visible")) not in ("hidden", "collapse")
            if not visible:
                hidden += 1
            elif text == "none":
                texts += 1
            elif shows(element.fill, opacity, values.get("fill-opacity")) or shows(
                element.stroke, opacity, values.get("stroke-opacity")
            ):
                labels.append(element)
            continue
        if isinstance(element, svgelements.Image):
            images += 1
            continue
        if not isinstance(element, svgelements.Shape):
            continue
        values = getattr(element, "values", {})
        if str(values.get("visibility", "visible")) in ("hidden", "collapse"):
            hidden += 1
            continue
        opacity = values.get("opacity")
        width = float(getattr(element, "stroke_width", 1.0) or 0.0)
        fill = shows(element.fill, opacity, values.get("fill-opacity")) and has_area(element)
        stroke = width > 0.0 and shows(element.stroke, opacity, values.get("stroke-opacity"))
        if stroke:
            stroked.append(element)
            painted += fill
            drawn = marker_shapes(svgelements, markers, element)  # painted right after it
            owner |= {id(m): element for m in drawn}
            queue.extendleft(reversed(drawn))
        elif fill:
            filled.append(element)
        else:
            hidden += 1
        stroke_alpha, fill_alpha = values.get("stroke-opacity"), values.get("fill-opacity")
        covers_stroke = width > 0.0 and paints(element.stroke, opacity, stroke_alpha)
        covers_fill = has_area(element) and paints(element.fill, opacity, fill_alpha)
        if stroke or fill or covers_stroke or covers_fill:
            covering.append((element, covers_stroke, covers_fill))
    outline = fills in ("outline", "hatch")
    hatching = fills == "hatch"
    shapes = stroked + (filled if outline else [])
    if not shapes and not labels:
        raise InvalidParameterError(
            "SVG file",
            str(source),
            "an SVG with a visible stroke or fill"
            + (f" (its {texts} text elements need converting to paths)" if texts else "")
            + (f" ({images} image{_s(images)} not drawn: {IMAGE_ADVICE})" if images else ""),
        )
    tolerance = tolerance_per_unit
    if tolerance is None:
        tolerance = 1e-3 * max(extent(shapes), 1e-12)
    inks = {id(shape) for shape in shapes}
    by_stroke = {id(shape) for shape in stroked}
    fill_ink = {id(shape) for shape in filled + stroked if outline}
    fill_ink &= {id(s) for s in filled} | {id(s) for s in stroked if fill_shows(s)}
    order = [(e, a, b) for e, a, b in covering if occlusion or id(e) in inks]
    parts = visible_ink(
        svgelements, document, order, tolerance, by_stroke, fill_ink, occlusion, dashes
    )  # fmt: skip
    dashed = sum(dash_pattern(svgelements, shape) is not None for shape in stroked) if dashes else 0
    groups = _top_level_layers(svgelements, document)
    groups |= {k: groups[id(path)] for k, path in owner.items() if id(path) in groups}
    polylines: list[FloatArray] = []
    layer_of: list[int] = []
    inked: dict[int, dict[str, float]] = {}
    hatched, hatch_length, dots = 0, 0.0, 0
    mark = np.array([0.5 * (tolerance if dot_length is None else dot_length), 0.0])
    for (shape, _, _), part in zip(order, parts, strict=True):
        if id(shape) not in inks:
            continue
        number = groups.get(id(shape), (1, None))[0]
        lines = list(part.lines) + [np.array([dot - mark, dot + mark]) for dot in part.dots]
        dots += len(part.dots)
        fill_lines: list[FloatArray] = []
        if id(shape) in fill_ink and not part.region.is_empty:
            fill_lines = list(part.edges)
            if hatching and hatch is not None:
                rows = hatch_region(
                    part.region, hatch.spacing, math.radians(hatch.angle_deg), cross=hatch.cross
                )
                hatched += 1
                hatch_length += sum(polyline_length_m(row) for row in rows)
                fill_lines += rows
        for line, colour in [(x, hex_colour(shape.stroke)) for x in lines] + [
            (x, hex_colour(shape.fill)) for x in fill_lines
        ]:
            polylines.append(line)
            layer_of.append(number)
            ink = inked.setdefault(number, {})
            ink[colour] = ink.get(colour, 0.0) + polyline_length_m(line)
    nodes = match_text_nodes(labels, parsed.root)
    missing: set[str] = set()
    for label in labels:
        lettering = text_ink(label, nodes.get(id(label)))
        missing |= set(lettering.missing)
        number, colour = groups.get(id(label), (1, None))[0], hex_colour(label.fill)
        for line in lettering.lines:
            polylines.append(line)
            layer_of.append(number)
            ink = inked.setdefault(number, {})
            ink[colour] = ink.get(colour, 0.0) + polyline_length_m(line)
    if not polylines:
        raise InvalidParameterError(
            "SVG file", str(source), "an SVG whose visible ink is not all painted over"
        )
    names = {number: name for number, name in groups.values()}
    layers = tuple(
        Layer(number, names.get(number), tuple(sorted(ink, key=lambda c: -ink[c])))
        for number, ink in sorted(inked.items())
    )
    notes = ink_notes(
        images=images, texts=texts, labels=len(labels), missing="".join(sorted(missing)),
        filled=len(filled), stroked=len(stroked), painted=painted, fills=fills,
    )  # fmt: skip
    return SvgInk(
        tuple(polylines), len(stroked), len(filled) if outline else 0, notes,
        tuple(layer_of), layers, page, hatched, hatch_length, dots, dashed,
    )  # fmt: skip


def _top_level_layers(svgelements: Any, document: Any) -> dict[int, tuple[int, str | None]]:
    """Each shape's layer number and name (by ``id()``), for the shapes in top-level groups.

    vpype's rule (``layers.layer_number``): a group's number from its label, its id or its
    place; the name its label (else its id).
    """
    found: dict[int, tuple[int, str | None]] = {}
    place = 0
    for child in document:
        if not isinstance(child, svgelements.Group):
            continue
        place += 1
        values = getattr(child, "values", {})
        label = values.get("{http://www.inkscape.org/namespaces/inkscape}label")
        element_id = values.get("id")
        number = layer_number(label, element_id, place)
        name = label or element_id
        for element in child.select():
            found[id(element)] = (number, None if name is None else str(name))
    return found


def _s(count: int) -> str:
    return "s" if count > 1 else ""
