"""What an SVG's reading says of the file: what is not drawn, and how to draw it."""

from __future__ import annotations

__all__ = ["IMAGE_ADVICE", "ink_notes"]

IMAGE_ADVICE = (
    "a raster picture is drawn from its own file, hatched by tone: pandapen draw photo.png"
)
"""What a raster ``<image>`` in an SVG needs: it is not drawn from the SVG."""


def ink_notes(
    *, images: int, texts: int, labels: int, missing: str, filled: int, stroked: int,
    painted: int, fills: str,
) -> tuple[str, ...]:  # fmt: skip
    """The notes of one reading of a file.

    Args:
        images: Raster images, not drawn.
        texts: Text elements left out (``--svg-text none``).
        labels: Text elements drawn in a Hershey font.
        missing: The characters their fonts have no glyph for.
        filled: Shapes with a visible fill and no stroke.
        stroked: Shapes whose stroke is ink.
        painted: Of those, how many have a visible fill too.
        fills: ``"hatch"``, ``"outline"`` or ``"none"``.
    """
    outline, hatching = fills in ("outline", "hatch"), fills == "hatch"
    notes = []
    if images:
        notes.append(f"{_count(images, 'image')} not drawn: {IMAGE_ADVICE}")
    if texts:
        notes.append(
            f"{_count(texts, 'text element')} not drawn (--svg-text hershey draws text in a "
            "single-stroke font; to draw the file's own, convert the text to paths: in "
            "Inkscape, Path > Object to Path)"
        )
    if labels:
        notes.append(
            f"{_count(labels, 'text element')} drawn in a single-stroke Hershey font, not "
            "the file's own (--svg-text none leaves text out)"
            + (f"; characters it has no glyph for left out: {missing}" if missing else "")
        )
    if filled and not outline:
        notes.append(
            f"{_count(filled, 'filled shape')} without a stroke not drawn (--fills hatch "
            "fills them, --fills outline draws their outlines)"
        )
    elif filled and not stroked and fills == "outline":
        notes.append(
            f"the file has fills and no strokes: the outlines of its "
            f"{_count(filled, 'filled shape')} are drawn (--fills hatch fills them)"
        )
    interiors = painted + (filled if outline and stroked else 0)
    if interiors and not hatching:
        notes.append(
            f"{_count(interiors, 'filled shape')}: "
            + (
                "its fill is not drawn, only its outline"
                if interiors == 1
                else "their fills are not drawn, only their outlines"
            )
            + " (--fills hatch fills them)"
        )
    return tuple(notes)


def _count(count: int, noun: str) -> str:
    """``1 image``, ``2 images``."""
    return f"{count} {noun}{'' if count == 1 else 's'}"
