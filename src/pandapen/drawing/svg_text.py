"""An SVG's text drawn in a single-stroke Hershey font, laid out where a browser puts it.

A pen draws a font's outline as a hollow letter; a plotter draws text in a single-stroke
(Hershey) font, one line per stroke of a letter. Each ``<text>`` element is laid out as a
browser lays it: from its ``x``, ``y`` (the baseline), its ``dx``, ``dy``, its
``tspan`` children in turn (a ``tspan`` with its own ``x`` starts a new chunk, as a
new line does), each chunk aligned by ``text-anchor``, at its ``font-size``, white space
collapsed, then moved by the element's transforms. The family picks the Hershey font
(``FAMILY_FONTS``: sans-serif ``futural``, serif ``timesr``, cursive ``scripts``; bold
the heavier cut), whose letters are about as wide as a browser's sans-serif. Characters
the font has no glyph for are drawn as the ASCII they stand for (``SUBSTITUTES``: a minus
sign as a hyphen) or left out and named.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, NamedTuple

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.order import vpype_package
from pandapen.drawing.svg_document import PHYSICAL_UNITS_PX

__all__ = ["FAMILY_FONTS", "TEXTS", "TextInk", "match_text_nodes", "text_ink"]

TEXTS = ("hershey", "none")
"""What an SVG's text gives: ``hershey``, lines in a single-stroke font; ``none``, nothing."""
FAMILY_FONTS = {"sans": "futural", "serif": "timesr", "times": "timesr", "cursive": "scripts",
                "script": "scripts"}  # fmt: skip
"""A CSS font family's Hershey font by the first word of these in its name (``sans``
before ``serif``: sans-serif is sans); any other is ``futural``."""
BOLD_FONTS = {"futural": "futuram", "timesr": "timesrb", "scripts": "scriptc"}
"""The heavier cut of a font, for ``font-weight`` bold (600 and up)."""
SUBSTITUTES = str.maketrans({
    "\u2212": "-", "\u2010": "-", "\u2011": "-", "\u2012": "-", "\u2013": "-", "\u2014": "-",
    "\u2018": "'", "\u2019": "'", "\u201a": ",", "\u201c": '"', "\u201d": '"', "\u00a0": " ",
    "\u2009": " ", "\u202f": " ", "\u2026": "...", "\u00d7": "x", "\u2032": "'", "\u2033": '"',
})  # fmt: skip
"""Characters Hershey's fonts lack, as the ASCII they are drawn with (the minus sign that
charts' tick labels use, dashes, curly quotes, thin and no-break spaces, an ellipsis)."""
SVG_NS = "{http://www.w3.org/2000/svg}"


@dataclass(frozen=True)
class TextInk:
    """One ``<text>`` element's lines and what its font lacks.

    Attributes:
        lines: Its letters' strokes, (n, 2) each, in the document's units (y down).
        missing: Characters with no glyph in their font, left out.
    """

    lines: tuple[FloatArray, ...]
    missing: tuple[str, ...]


def match_text_nodes(elements: list[Any], root: Any) -> dict[int, Any]:
    """Each svgelements ``<text>`` element's XML node (by ``id()``), its tspans read there.

    svgelements gives a text's runs apart and drops the text after a ``tspan``; the XML
    node holds the whole. The nodes are matched in document order by their attributes.
    """
    nodes = [] if root is None else [n for n in root.iter() if n.tag in (SVG_NS + "text", "text")]
    found: dict[int, Any] = {}
    start = 0
    for element in elements:
        values = getattr(element, "values", {})
        if values.get("tag") != "text":
            continue
        wanted = {k: v for k, v in values.get("attributes", {}).items() if k != "tag"}
        for k in range(start, len(nodes)):
            own = {key: v for key, v in nodes[k].attrib.items() if not key.startswith("{")}
            if own == {key: v for key, v in wanted.items() if not key.startswith("{")}:
                found[id(element)], start = nodes[k], k + 1
                break
    return found


def text_ink(element: Any, node: Any | None) -> TextInk:
    """A ``<text>`` element's letters in a Hershey font, in the document's units.

    Args:
        element: svgelements' Text for the ``<text>`` element (its computed style and
            transform).
        node: Its XML node (``match_text_nodes``), or None: its own text alone.
    """
    size = float(element.font_size or 16.0)
    font = _font(str(element.font_family or ""), element.font_weight)
    x, y = float(element.x or 0.0), float(element.y or 0.0)
    runs: list[Run] = []
    if node is None:
        runs.append((str(element.text or ""), font, size, y, x, 0.0))
    else:  # the element's own x, y, dx, dy are svgelements' (its first values)
        top = [
            (node.text or "", font, size, y + float(element.dy or 0.0), x, float(element.dx or 0.0))
        ]
        runs += top
        baseline = top[0][3]
        for child in node:
            if child.tag in (SVG_NS + "tspan", "tspan"):
                baseline = _walk(child, font, size, baseline, runs)
            if child.tail:
                runs.append((child.tail, font, size, baseline, None, 0.0))
    chunks: list[list[Piece]] = []
    starts: list[float] = []
    for text, cut, height, line_y, new_x, dx in runs:
        if new_x is not None or not chunks:
            chunks.append([])
            starts.append(x if new_x is None else new_x)
        chunks[-1].append(Piece(text, cut, height, line_y, dx))
    vpype = vpype_package()
    lines: list[FloatArray] = []
    missing: set[str] = set()
    anchor = str(element.anchor or "start")
    for chunk, start in zip(_collapsed(chunks), starts, strict=True):
        pen, placed = start, []
        for raw, cut, height, baseline, dx in chunk:
            text = raw.translate(SUBSTITUTES)
            pen += dx
            missing |= {c for c in text if not c.isspace() and not len(vpype.text_line(c, cut))}
            drawn = vpype.text_line(text, cut, height)
            offset = complex(pen, baseline - _BASELINE * height)
            placed += [np.column_stack([(line + offset).real, (line + offset).imag])
                       for line in drawn if len(line) > 1]  # fmt: skip
            pen += _advance(vpype, text, cut, height)
        shift = {"middle": 0.5, "end": 1.0}.get(anchor, 0.0) * (pen - start)
        lines += [line - np.array([shift, 0.0]) for line in placed]
    m = element.transform
    a, b, c, d, e, f = (float(v) for v in (m.a, m.b, m.c, m.d, m.e, m.f))
    moved = tuple(
        np.column_stack([a * p[:, 0] + c * p[:, 1] + e, b * p[:, 0] + d * p[:, 1] + f])
        for p in lines
    )  # fmt: skip
    return TextInk(moved, tuple(sorted(missing)))


