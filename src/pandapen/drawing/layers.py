"""A drawing's layers (one pen each) and the pauses between them, as values.

An SVG's layers follow vpype's reading (``vpype.read_multilayer_svg``): every top-level
group is a layer, and the shapes outside any group are layer 1; a group's layer number is
the first run of digits in its ``inkscape:label``, else in its ``id``, else its place
among the top-level groups (0 counts as 1); groups with the same number are one layer.
Layers are drawn in the order of their numbers. A layer's colours are those of its ink,
the most ink first.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["PAUSE_REASONS", "Layer", "Pause", "colour_name", "layer_number"]

PAUSE_REASONS = ("pen change", "refill")
"""Why a drawing pauses: a new layer's pen, or a refill after so much ink."""

_DIGITS = re.compile(r"\d+")
_NAMED = {
    "black": (0, 0, 0), "grey": (128, 128, 128), "white": (255, 255, 255),
    "red": (220, 0, 0), "dark red": (128, 0, 0), "orange": (255, 140, 0),
    "yellow": (255, 215, 0), "green": (0, 160, 0), "dark green": (0, 90, 0),
    "cyan": (0, 200, 220), "blue": (0, 0, 230), "navy": (0, 0, 128),
    "purple": (128, 0, 160), "magenta": (230, 0, 230), "pink": (255, 130, 180),
    "brown": (140, 80, 20),
}  # fmt: skip
"""Names a pen's colour is called by, at their typical RGB values."""
_NAME_DISTANCE = 80.0
"""A colour further than this (RGB distance) from every name is given by its hex alone."""


@dataclass(frozen=True)
class Layer:
    """One pen's share of a drawing.

    Attributes:
        number: Its number (vpype's layer ID); layers are drawn in this order.
        name: Its name in the file (``inkscape:label``, else ``id``), or None.
        colours: The colours of its ink as ``#rrggbb``, the most ink first.
    """

    number: int
    name: str | None = None
    colours: tuple[str, ...] = ()

    def describe(self) -> str:
        """The layer in words, for a prompt: ``layer 2 "Fill" (blue, #0000ff)``."""
        named = f' "{self.name}"' if self.name else ""
        if not self.colours:
            return f"layer {self.number}{named}"
        first = self.colours[0]
        colour = f"{colour_name(first)}, {first}" if colour_name(first) else first
        more = len(self.colours) - 1
        if more:
            colour += f", and {more} other colour{'s' if more > 1 else ''}"
        return f"layer {self.number}{named} ({colour})"


@dataclass(frozen=True)
class Pause:
    """A stop before a stroke, the pen up above the board, until the user goes on.

    Attributes:
        before_stroke: The stroke the drawing goes on with.
        reason: ``"pen change"`` (a new layer) or ``"refill"`` (``PAUSE_REASONS``).
        layer: The layer the drawing goes on with.
        ink_before_m: Ink drawn since the last pause (or the start) [m].
    """

    before_stroke: int
    reason: str
    layer: Layer
    ink_before_m: float

    def describe(self) -> str:
        """The pause in words: what to do, and with which layer it goes on."""
        if self.reason == "pen change":
            return f"pen change: the drawing goes on with {self.layer.describe()}"
        return f"refill: {self.ink_before_m * 1e3:.0f} mm of ink drawn since the last pause"


def layer_number(label: str | None, element_id: str | None, place: int) -> int:
    """A top-level group's layer number, as vpype reads it.

    Args:
        label: Its ``inkscape:label``.
        element_id: Its ``id``.
        place: Its place among the top-level groups, from 1.
    """
    for text in (label, element_id):
        found = _DIGITS.search(text or "")
        if found is not None:
            return max(int(found.group()), 1)
    return place


def colour_name(hex_colour: str) -> str | None:
    """The everyday name of a ``#rrggbb`` colour, or None when none is near."""
    try:
        rgb = tuple(int(hex_colour[k : k + 2], 16) for k in (1, 3, 5))
    except (ValueError, IndexError):
        return None
    name, distance = min(
        ((name, sum((a - b) ** 2 for a, b in zip(rgb, ref, strict=True)) ** 0.5)
         for name, ref in _NAMED.items()),
        key=lambda item: item[1],
    )  # fmt: skip
    return name if distance <= _NAME_DISTANCE else None
