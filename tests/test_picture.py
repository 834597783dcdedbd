"""A photograph hatched by tone: the ink's share follows the picture's darkness."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.drawing.picture import tone_thresholds
from pandapen_cli.main import cli

Image = pytest.importorskip("PIL.Image")

PEN_M = 5e-4


def save(tmp_path: Path, pixels: np.ndarray, name: str = "picture.png") -> Path:
    path = tmp_path / name
    Image.fromarray(pixels.astype(np.uint8)).save(path)
    return path


def ink_share(drawing: pp.Drawing, area_m2: float) -> float:
    """The share of the area the ink covers at the pen's width (lines crossing aside)."""
    return drawing.ink_length_m() * PEN_M / area_m2


def within(stroke: np.ndarray, u0: float, u1: float) -> float:
    """The length of a polyline's segments between u = u0 and u = u1 [m]."""
    total = 0.0
    for a, b in itertools.pairwise(stroke):
        du = b[0] - a[0]
        if abs(du) < 1e-15:
            share = 1.0 if u0 <= a[0] < u1 else 0.0
        else:
            t0, t1 = sorted(((u0 - a[0]) / du, (u1 - a[0]) / du))
            share = max(0.0, min(t1, 1.0) - max(t0, 0.0))
        total += share * float(np.linalg.norm(b - a))
    return total


def test_darker_parts_get_more_ink_in_step_with_their_darkness(tmp_path: Path) -> None:
    # Five bands from light to dark (with a black and a white frame for the contrast).
    bands = np.repeat(np.array([230, 180, 130, 80, 30], dtype=float), 60)
    pixels = np.tile(bands, (120, 1))
    pixels[:2], pixels[-2:] = 0.0, 255.0
    drawing = pp.picture_drawing(save(tmp_path, pixels), width_m=0.1, pen_width_m=PEN_M)
    u = np.concatenate([s[:, 0] for s in drawing.strokes])
    assert u.min() >= -0.05 - 1e-9
    assert u.max() <= 0.05 + 1e-9
    length = np.array([
        sum(within(stroke, -0.05 + 0.02 * k, -0.03 + 0.02 * k) for stroke in drawing.strokes)
        for k in range(5)
    ])  # fmt: skip
    share = length * PEN_M / (0.02 * 0.06)
    assert np.all(np.diff(share) >= -1e-4)  # darker: never less ink
    assert share[-1] > 3.0 * share[1]
    darkness = 1.0 - np.array([230, 180, 130, 80, 30]) / 255.0
    assert np.all(share <= darkness + 0.05)  # never darker than the picture


@pytest.mark.parametrize("grey", [150, 100, 50, 20])
def test_an_even_grey_is_inked_at_the_tone_at_or_below_its_darkness(
    tmp_path: Path, grey: int
) -> None:
    pixels = np.full((100, 100), float(grey))
    pixels[:, :3], pixels[:, -3:] = 0.0, 255.0  # autocontrast keeps the grey where it is
    drawing = pp.picture_drawing(save(tmp_path, pixels), width_m=0.06, pen_width_m=PEN_M)
    darkness = 1.0 - grey / 255.0
    levels = [0.0, *tone_thresholds(PEN_M, 4 * PEN_M)]
    expected = max(level for level in levels if level <= darkness)
    # k sets of lines ink k w / s before their crossings: 1 - (1 - w/s)^k after them; the
    # steps that join a set's lines back and forth add one spacing per 60 mm line.
    count = levels.index(expected)
    joins = 1.0 + 4 * PEN_M / 0.06
    assert ink_share(drawing, 0.06 * 0.06) == pytest.approx(
        count * 0.25 * joins, rel=0.08, abs=0.02
    )


def test_the_picture_s_box_is_sized_like_an_svg_s(tmp_path: Path) -> None:
    pixels = np.zeros((50, 100))
    path = save(tmp_path, pixels)
    wide = pp.picture_drawing(path, width_m=0.1)
    np.testing.assert_allclose(wide.size_m, (0.1, 0.05), atol=2e-3)
    boxed = pp.picture_drawing(path, width_m=0.1, height_m=0.02)
    np.testing.assert_allclose(boxed.size_m, (0.04, 0.02), atol=2e-3)
    assert any("100 x 50 px picture drawn 40.0 x 20.0 mm" in note for note in boxed.notes)


def test_a_file_that_is_no_picture_or_too_large_or_blank_is_one_clear_error(
    tmp_path: Path,
) -> None:
    fake = tmp_path / "photo.png"
    fake.write_text("not a picture")
    with pytest.raises(pp.InvalidParameterError, match="a readable PNG or JPEG"):
        pp.picture_drawing(fake)
    white = save(tmp_path, np.full((20, 20), 255.0), "white.png")
    with pytest.raises(pp.InvalidParameterError, match="darker than light grey"):
        pp.picture_drawing(white)
    huge = tmp_path / "huge.png"
    Image.new("L", (8000, 6000), 255).save(huge)
    with pytest.raises(pp.InvalidParameterError, match="at most 40,000,000 pixels"):
        pp.picture_drawing(huge)


def test_draw_takes_a_picture_where_it_takes_an_svg(tmp_path: Path) -> None:
    pixels = np.full((30, 30), 255.0)
    pixels[10:20, 5:25] = 0.0
    path = save(tmp_path, pixels)
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, [
        "draw", str(path), "--width", "0.02", "--pen-width", "1", "--out", str(out),
        "--no-plot", "--rate", "100",
    ])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "hatched by tone" in result.output
    assert (out / "drawing.parquet").is_file()
    refused = CliRunner().invoke(cli, ["draw", str(path), "--size", "document"])
    assert refused.exit_code == 2
    assert "fit for a picture" in refused.output


def test_a_dark_area_s_lines_are_joined_into_few_strokes_that_never_cross_the_light(
    tmp_path: Path,
) -> None:
    # Two black squares on white, 10 mm apart: each tone's lines go back and forth over
    # a square (it is convex: a stroke or two per tone and square), never across the gap.
    pixels = np.full((100, 200), 255.0)
    pixels[20:80, 20:80] = 0.0
    pixels[20:80, 120:180] = 0.0
    width = 0.1
    drawing = pp.picture_drawing(save(tmp_path, pixels), width_m=width, pen_width_m=PEN_M)
    lines = sum(len(s) // 2 for s in drawing.strokes)
    assert len(drawing.strokes) <= 2 * 4 * 2  # 4 tones, 2 squares, a corner split off
    assert lines > 5 * len(drawing.strokes)
    scale = width / 200.0  # m per pixel
    gap_u = ((80 - 100) * scale, (120 - 100) * scale)  # the white gap between the squares
    for stroke in drawing.strokes:
        inside = (stroke[:, 0] > gap_u[0] + 1e-9) & (stroke[:, 0] < gap_u[1] - 1e-9)
        assert not inside.any()
        assert np.all(stroke[:, 0] <= gap_u[0] + 1e-9) or np.all(stroke[:, 0] >= gap_u[1] - 1e-9)
    # The joins ink the square's edge: the ink's share stays the tones' own.
    assert ink_share(drawing, 2 * (60 * scale) ** 2) == pytest.approx(1.0, rel=0.1)
