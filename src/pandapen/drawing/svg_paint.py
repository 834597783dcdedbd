"""What an SVG's paint does on a whiteboard: whether it shows, whether it covers.

A paint shows when it has a colour, some opacity (its own, its shape's, its groups'), and
is not white (a white line on a white board is no line); it covers what is beneath it
when it is opaque enough, white too.
"""

from __future__ import annotations

from typing import Any

from pandapen.drawing.svg_geometry import has_area

__all__ = ["fill_shows", "hex_colour", "paint_colour", "paints", "shows"]


WHITE_LUMINANCE = 0.95
"""A colour this bright (relative luminance) does not show on a whiteboard."""

OPAQUE = 0.5
"""A paint at least this opaque hides what is beneath it (a fainter one lets it show)."""


def _alpha(color: Any, *opacities: Any) -> float:
    """A paint's opacity, its colour's alpha times the opacities that apply (0: no paint)."""
    if color is None or getattr(color, "value", None) is None:
        return 0.0
    alpha = float(color.alpha) / 255.0
    for opacity in opacities:
        if opacity is not None:
            try:
                alpha *= float(opacity)
            except (TypeError, ValueError):
                continue
    return alpha


def shows(color: Any, *opacities: Any) -> bool:
    """Whether a paint shows on a white board: a colour, not white, not transparent."""
    if _alpha(color, *opacities) <= 0.0:
        return False
    red, green, blue = (float(c) / 255.0 for c in (color.red, color.green, color.blue))
    luminance = 0.2126 * red + 0.7152 * green + 0.0722 * blue
    return luminance < WHITE_LUMINANCE


def paints(color: Any, *opacities: Any) -> bool:
    """Whether a paint covers what is beneath it: any colour, white too, not transparent."""
    return _alpha(color, *opacities) >= OPAQUE


def fill_shows(shape: Any) -> bool:
    """Whether a shape's fill shows on a white board (``shows``), over some area."""
    values = getattr(shape, "values", {})
    return shows(shape.fill, values.get("opacity"), values.get("fill-opacity")) and has_area(shape)


def paint_colour(paint: Any) -> str:
    """A paint's colour as ``#rrggbb``, or ``"none"``."""
    if paint is None or getattr(paint, "value", None) is None:
        return "none"
    return hex_colour(paint)


def hex_colour(color: Any) -> str:
    """A paint's colour as ``#rrggbb``."""
    return "#{:02x}{:02x}{:02x}".format(*(int(c) for c in (color.red, color.green, color.blue)))
