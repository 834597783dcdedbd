"""A stroke's dash pattern (``stroke-dasharray``, ``stroke-dashoffset``) cut into its lines.

A browser draws a dashed stroke as its dashes: the pattern's lengths, on and off in turn
(an odd count repeated to make it even), laid along each subpath from its start, shifted
by the offset. The lengths are the shape's own units, so the transforms that scale the
shape scale them too. A pattern of no length, a negative length or a length in percent
leaves the stroke solid, as it does in a browser (percentages aside: they are rare and
need the viewport). A dash of no length is a point: with round or square caps it shows
as a dot (``svg_geometry.split_dots``).
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.svg_document import PHYSICAL_UNITS_PX

__all__ = ["MAX_DASHES", "dash_pattern", "dashed"]

MAX_DASHES = 200_000
"""The most dashes one shape is cut into: a finer pattern draws the stroke solid."""


def dash_pattern(svgelements: Any, shape: Any) -> tuple[tuple[float, ...], float] | None:
    """A shape's dash pattern and offset in the document's units, or None for a solid line.

    Args:
        svgelements: The svgelements module.
        shape: The shape, as the reader gives it (its geometry already transformed).
    """
    values = getattr(shape, "values", {})
    text = str(values.get("stroke-dasharray", "none") or "none").strip()
    if text.lower() in ("none", "", "inherit"):
        return None
    lengths = [_length(token) for token in re.split(r"[\s,]+", text) if token]
    if not lengths:
        return None
    known = [v for v in lengths if v is not None]
    if len(known) < len(lengths) or min(known) < 0.0 or sum(known) <= 0.0:
        return None
    if len(known) % 2:
        known += known
    offset = _length(str(values.get("stroke-dashoffset", "0") or "0")) or 0.0
    matrix = svgelements.Matrix(str(values.get("transform", "") or ""))
    scale = math.sqrt(abs(float(matrix.determinant)))
    if not scale > 0.0:
        return None
    return tuple(scale * v for v in known), scale * offset


def dashed(
    subpaths: list[FloatArray], pattern: tuple[float, ...], offset: float
) -> list[FloatArray]:
    """The dashes of the subpaths, each an (n, 2) polyline, or (1, 2) for a dash of no length.

    A subpath of no length, (1, 2), is kept as it is.

    Args:
        subpaths: The stroke's subpaths [user units].
        pattern: On and off lengths in turn, an even count, their sum positive [user units].
        offset: How far into the pattern each subpath starts [user units].

    Returns:
        The dashes in order; the subpaths themselves when the pattern would cut them into
        more than ``MAX_DASHES``.
    """
    period = float(sum(pattern))
    starts = np.cumsum((0.0, *pattern[:-1]))[::2]
    widths = np.asarray(pattern[::2])
    total = sum(_length_of(line) for line in subpaths)
    if total / period * len(widths) > MAX_DASHES:
        return list(subpaths)
    dashes: list[FloatArray] = []
    for line in subpaths:
        if len(line) < 2:  # a subpath of no length: a dot where its caps show one
            dashes.append(line)
            continue
        along = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))))
        length = float(along[-1])
        shift = offset % period
        periods = np.arange(-1, math.ceil((length + shift) / period) + 1) * period - shift
        first = (periods[:, None] + starts[None, :]).ravel()
        last = first + np.tile(widths, len(periods))
        dots = last <= first
        near = 1e-9 * max(length, period)  # rounding in the pattern's sums
        keep = np.where(
            dots,
            (first >= -near) & (first <= length + near),
            (last > near) & (first < length - near),
        )
        closed = bool(np.array_equal(line[0], line[-1]))
        if closed and (dots & keep & (np.abs(first) <= near)).any():  # its end is its start
            keep &= ~(dots & (np.abs(first - length) <= near))
        for a, b in zip(first[keep], last[keep], strict=True):
            dashes.append(_piece(line, along, max(float(a), 0.0), min(float(b), length)))
    return dashes


def _piece(line: FloatArray, along: FloatArray, a: float, b: float) -> FloatArray:
    """The part of a polyline from arc length ``a`` to ``b``."""
    inner = line[(along > a) & (along < b)]
    ends = [np.array([np.interp(s, along, line[:, 0]), np.interp(s, along, line[:, 1])])
            for s in (a, b)]  # fmt: skip
    if b <= a:
        return ends[0][None, :]
    return np.vstack([ends[0], inner, ends[1]])


def _length_of(line: FloatArray) -> float:
    """A polyline's length."""
    return float(np.linalg.norm(np.diff(line, axis=0), axis=1).sum()) if len(line) > 1 else 0.0


def _length(token: str) -> float | None:
    """A CSS length in px (user units), or None for a relative one (%, em) or no length."""
    found = re.fullmatch(
        r"\s*([-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?)([a-zA-Z]*)\s*", token
    )
    if found is None:
        return None
    unit = found.group(2).lower() or "px"
    return float(found.group(1)) * PHYSICAL_UNITS_PX[unit] if unit in PHYSICAL_UNITS_PX else None
