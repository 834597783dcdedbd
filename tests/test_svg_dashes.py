"""A dashed stroke is drawn as its dashes, laid along each subpath as a browser lays them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from pandapen.drawing.svg import read_svg_ink
from pandapen.drawing.svg_dashes import MAX_DASHES, dashed
from pandapen_cli.main import cli
from svg_files import write_svg


def lengths(lines: list[np.ndarray]) -> list[float]:
    return [float(np.linalg.norm(np.diff(x, axis=0), axis=1).sum()) for x in lines]


def svg(tmp_path: Path, body: str) -> Path:
    return write_svg(tmp_path, body, name="dashes.svg")


def test_dashes_on_a_line_start_and_end_where_the_pattern_says() -> None:
    line = np.array([(0.0, 0.0), (20.0, 0.0)])
    dashes = dashed([line], (4.0, 2.0), 1.0)  # on 4, off 2, shifted 1 into the pattern
    starts = [float(x[0, 0]) for x in dashes]
    ends = [float(x[-1, 0]) for x in dashes]
    np.testing.assert_allclose(starts, [0.0, 5.0, 11.0, 17.0], atol=1e-12)
    np.testing.assert_allclose(ends, [3.0, 9.0, 15.0, 20.0], atol=1e-12)


def test_a_dash_across_a_corner_keeps_the_corner_and_the_ink_is_the_patterns_share() -> None:
    square = np.array([(0, 0), (10, 0), (10, 10), (0, 10), (0, 0)], dtype=float)
    dashes = dashed([square], (3.0, 1.0), 0.0)  # 40 long: ten periods of 3 on, 1 off
    assert sum(lengths(dashes)) == pytest.approx(30.0, abs=1e-12)
    corner = next(x for x in dashes if x[0, 0] < 10.0 < x[-1, 1] + 10.0 and len(x) == 3)
    np.testing.assert_allclose(corner[1], [10.0, 0.0])
    for dash in dashes:  # every dash lies on the square's edges
        assert np.all((np.isclose(dash, 0.0) | np.isclose(dash, 10.0)).any(axis=1))


def test_dashes_of_no_length_are_points_and_a_closed_path_gets_no_dot_twice() -> None:
    line = np.array([(0.0, 0.0), (10.0, 0.0)])
    points = dashed([line], (0.0, 2.5), 0.0)
    assert all(len(x) == 1 for x in points)
    np.testing.assert_allclose([x[0, 0] for x in points], [0.0, 2.5, 5.0, 7.5, 10.0])
    ring = np.array([(0, 0), (5, 0), (5, 5), (0, 5), (0, 0)], dtype=float)
    assert len(dashed([ring], (0.0, 2.0), 0.0)) == 10  # 20 long: 0, 2, ..., 18; not 20 again


def test_a_pattern_too_fine_to_draw_leaves_the_stroke_solid() -> None:
    line = np.array([(0.0, 0.0), (1.0, 0.0)])
    fine = 1.0 / MAX_DASHES
    assert len(dashed([line], (0.25 * fine, 0.25 * fine), 0.0)) == 1


def test_an_svg_dash_pattern_scales_with_its_transform_and_an_odd_one_repeats(
    tmp_path: Path,
) -> None:
    body = (
        '<g transform="scale(2)"><path d="M5 10h40" stroke="black" stroke-dasharray="4 2" '
        'stroke-dashoffset="1"/></g>'
        '<path d="M10 60h80" stroke="black" style="stroke-dasharray: 5"/>'
    )
    ink = read_svg_ink(svg(tmp_path, body))
    top = [x for x in ink.polylines if x[0, 1] == pytest.approx(20.0)]
    np.testing.assert_allclose([x[0, 0] for x in top], [10, 20, 32, 44, 56, 68, 80], atol=1e-9)
    np.testing.assert_allclose(lengths(top), [6] + [8] * 6, atol=1e-9)
    low = [x for x in ink.polylines if x[0, 1] == pytest.approx(60.0)]
    np.testing.assert_allclose(lengths(low), [5.0] * 8, atol=1e-9)  # "5" is 5 on, 5 off


def test_round_capped_dashes_of_no_length_are_dots_and_butt_caps_show_nothing(
    tmp_path: Path,
) -> None:
    dotted = '<path d="M10 50h80" stroke="black" stroke-width="2" stroke-dasharray="0 10" '
    ink = read_svg_ink(svg(tmp_path, dotted + 'stroke-linecap="round"/>'), dot_length=0.5)
    assert ink.dots == 9
    np.testing.assert_allclose(
        sorted(x.mean(axis=0)[0] for x in ink.polylines), np.arange(10.0, 91.0, 10.0)
    )  # fmt: skip
    with pytest.raises(Exception, match="visible"):
        read_svg_ink(svg(tmp_path, dotted + "/>"))


@pytest.mark.parametrize("pattern", ["none", "0 0", "4 -2", "10% 5", "4 x"])
def test_a_pattern_a_browser_would_not_dash_leaves_the_stroke_solid(
    tmp_path: Path, pattern: str
) -> None:
    body = f'<path d="M10 50h80" stroke="black" stroke-dasharray="{pattern}"/>'
    ink = read_svg_ink(svg(tmp_path, body))
    assert len(ink.polylines) == 1
    assert lengths(list(ink.polylines)) == pytest.approx([80.0])


def test_a_dashed_outline_leaves_its_fill_whole(tmp_path: Path) -> None:
    body = '<rect x="20" y="20" width="40" height="40" fill="black" stroke="black" '
    solid = read_svg_ink(svg(tmp_path, body + "/>"))
    dashes = read_svg_ink(svg(tmp_path, body + 'stroke-dasharray="6 4"/>'))
    assert len(dashes.polylines) == 16  # the 160 long outline in 16 dashes of 6; no fill
    assert sum(lengths(list(dashes.polylines))) == pytest.approx(96.0)
    assert solid.outlines == dashes.outlines


def test_draw_says_the_dashes_and_solid_dashes_draws_one_line(tmp_path: Path) -> None:
    source = svg(tmp_path, '<path d="M10 50h80" stroke="black" stroke-dasharray="8 2"/>')
    dashes = CliRunner().invoke(cli, ["draw", str(source), "--preview"])
    assert dashes.exit_code == 0, dashes.output
    assert "1 dashed stroke drawn as dashes" in dashes.output
    assert "preview of dashes.svg (nothing planned, nothing written): 8 strokes" in dashes.output
    solid = CliRunner().invoke(cli, ["draw", str(source), "--preview", "--solid-dashes"])
    assert solid.exit_code == 0, solid.output
    assert "dashed" not in solid.output
    assert "written): 1 stroke," in solid.output
