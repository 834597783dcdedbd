"""A photograph as hatching: the darker a part of the picture, the more lines cross it.

A pen has one tone, so a picture's greys are drawn as a density of lines, as engravers
and pen-plotter users do (the ``hatched`` library's way): the picture is turned grey,
its contrast stretched, and for each of four thresholds (``tone_thresholds``: the ink's
share follows the darkness) the parts darker than it are hatched by a set of parallel
lines of its own direction (0, 90, 45 and 135 degrees from the board's right axis, the
darkest crossed four times). Each set's lines
are the rows of a grid the picture is sampled on, kept where the picture is dark enough,
a run shorter than ``MIN_RUN_PENS`` pen widths left out (a speck is no line), and joined
back and forth from one line to the next where the step between them stays on the
dark part, so that a dark area is a few strokes, not one per line.

The picture's size on the board is set like an SVG's (its width, or its height, or
both as a box), its pixels square; it is centred on the board origin, and the drawing's
strokes are ordered like any other's.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from pandapen._validation import FloatArray, finite_float, positive_float
from pandapen.drawing.drawing import DEFAULT_DRAWING_WIDTH_M, Drawing, drawing_from_polylines
from pandapen.drawing.hatching import check_line_width, join_back_and_forth
from pandapen.errors import InvalidParameterError

__all__ = ["PICTURE_SUFFIXES", "picture_drawing", "tone_thresholds"]

PICTURE_SUFFIXES = (".png", ".jpg", ".jpeg")
"""The raster files ``picture_drawing`` reads."""
TONE_DIRECTIONS_DEG = (0.0, 90.0, 45.0, 135.0)
"""The direction of each tone's lines, lightest first [deg]."""
DEFAULT_LINE_SPACING_PENS = 4.0
"""Distance between the lines of one tone, in pen widths."""
MIN_RUN_PENS = 2.0
"""The shortest line kept, in pen widths."""
MAX_PIXELS = 40_000_000
"""A larger picture is refused before it is decoded (a decompression bomb)."""


def picture_drawing(
    path: Path | str,
    *,
    width_m: float | None = None,
    height_m: float | None = None,
    rotate_deg: float = 0.0,
    pen_width_m: float = 5e-4,
    line_spacing_m: float | None = None,
) -> Drawing:
    """A raster picture (PNG or JPEG) as hatching by tone, on the board.

    Args:
        path: The picture.
        width_m: Its width on the board [m] (see ``fit_drawing``);
            ``DEFAULT_DRAWING_WIDTH_M`` when neither this nor ``height_m`` is given.
        height_m: Its height on the board [m].
        rotate_deg: Rotation on the board, counter-clockwise [deg].
        pen_width_m: The pen's line width [m].
        line_spacing_m: Distance between the lines of one tone [m]; four pen widths by
            default.

    Returns:
        The drawing, centred on the origin, ordered; its notes say the tones and the ink.

    Raises:
        InvalidParameterError: If the file is not a readable PNG or JPEG, is too large,
            or has nothing dark enough to draw.
    """
    from PIL import Image, ImageOps, UnidentifiedImageError

    from pandapen.drawing.order import order_strokes

    source = Path(path)
    if source.suffix.lower() not in PICTURE_SUFFIXES or not source.is_file():
        raise InvalidParameterError(
            "picture", str(source), "an existing PNG or JPEG file (.png, .jpg, .jpeg)"
        )
    pen = check_line_width("pen_width", positive_float("pen_width", pen_width_m))
    spacing = DEFAULT_LINE_SPACING_PENS * pen if line_spacing_m is None else check_line_width(
        "line_spacing", positive_float("line_spacing", line_spacing_m)
    )  # fmt: skip
    turn = finite_float("rotate", rotate_deg)
    if width_m is None and height_m is None:
        width_m = DEFAULT_DRAWING_WIDTH_M
    if width_m is not None:
        width_m = positive_float("width", width_m)
    if height_m is not None:
        height_m = positive_float("height", height_m)
    try:
        with Image.open(source) as image:
            if image.width * image.height > MAX_PIXELS:
                raise InvalidParameterError(
                    "picture", str(source), f"at most {MAX_PIXELS:,} pixels"
                )
            grey = ImageOps.autocontrast(ImageOps.exif_transpose(image).convert("L"))
    except (UnidentifiedImageError, OSError, Image.DecompressionBombError) as exc:
        raise InvalidParameterError(
            "picture", str(source), f"a readable PNG or JPEG ({type(exc).__name__})"
        ) from None
    aspect = grey.height / grey.width
    box_w = width_m if width_m is not None else height_m / aspect  # type: ignore[operator]
    box_h = box_w * aspect
    if height_m is not None and box_h > height_m:
        box_w, box_h = height_m / aspect, height_m
    # Sampled at a third of a line spacing on the board: every line sees the tones it crosses.
    step = spacing / 3.0
    columns = max(round(box_w / step), 2)
    rows = max(round(box_h / step), 2)
    darkness = 1.0 - np.asarray(grey.resize((columns, rows), Image.Resampling.BOX)) / 255.0
    lines: list[FloatArray] = []
    for threshold, degrees in zip(tone_thresholds(pen, spacing), TONE_DIRECTIONS_DEG, strict=True):
        lines += _tone_lines(darkness >= threshold, box_w, box_h, spacing, degrees, pen)
    if not lines:
        raise InvalidParameterError(
            "picture", str(source), "a picture with something darker than light grey"
        )
    # The picture's box, not its ink, is what is sized (a light margin stays a margin).
    placed = drawing_from_polylines(lines, source.name).transformed(
        1.0, math.radians(turn), np.zeros(2)
    )
    ink = sum(float(np.linalg.norm(np.diff(x, axis=0), axis=1).sum()) for x in placed.strokes)
    note = (
        f"a {grey.width} x {grey.height} px picture drawn {box_w * 1e3:.1f} x "
        f"{box_h * 1e3:.1f} mm, hatched by tone: {len(TONE_DIRECTIONS_DEG)} tones, lines every "
        f"{spacing * 1e3:.2f} mm, {len(lines)} strokes, {ink:.2f} m of ink"
    )
    return dataclasses.replace(order_strokes(placed), notes=(note,))


