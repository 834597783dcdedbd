"""An SVG file as a drawing: its visible ink read, placed on the board, cleaned and ordered.

The ink is what a browser shows (``svg.read_svg_ink``), read twice from the file parsed
once: first for its extent, which sets the scale to the board, then with curves flattened
to a tolerance on the board, fills hatched at the pen's width, dots drawn as the pen's own
and dashes as a browser lays them. SVG's y axis points down, the board's v axis up: y is
flipped, so nothing comes out mirrored.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from pandapen._validation import FloatArray, finite_float, positive_float
from pandapen.drawing.drawing import Drawing, drawing_from_polylines, fit_drawing, fit_scale
from pandapen.drawing.order import order_strokes
from pandapen.drawing.sources import DEFAULT_PEN_WIDTH_M, DEFAULT_TOLERANCE_M
from pandapen.errors import InvalidParameterError

__all__ = ["PX_M", "SIZES", "svg_drawing"]


def svg_drawing(
    path: Path | str,
    *,
    width_m: float | None = None,
    height_m: float | None = None,
    rotate_deg: float = 0.0,
    tolerance_m: float = DEFAULT_TOLERANCE_M,
    fills: str = "hatch",
    by_layer: bool = False,
    size: str = "fit",
    pen_width_m: float = DEFAULT_PEN_WIDTH_M,
    hatch_spacing_m: float | None = None,
    hatch_angle_deg: float = 45.0,
    crosshatch: bool = False,
    occlusion: bool = True,
    min_length_m: float | None = None,
    dashes: bool = True,
    text: str = "hershey",
) -> Drawing:
    """Read an SVG file's visible ink, place it on the board and order it.

    What a browser shows is drawn (``svg.read_svg_ink``: visible strokes, and visible
    fills hatched or outlined as ``fills`` says), fitted and centred on that ink
    alone. The file is read twice: once to find the ink's extent, so that the scale to
    the board is known, then with curves flattened to ``tolerance_m`` on the board;
    straight segments stay exact.

    Args:
        path: The SVG file.
        width_m: Width of the content on the board [m] (see ``fit_drawing``).
        height_m: Height of the content on the board [m].
        rotate_deg: Rotation on the board, counter-clockwise [deg].
        tolerance_m: Curve flattening tolerance on the board [m].
        fills: ``"hatch"`` (each visible fill hatched at ``hatch_spacing_m`` and
            outlined), ``"outline"`` (outlined alone) or ``"none"``.
        by_layer: Draw the file's layers (vpype's: ``drawing.layers``) one after the
            other, each ordered on its own, and keep them in the drawing (for a pen
            change between them); by default all the ink is ordered as one.
        size: ``"fit"``: the ink's bounding box fitted to ``width_m``/``height_m`` and
            centred on the origin; ``"document"``: the file's own physical size (its
            ``width`` and ``height`` in mm, cm, in, pt or px at 96 per inch), its page
            centred on the origin, as a pen plotter draws it.
        pen_width_m: The width of the pen's line on the board [m].
        hatch_spacing_m: Distance between hatch lines on the board [m]; the pen's
            width by default.
        hatch_angle_deg: The hatch lines' direction on the board, from its u axis
            counter-clockwise [deg].
        crosshatch: Hatch each fill twice, at right angles.
        occlusion: Leave out what a later shape paints over, as a browser shows it
            (False: every shape's ink as if alone).
        min_length_m: Strokes shorter than this once merged are left out [m]
            (``order_strokes``); the pen's width by default, 0 keeps every stroke.
        dashes: Draw a dashed stroke as its dashes, as a browser shows it (each a stroke
            of its own); False: as one solid line.
        text: ``"hershey"``: each text element drawn in a single-stroke font where a
            browser puts it (``svg_text``); ``"none"``: left out, and said.

    Returns:
        The drawing, centred on the board origin, strokes merged and ordered; its notes
        say what the file holds that is not drawn.

    Raises:
        InvalidParameterError: If the file is missing, unreadable, not an SVG, or has
            nothing visible to draw.
        MissingDependencyError: If vpype or svgelements is not installed.
    """
    from pandapen.drawing.svg import FILLS, Hatch, read_svg_ink
    from pandapen.drawing.svg_document import parse_svg

    tolerance = positive_float("tolerance", tolerance_m)
    if size not in SIZES:
        raise InvalidParameterError("size", size, " or ".join(SIZES))
    if fills not in FILLS:  # before the file is parsed, not after
        raise InvalidParameterError("fills", fills, " or ".join(FILLS))
    from pandapen.drawing.svg_text import TEXTS

    if text not in TEXTS:
        raise InvalidParameterError("text", text, " or ".join(TEXTS))
    from pandapen.drawing.hatching import check_line_width

    pen = check_line_width("pen_width", positive_float("pen_width", pen_width_m))
    spacing = pen if hatch_spacing_m is None else check_line_width(
        "hatch_spacing", positive_float("hatch_spacing", hatch_spacing_m)
    )  # fmt: skip
    angle = finite_float("hatch_angle", hatch_angle_deg)
    source = Path(path)
    parsed = parse_svg(source)  # once: its extent's read and its ink's read share it
    first = read_svg_ink(parsed, fills=fills, occlusion=occlusion, dashes=dashes, text=text)
    raw = drawing_from_polylines(_down_to_up(first.polylines), source.name)
    turned = raw.transformed(1.0, math.radians(finite_float("rotate", rotate_deg)), np.zeros(2))
    if size == "document":
        scale = _document_scale(source, first.page_px, width_m, height_m)
    else:
        scale = fit_scale(turned, width_m, height_m)
    # The file's y axis points down: an angle counter-clockwise on the board is clockwise
    # in the file; the drawing's own rotation turns the hatching with it.
    hatch = Hatch(spacing / scale, -(angle - rotate_deg), crosshatch)
    ink = read_svg_ink(
        parsed, tolerance_per_unit=tolerance / scale, fills=fills, hatch=hatch,
        occlusion=occlusion, dot_length=pen / scale, dashes=dashes, text=text,
    )  # fmt: skip
    notes = ink.notes
    if ink.dashed:
        notes += (
            f"{ink.dashed} dashed stroke{'s' if ink.dashed > 1 else ''} drawn as dashes, each "
            "a stroke of its own (--solid-dashes draws them as solid lines)",
        )
    if ink.dots:
        notes += (
            f"{ink.dots} dot{'s' if ink.dots > 1 else ''} (a round- or square-capped line of "
            f"next to no length) drawn as the pen's own: a mark {pen * 1e3:g} mm long",
        )
    if ink.hatched:
        notes += (
            f"{ink.hatched} filled shape{'s' if ink.hatched > 1 else ''} hatched every "
            f"{spacing * 1e3:.2f} mm at {angle:g} deg{' and crossed' if crosshatch else ''}: "
            f"{ink.hatch_length * scale:.2f} m of ink added",
        )
    if by_layer:
        index = {layer.number: k for k, layer in enumerate(ink.layers)}
        order = sorted(range(len(ink.polylines)), key=lambda k: index[ink.layer_of[k]])
        lines = _down_to_up(tuple(ink.polylines[k] for k in order))
        layer_of = [index[ink.layer_of[k]] for k in order]
        read = drawing_from_polylines(lines, source.name, layers=ink.layers, layer_of=layer_of)
    else:
        read = drawing_from_polylines(_down_to_up(ink.polylines), source.name)
        if len(ink.layers) > 1:
            notes += (
                f"the file has {len(ink.layers)} layers, drawn as one (--pause-between-layers "
                "draws them one after the other, with a pause to change the pen)",
            )
    if size == "document" and first.page_px is not None:
        # The page's centre on the origin, at the file's own scale, turned about it.
        centre = np.array([0.5 * first.page_px[0], -0.5 * first.page_px[1]])
        placed = read.transformed(1.0, 0.0, -centre).transformed(
            scale, math.radians(rotate_deg), np.zeros(2)
        )
        width, height = (PX_M * v * 1e3 for v in first.page_px)
        notes += (f"drawn at the file's own size (--size document): a {width:.1f} x "
                  f"{height:.1f} mm page centred on the board origin",)  # fmt: skip
    else:
        placed = fit_drawing(read, width_m=width_m, height_m=height_m, rotate_deg=rotate_deg)
        notes += placed.notes + _document_note(first.page_px, raw, placed)
    shortest = pen if min_length_m is None else min_length_m
    ordered = order_strokes(placed, min_length_m=shortest)
    return dataclasses.replace(ordered, notes=notes + ordered.notes[len(placed.notes) :])


SIZES = ("fit", "document")
"""How an SVG's size on the board is chosen (``svg_drawing``'s ``size``)."""
PX_M = 0.0254 / 96.0
"""One CSS px [m]: an SVG's user unit at its physical size."""
SIZE_NOTE_SHARE = 0.01
"""A drawing fitted this much larger or smaller than its file's own size is said so."""


