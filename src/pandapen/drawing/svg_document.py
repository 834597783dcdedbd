"""An SVG file parsed once: is it an SVG document, what physical size it gives.

The file must be well-formed XML whose root is an ``<svg>`` element; its ``width`` and
``height``, where both are absolute CSS lengths, give its physical size. svgelements then
parses it (its CSS, ``<use>``, transforms and inherited styles), once for every read.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pandapen.errors import InvalidParameterError, MissingDependencyError, ReaderError

__all__ = ["PHYSICAL_UNITS_PX", "SvgDocument", "parse_svg", "svgelements_package"]


def svgelements_package() -> Any:
    """svgelements, or a MissingDependencyError naming the extra."""
    try:
        import svgelements
    except ImportError:
        raise MissingDependencyError("svgelements", "draw", "drawing SVG files") from None
    return svgelements


PHYSICAL_UNITS_PX = {"px": 1.0, "in": 96.0, "cm": 96.0 / 2.54, "mm": 96.0 / 25.4,
                     "pt": 96.0 / 72.0, "pc": 16.0, "q": 96.0 / 101.6}  # fmt: skip
"""CSS's absolute lengths in px (96 per inch), as an SVG's ``width`` and ``height`` use them."""


def _physical_px(length: str | None) -> float | None:
    """An absolute CSS length (``100mm``, ``4in``, ``377.95``) in px; None for none or %."""
    import re

    if length is None:
        return None
    found = re.fullmatch(r"\s*([0-9.]+(?:[eE][-+]?[0-9]+)?)\s*([a-zA-Z]*)\s*", length)
    if found is None:
        return None
    unit = found.group(2).lower() or "px"
    factor = PHYSICAL_UNITS_PX.get(unit)
    value = float(found.group(1)) * factor if factor is not None else None
    return value if value is not None and value > 0.0 else None


def _check_svg_document(source: Path) -> tuple[tuple[float, float] | None, Any]:
    """Raise unless the file is well-formed XML whose root is an ``<svg>`` element.

    Returns:
        The document's physical width and height [px], where both are given, and its
        XML root element.

    Raises:
        InvalidParameterError: If it is not XML, or not an SVG document.
    """
    from xml.etree import ElementTree

    try:
        root = ElementTree.parse(source).getroot()
    except (ElementTree.ParseError, UnicodeDecodeError, ValueError) as exc:
        raise InvalidParameterError(
            "SVG file", str(source), f"an SVG document, well-formed XML ({exc})"
        ) from None
    if root.tag.rsplit("}", 1)[-1] != "svg":
        tag = root.tag.rsplit("}", 1)[-1]
        raise InvalidParameterError(
            "SVG file", str(source), f"an SVG document (its root element is <{tag}>)"
        )
    width, height = _physical_px(root.get("width")), _physical_px(root.get("height"))
    return (None if width is None or height is None else (width, height)), root


@dataclass(frozen=True)
class SvgDocument:
    """An SVG file parsed once (svgelements), to be read as often as asked.

    Attributes:
        source: The file.
        page_px: The document's physical size [px], if it says (``SvgInk.page_px``).
        document: svgelements' parsed document.
        elements: Its elements, in the file's order.
        root: Its XML root element (ElementTree's), where a text's whole content is read.
    """

    source: Path
    page_px: tuple[float, float] | None
    document: Any
    elements: tuple[Any, ...]
    root: Any = None


def parse_svg(path: Path | str) -> SvgDocument:
    """Parse an SVG file once: ``read_svg_ink`` reads its ink at any tolerance from it.

    Raises:
        InvalidParameterError: If the file is missing or not an SVG document.
        ReaderError: If the SVG reader (svgelements) fails on a well-formed document.
        MissingDependencyError: If svgelements (the draw extra) is not installed.
    """
    svgelements = svgelements_package()
    source = Path(path)
    if not source.is_file():
        raise InvalidParameterError("SVG file", str(source), "an existing, readable file")
    page, root = _check_svg_document(source)
    from pandapen.drawing.svg_symbols import expand_sized_symbols

    expanded = expand_sized_symbols(root)
    try:
        if expanded:  # the file as a browser sizes its symbols (``svg_symbols``)
            import io
            from xml.etree import ElementTree

            document = svgelements.SVG.parse(io.BytesIO(ElementTree.tostring(root)))
        else:
            document = svgelements.SVG.parse(str(source))
        elements = tuple(document.elements())
    except Exception as exc:  # a well-formed SVG the reader fails on: pandapen's limit
        raise ReaderError(source, f"{type(exc).__name__}: {exc}"[:200]) from None
    return SvgDocument(source, page, document, elements, root)