def tone_thresholds(pen_width_m: float, spacing_m: float) -> tuple[float, ...]:
    """The darkness (0 white, 1 black) from which each tone's lines are drawn.

    One set of lines inks ``w / s`` of what it crosses (the pen's width over their
    spacing); k crossing sets ink ``1 - (1 - w / s)^k``. Tone k is drawn where the picture
    is at least that dark, so that the ink's share follows the picture's darkness.
    """
    share = min(pen_width_m / spacing_m, 1.0)
    return tuple(1.0 - (1.0 - share) ** k for k in range(1, len(TONE_DIRECTIONS_DEG) + 1))


def _tone_lines(
    dark: np.ndarray, width: float, height: float, spacing: float, degrees: float, pen: float
) -> list[FloatArray]:
    """Lines of one direction, ``spacing`` apart, where ``dark`` is True, on the board.

    ``dark`` is sampled on the picture's grid (row 0 at the top); the lines are in board
    coordinates centred on the picture, y up. A line's run goes on into a run of the next
    line back and forth, as a fill's hatching does, where the step between them crosses
    only the dark part and is short beside both runs (``JOIN_SHARE``): the pen lifts
    where the tone's shape makes it, not at every line.
    """
    angle = math.radians(degrees)
    direction = np.array([math.cos(angle), math.sin(angle)])
    normal = np.array([-direction[1], direction[0]])
    reach = 0.5 * math.hypot(width, height)
    step = 0.5 * min(width / dark.shape[1], height / dark.shape[0])
    along = np.arange(-reach, reach + step, step)
    shortest = MIN_RUN_PENS * pen
    rows = []
    for offset in np.arange(-reach + 0.5 * spacing, reach, spacing):
        points = offset * normal + along[:, None] * direction
        on = _is_dark(dark, points, width, height)
        edges = np.flatnonzero(np.diff(np.r_[0, on.astype(np.int8), 0]))
        runs = [(points[a], points[b - 1]) for a, b in zip(edges[::2], edges[1::2], strict=True)]
        rows.append([(a, b) for a, b in runs if float(np.linalg.norm(b - a)) >= shortest])

    def joinable(last: FloatArray, near: FloatArray, far: FloatArray, previous: FloatArray) -> bool:
        run = min(float(np.linalg.norm(far - near)), float(np.linalg.norm(last - previous)))
        return _dark_step(dark, last, near, width, height, step, JOIN_SHARE * run)

    return join_back_and_forth(rows, joinable)


JOIN_SHARE = 0.5
"""A join's step is at most this share of the runs it joins: the step inks too, so a
narrow dark part's short runs are not doubled by their joins."""


def _is_dark(dark: np.ndarray, points: FloatArray, width: float, height: float) -> np.ndarray:
    """Whether each board point (n, 2) falls on a dark pixel (False outside the picture)."""
    column = np.floor((points[:, 0] + 0.5 * width) / width * dark.shape[1]).astype(int)
    row = np.floor((0.5 * height - points[:, 1]) / height * dark.shape[0]).astype(int)
    inside = (column >= 0) & (column < dark.shape[1]) & (row >= 0) & (row < dark.shape[0])
    on = np.zeros(len(points), dtype=bool)
    on[inside] = dark[row[inside], column[inside]]
    return on


def _dark_step(
    dark: np.ndarray,
    a: FloatArray,
    b: FloatArray,
    width: float,
    height: float,
    step: float,
    longest: float,
) -> bool:
    """Whether the step from ``a`` to ``b`` is at most ``longest``, on dark pixels alone."""
    length = float(np.linalg.norm(b - a))
    if length > longest:
        return False
    count = max(math.ceil(length / step), 1) + 1
    samples = a + np.linspace(0.0, 1.0, count)[:, None] * (b - a)
    return bool(_is_dark(dark, samples, width, height).all())
