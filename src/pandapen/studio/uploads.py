"""Uploaded files, bounded and parsed safely before any reader sees them.

A page anyone on the machine can reach takes files from a browser: a file is refused
(``InvalidParameterError``, one clear line) when it is larger than ``MAX_UPLOAD_BYTES``,
is not an SVG document, declares a document type or entities (the XML bombs: defusedxml
refuses them before they expand), or has more than ``MAX_SVG_ELEMENTS`` elements. An
accepted file is written to a folder of the studio's own, under a name of its own, and
only then handed to the drawing's reader.
"""

from __future__ import annotations

from pathlib import Path

from pandapen.errors import InvalidParameterError, MissingDependencyError

__all__ = ["MAX_SVG_ELEMENTS", "MAX_UPLOAD_BYTES", "checked_svg", "save_upload"]

MAX_UPLOAD_BYTES = 5_000_000
"""The largest file the studio takes [bytes]."""
MAX_SVG_ELEMENTS = 50_000
"""The most elements an uploaded SVG may have (paths, groups, everything)."""


def checked_svg(name: str, content: bytes) -> bytes:
    """The upload's bytes, once they are known to be a bounded, plain SVG document.

    Args:
        name: The file's name as the browser gave it (only for the messages).
        content: The file's bytes.

    Returns:
        ``content`` unchanged.

    Raises:
        InvalidParameterError: If the file is empty, too large, not UTF-8 XML, not an SVG,
            declares a DTD or entities, or has too many elements.
        MissingDependencyError: If defusedxml is not installed.
    """
    try:
        import defusedxml
        import defusedxml.ElementTree as safe_tree
    except ImportError as exc:
        raise MissingDependencyError("defusedxml", "studio", "reading uploads") from exc
    shown = Path(name).name or "the upload"
    if not content:
        raise InvalidParameterError(shown, "an empty file", "an SVG file")
    if len(content) > MAX_UPLOAD_BYTES:
        raise InvalidParameterError(
            shown,
            f"{len(content) / 1e6:.1f} MB",
            f"an SVG of at most {MAX_UPLOAD_BYTES / 1e6:g} MB",
        )
    try:
        root = safe_tree.fromstring(content, forbid_dtd=True)
    except defusedxml.DefusedXmlException:
        raise InvalidParameterError(
            shown, "an XML file with a document type or entities", "a plain SVG file"
        ) from None
    except (SyntaxError, ValueError):  # ParseError is a SyntaxError
        raise InvalidParameterError(shown, "not an XML file", "an SVG file") from None
    if root.tag.rsplit("}", 1)[-1] != "svg":
        raise InvalidParameterError(shown, f"an XML file of <{root.tag}>", "an SVG file")
    elements = sum(1 for _ in root.iter())
    if elements > MAX_SVG_ELEMENTS:
        raise InvalidParameterError(
            shown, f"{elements} elements", f"an SVG of at most {MAX_SVG_ELEMENTS} elements"
        )
    return content


def save_upload(folder: Path, index: int, content: bytes) -> Path:
    """Write a checked upload into the studio's own folder under a name of its own.

    Args:
        folder: The studio's folder for uploads (made by the studio, removed at its end).
        index: The upload's number (so that no two share a file).
        content: The checked bytes (``checked_svg``).

    Returns:
        The file written.
    """
    path = folder / f"upload-{index}.svg"
    path.write_bytes(content)
    return path
