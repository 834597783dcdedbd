"""A ``<use>`` of a ``<symbol>`` with a ``viewBox``, sized as a browser sizes it.

A symbol's ``viewBox`` is fitted into the ``width`` and ``height`` its ``<use>`` gives
(or the symbol's own; the viewBox's own size when neither does), by its ``preserveAspectRatio`` (by
default ``xMidYMid meet``: scaled alike on both axes until it fits, centred; ``none``
stretches it). The SVG reader places a symbol at the use's ``x``, ``y`` but does not
scale it, so each such ``<use>`` is replaced, before the file is read, by a group that
holds a copy of the symbol's content under that transform (Illustrator's symbols and
icon sprite sheets are drawn so).
"""

from __future__ import annotations

import copy
import re
from typing import Any

__all__ = ["expand_sized_symbols"]

SVG_NS = "{http://www.w3.org/2000/svg}"
XLINK_HREF = "{http://www.w3.org/1999/xlink}href"
MAX_EXPANSIONS = 10_000
"""The most uses expanded in one file (symbols within symbols count each time)."""


def expand_sized_symbols(root: Any) -> bool:
    """Replace each ``<use>`` of a ``<symbol>`` with a ``viewBox`` by its sized content.

    Args:
        root: The document's XML root (ElementTree's), changed in place.

    Returns:
        Whether anything was replaced.
    """
    symbols = {
        node.get("id"): node
        for node in root.iter(SVG_NS + "symbol")
        if node.get("id") and _numbers(node.get("viewBox"), 4) is not None
    }
    if not symbols:
        return False
    changed, count = False, 0
    while count < MAX_EXPANSIONS:
        found = _next_use(root, symbols)
        if found is None:
            break
        parent, index, use = found
        parent[index] = _sized(use, symbols[_target(use)])
        changed, count = True, count + 1
    return changed


def _next_use(root: Any, symbols: dict[str, Any]) -> tuple[Any, int, Any] | None:
    """The first ``<use>`` (outside a symbol) of a sized symbol, with its parent."""
    for parent in root.iter():
        if parent.tag == SVG_NS + "symbol":
            continue
        for index, child in enumerate(parent):
            if child.tag == SVG_NS + "use" and _target(child) in symbols:
                return parent, index, child
    return None


def _target(use: Any) -> str:
    """The id a ``<use>`` refers to (``href`` or ``xlink:href``)."""
    reference = str(use.get("href") or use.get(XLINK_HREF) or "")
    return reference[1:] if reference.startswith("#") else ""


def _sized(use: Any, symbol: Any) -> Any:
    """A group standing for ``use``: the symbol's content, its viewBox fitted at x, y."""
    from xml.etree import ElementTree

    vx, vy, vw, vh = _numbers(symbol.get("viewBox"), 4) or (0.0, 0.0, 1.0, 1.0)
    x, y = _length(use.get("x"), 0.0), _length(use.get("y"), 0.0)
    width = _length(use.get("width") or symbol.get("width"), vw)
    height = _length(use.get("height") or symbol.get("height"), vh)
    sx, sy = width / vw if vw > 0 else 1.0, height / vh if vh > 0 else 1.0
    ratio = str(symbol.get("preserveAspectRatio", "xMidYMid meet")).split()
    tx = ty = 0.0
    if ratio and ratio[0] != "none":
        slice_ = len(ratio) > 1 and ratio[1] == "slice"
        sx = sy = max(sx, sy) if slice_ else min(sx, sy)
        align = ratio[0]
        share_x = 0.5 if "xMid" in align else 1.0 if "xMax" in align else 0.0
        share_y = 0.5 if "YMid" in align else 1.0 if "YMax" in align else 0.0
        tx, ty = share_x * (width - vw * sx), share_y * (height - vh * sy)
    group = ElementTree.Element(SVG_NS + "g")
    for key, value in use.attrib.items():
        if key not in ("x", "y", "width", "height", "href", XLINK_HREF, "transform"):
            group.set(key, value)
    own = use.get("transform", "")
    group.set(
        "transform",
        f"{own} translate({x + tx:g} {y + ty:g}) scale({sx:g} {sy:g}) translate({-vx:g} {-vy:g})",
    )
    for child in symbol:
        group.append(copy.deepcopy(child))
    return group


def _numbers(text: str | None, count: int) -> tuple[float, ...] | None:
    """``count`` numbers from a list attribute (``viewBox``), or None."""
    parts = re.split(r"[\s,]+", str(text or "").strip())
    try:
        values = tuple(float(v) for v in parts if v)
    except ValueError:
        return None
    return values if len(values) == count else None


def _length(text: str | None, default: float) -> float:
    """A length in user units (px); a percentage or none gives the default."""
    found = re.fullmatch(r"\s*([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)\s*(px)?\s*", str(text or ""))
    return default if found is None else float(found.group(1))