class Piece(NamedTuple):
    """A run of text in its chunk, in the element's units.

    Attributes:
        text: Its characters.
        font: Its Hershey font.
        size: Its font size.
        y: Its baseline.
        dx: The shift before it (``dx``).
    """

    text: str
    font: str
    size: float
    y: float
    dx: float


Run = tuple[str, str, float, float, float | None, float]
"""A run of text: its characters, font, size, baseline y, the x it starts a chunk at (None:
it follows on) and the shift before it (``dx``), in the element's units."""


def _walk(node: Any, font: str, size: float, y: float, runs: list[Run]) -> float:
    """Append a tspan's runs (its text, its tspans', their tails); return the baseline after."""
    style = _style(node)
    size = _font_size(style.get("font-size"), size)
    if "font-family" in style or "font-weight" in style:
        font = _font(style.get("font-family", ""), style.get("font-weight"))
    y = _first(node.get("y"), y) + _first(node.get("dy"), 0.0)
    x, dx = _first(node.get("x"), None), _first(node.get("dx"), 0.0)
    runs.append((node.text or "", font, size, y, x, dx))
    for child in node:
        if child.tag in (SVG_NS + "tspan", "tspan"):
            y = _walk(child, font, size, y, runs)
        if child.tail:
            runs.append((child.tail, font, size, y, None, 0.0))
    return y


_BASELINE = 0.28125
"""Where vpype's Hershey text has its baseline, below its line's origin, per unit of size."""


def _advance(vpype: Any, text: str, font: str, size: float) -> float:
    """How far a run moves the pen: its width laid out left-aligned against right-aligned."""
    left = vpype.text_line(text + "|", font, size).bounds()
    right = vpype.text_line(text + "|", font, size, align="right").bounds()
    bar = vpype.text_line("|", font, size).bounds()
    bar_right = vpype.text_line("|", font, size, align="right").bounds()
    if left is None or right is None or bar is None or bar_right is None:
        return 0.0
    return float((left[0] - right[0]) - (bar[0] - bar_right[0]))


def _collapsed(chunks: list[list[Piece]]) -> list[list[Piece]]:
    """White space as a browser shows it: runs of it one space, none at a chunk's ends."""
    out = []
    for chunk in chunks:
        runs = [Piece(re.sub(r"\s+", " ", p.text), p.font, p.size, p.y, p.dx) for p in chunk]
        if runs:
            runs[0] = runs[0]._replace(text=runs[0].text.lstrip())
            runs[-1] = runs[-1]._replace(text=runs[-1].text.rstrip())
        out.append([p for p in runs if p.text or p.dx])
    return out


def _font(family: str | None, weight: Any) -> str:
    """The Hershey font for a CSS family and weight."""
    name = next((f for word, f in FAMILY_FONTS.items() if word in str(family or "").lower()),
                "futural")  # fmt: skip
    text = str(weight or "").strip().lower()
    bold = text in ("bold", "bolder") or (text.isdigit() and int(text) >= 600)
    return BOLD_FONTS.get(name, name) if bold else name


def _style(node: Any) -> dict[str, str]:
    """A node's presentation attributes, its ``style`` declarations over them."""
    found = {k: v for k, v in node.attrib.items() if not k.startswith("{")}
    for part in str(node.get("style", "")).split(";"):
        if ":" in part:
            key, value = part.split(":", 1)
            found[key.strip().lower()] = value.strip()
    return found


def _font_size(text: str | None, parent: float) -> float:
    """A CSS font size in px: absolute units, em and % of the parent's; else the parent's."""
    found = re.fullmatch(r"\s*([0-9.]+(?:[eE][-+]?[0-9]+)?)\s*([a-zA-Z%]*)\s*", str(text or ""))
    if found is None:
        return parent
    value, unit = float(found.group(1)), found.group(2).lower() or "px"
    if unit == "em":
        return value * parent
    if unit == "%":
        return value * parent / 100.0
    return value * PHYSICAL_UNITS_PX[unit] if unit in PHYSICAL_UNITS_PX else parent


def _first(text: str | None, default: Any) -> Any:
    """The first number of a list attribute (``x="10 20"``), or the default."""
    found = re.match(r"\s*([-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?)", str(text or ""))
    return default if found is None else float(found.group(1))
