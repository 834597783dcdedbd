"""What shapes cover: fill rules against closed forms, occlusion in paint order, clips."""

from __future__ import annotations

import math

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

from pandapen.drawing.regions import Painted, fill_area, visible_parts  # noqa: E402


def circle(radius: float, count: int = 720, clockwise: bool = False) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * math.pi, count + 1)
    points = np.c_[radius * np.cos(t), radius * np.sin(t)]
    return np.asarray(points[::-1] if clockwise else points, dtype=np.float64)


def polygon_area(radius: float, count: int = 720) -> float:
    return 0.5 * count * radius**2 * math.sin(2.0 * math.pi / count)


def test_fill_rules_enclose_what_svg_says() -> None:
    outer, inner = circle(10.0), circle(4.0)
    disc, hole = polygon_area(10.0), polygon_area(4.0)
    assert fill_area([outer, inner], "nonzero").area == pytest.approx(disc, rel=1e-9)
    assert fill_area([outer, inner], "evenodd").area == pytest.approx(disc - hole, rel=1e-9)
    reversed_inner = circle(4.0, clockwise=True)
    assert fill_area([outer, reversed_inner], "nonzero").area == pytest.approx(disc - hole)
    # Two overlapping squares wound the same way: nonzero fills the overlap, evenodd not.
    a = np.array([(0, 0), (10, 0), (10, 10), (0, 10), (0, 0)], dtype=float)
    b = a + 5.0
    assert fill_area([a, b], "nonzero").area == pytest.approx(175.0)
    assert fill_area([a, b], "evenodd").area == pytest.approx(150.0)


def shape(subpaths: list[np.ndarray], **paint: object) -> Painted:
    values: dict[str, object] = {
        "fill_rule": "nonzero", "stroke_ink": False, "fill_ink": False, "stroke_covers": False,
        "fill_covers": False, "stroke_width": 1.0,
    }  # fmt: skip
    values.update(paint)
    return Painted(tuple(subpaths), **values)  # type: ignore[arg-type]


LINE = np.array([(-20.0, 0.0), (20.0, 0.0)])
SQUARE = np.array([(-5, -5), (5, -5), (5, 5), (-5, 5), (-5, -5)], dtype=float)


def test_a_later_fill_hides_the_stroke_beneath_it_and_no_occlusion_keeps_it() -> None:
    painted = [shape([LINE], stroke_ink=True), shape([SQUARE], fill_covers=True)]  # white
    line, _ = visible_parts(painted)
    assert len(line.lines) == 2
    kept = sum(float(np.linalg.norm(np.diff(x, axis=0), axis=1).sum()) for x in line.lines)
    assert kept == pytest.approx(30.0)
    assert all(np.abs(x[:, 0]).min() >= 5.0 - 1e-9 for x in line.lines)
    whole, _ = visible_parts(painted, occlusion=False)
    assert len(whole.lines) == 1


def test_an_earlier_fill_hides_nothing_painted_after_it() -> None:
    painted = [shape([SQUARE], fill_ink=True, fill_covers=True), shape([LINE], stroke_ink=True)]
    square, line = visible_parts(painted)
    assert len(line.lines) == 1
    assert square.region.area == pytest.approx(100.0)


def test_strokes_of_one_colour_never_cut_each_other_one_of_another_does() -> None:
    across = np.array([(0.0, -20.0), (0.0, 20.0)])
    same = [shape([LINE], stroke_ink=True), shape([across], stroke_ink=True, stroke_covers=True)]
    assert len(visible_parts(same)[0].lines) == 1
    other = [
        shape([LINE], stroke_ink=True, stroke_colour="#0000ff"),
        shape([across], stroke_ink=True, stroke_covers=True, stroke_width=2.0),
    ]
    cut = visible_parts(other)[0].lines
    assert len(cut) == 2
    assert min(np.abs(x[:, 0]).min() for x in cut) == pytest.approx(1.0)  # half the width


def test_a_clip_limits_what_a_fill_shows() -> None:
    clip = shapely.box(0, 0, 10, 10)
    (part,) = visible_parts([shape([SQUARE], fill_ink=True, clip=clip)])
    assert part.region.area == pytest.approx(25.0)
    assert sum(len(edge) for edge in part.edges) >= 2
    for edge in part.edges:
        assert clip.buffer(1e-9).covers(shapely.LineString(edge))


def test_a_star_crossing_itself_is_filled_by_its_rule() -> None:
    # A five-pointed star drawn as one path: its pentagon is wound twice.
    angles = np.arange(5) * 4.0 * math.pi / 5.0
    star = np.c_[np.cos(angles), np.sin(angles)] * 10.0
    star = np.vstack([star, star[:1]])
    nonzero, evenodd = fill_area([star], "nonzero"), fill_area([star], "evenodd")
    pentagon = nonzero.area - evenodd.area
    # The inner pentagon's circumradius is R sin(18 deg) / sin(54 deg) for R = 10.
    r = 10.0 * math.sin(math.radians(18.0)) / math.sin(math.radians(54.0))
    assert pentagon == pytest.approx(2.5 * r * r * math.sin(math.radians(72.0)), rel=1e-9)