def _document_scale(
    source: Path, page_px: tuple[float, float] | None, width_m: float | None,
    height_m: float | None,
) -> float:  # fmt: skip
    """The scale of ``--size document``: a px is 1/96 in, when the file gives its size.

    Raises:
        InvalidParameterError: If a width or height is given too, or the file has no
            physical size.
    """
    if width_m is not None or height_m is not None:
        raise InvalidParameterError(
            "--size document", "with --width or --height", "the file's size or a given one"
        )
    if page_px is None:
        raise InvalidParameterError(
            "--size document", source.name,
            "an SVG whose width and height give its size (in mm, cm, in, pt or px); this "
            "one does not: give --width or --height",
        )  # fmt: skip
    return PX_M


def _document_note(
    page_px: tuple[float, float] | None, raw: Drawing, placed: Drawing
) -> tuple[str, ...]:
    """Say which size is drawn where the file has one of its own and the fit differs."""
    if page_px is None:
        return ()
    own = PX_M * max(raw.size_m)
    drawn = max(placed.size_m)
    if own <= 0.0 or abs(drawn / own - 1.0) <= SIZE_NOTE_SHARE:
        return ()
    width, height = (PX_M * v * 1e3 for v in page_px)
    return (
        f"the file's own size is a {width:.1f} x {height:.1f} mm page; its ink is fitted "
        f"{drawn / own:.2f} times that size (--size document draws it at the file's size)",
    )


def _down_to_up(lines: tuple[FloatArray, ...]) -> list[FloatArray]:
    """SVG's polylines (y down) with v up."""
    return [np.column_stack([line[:, 0], -line[:, 1]]) for line in lines]
