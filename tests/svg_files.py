"""SVG files for the reader's tests: a body wrapped in a document of a given size."""

from __future__ import annotations

from pathlib import Path


def write_svg(
    folder: Path, body: str, *, width: float = 100, height: float = 100, name: str = "drawing.svg"
) -> Path:
    """``body`` in an SVG document ``width`` x ``height`` px, its viewBox the same."""
    path = folder / name
    path.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" '
        f'width="{width:g}" height="{height:g}" viewBox="0 0 {width:g} {height:g}">{body}</svg>'
    )
    return path
