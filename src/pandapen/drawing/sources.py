"""Drawings from Hershey text and a circle, and the defaults every source shares.

vpype lays out single-stroke Hershey text, merges strokes whose ends touch and finds a
stroke order with short pen-up travel (an SVG file's drawing: ``svg_source``). vpype's
text has its y axis pointing down, the board's v axis points up: y is flipped, so nothing
comes out mirrored.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pandapen._validation import FloatArray, positive_float
from pandapen.drawing.drawing import Drawing, drawing_from_polylines, fit_drawing
from pandapen.drawing.order import order_strokes, vpype_package
from pandapen.errors import InvalidParameterError

__all__ = [
    "DEFAULT_FONT",
    "DEFAULT_PEN_WIDTH_M",
    "DEFAULT_TOLERANCE_M",
    "circle_drawing",
    "font_names",
    "missing_characters",
    "text_drawing",
]

DEFAULT_FONT = "futural"
DEFAULT_TOLERANCE_M = 2.5e-5
"""Largest distance of a flattened curve from the true one, on the board [m]: half the
corner tolerance, the other half being the pen path's (``path.segments``)."""
CIRCLE_STEP_M = 5e-4
"""Largest segment of ``circle_drawing``'s polygon [m] (0.3 um from a 0.1 m circle)."""
MAX_TEXT_LENGTH = 10_000
DEFAULT_PEN_WIDTH_M = 5e-4
"""The width of a whiteboard marker's fine line on the board [m]: hatching's spacing."""


def font_names() -> tuple[str, ...]:
    """The Hershey fonts vpype ships (``futural`` is the default)."""
    return tuple(vpype_package().FONT_NAMES)


def _flipped(lines: Any) -> list[FloatArray]:
    """Vpype's complex polylines (y down) as (n, 2) arrays with v up."""
    return [np.column_stack([line.real, -line.imag]) for line in lines if len(line) > 1]


def missing_characters(text: str, font: str = DEFAULT_FONT) -> tuple[str, ...]:
    """The characters of ``text`` that ``font`` has no glyph for (vpype drops them).

    Raises:
        MissingDependencyError: If vpype is not installed.
    """
    vpype = vpype_package()
    missing = []
    for character in dict.fromkeys(text):
        if character.isspace() and character in " \n\r":
            continue
        if not len(vpype.text_line(character, font, 1.0)) and character not in missing:
            missing.append(character)
    return tuple(missing)


def text_drawing(
    text: str,
    *,
    font: str = DEFAULT_FONT,
    width_m: float | None = None,
    height_m: float | None = None,
    rotate_deg: float = 0.0,
    min_length_m: float = DEFAULT_PEN_WIDTH_M,
) -> Drawing:
    """A line of single-stroke Hershey text, placed on the board and ordered.

    Args:
        text: The text (one line; newlines start new lines).
        font: One of ``font_names()``.
        width_m: Width of the text's bounding box [m].
        height_m: Height of the text's bounding box [m] (ascenders to descenders).
        rotate_deg: Rotation on the board, counter-clockwise [deg].
        min_length_m: Strokes shorter than this once merged are left out [m]
            (``order_strokes``); 0 keeps every stroke.

    Raises:
        InvalidParameterError: If the text is empty or has nothing to draw, or the font
            is unknown.
        MissingDependencyError: If vpype is not installed.
    """
    vpype = vpype_package()
    if not isinstance(text, str) or not text.strip():
        raise InvalidParameterError("text", text, "a non-empty text")
    if len(text) > MAX_TEXT_LENGTH:
        raise InvalidParameterError("text", f"{len(text)} characters", f"<= {MAX_TEXT_LENGTH}")
    if font not in vpype.FONT_NAMES:
        raise InvalidParameterError("font", font, "one of " + ", ".join(vpype.FONT_NAMES))
    missing = missing_characters(text, font)
    if missing:
        shown = " ".join(repr(c) for c in missing)
        raise InvalidParameterError(
            "text",
            f"{shown} (not in the font {font})",
            "characters the Hershey fonts have: ASCII letters, digits, punctuation and spaces",
        )
    lines: list[FloatArray] = []
    for row, line in enumerate(text.splitlines()):
        collection = vpype.text_line(line, font, 1.0)
        lines.extend(stroke + np.array([0.0, -1.5 * row]) for stroke in _flipped(collection))
    if not lines:
        raise InvalidParameterError("text", text, "text with at least one visible character")
    placed = fit_drawing(
        drawing_from_polylines(lines, repr(text)),
        width_m=width_m,
        height_m=height_m,
        rotate_deg=rotate_deg,
    )
    return order_strokes(placed, min_length_m=min_length_m)


def circle_drawing(radius_m: float, *, tolerance_m: float = CIRCLE_STEP_M) -> Drawing:
    """A circle centred on the board origin, as vpype flattens it.

    Args:
        radius_m: Radius [m].
        tolerance_m: Largest segment length [m].
    """
    vpype = vpype_package()
    radius = positive_float("radius", radius_m)
    line = vpype.circle(0.0, 0.0, radius, positive_float("tolerance", tolerance_m))
    return drawing_from_polylines([np.column_stack([line.real, line.imag])], f"circle r={radius}")
