"""Hatching a region: lines at the asked spacing, inside it, covering it, joined back and forth."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

shapely = pytest.importorskip("shapely")

from pandapen.drawing.hatching import hatch, outline  # noqa: E402

PEN = 0.5


def rows_of(lines: list[np.ndarray], angle_rad: float) -> np.ndarray:
    """The distinct offsets of the hatch lines across their direction."""
    normal = np.array([-math.sin(angle_rad), math.cos(angle_rad)])
    offsets = np.concatenate([line @ normal for line in lines])
    return np.unique(np.round(offsets, 6))


@pytest.mark.parametrize("degrees", [0.0, 30.0, 45.0, 90.0, 137.0])
def test_hatch_lines_are_the_asked_spacing_apart(degrees: float) -> None:
    region = shapely.Point(0.0, 0.0).buffer(20.0, 64).difference(shapely.Point(3, 2).buffer(6.0))
    angle = math.radians(degrees)
    gaps = np.diff(rows_of(hatch(region, PEN, angle), angle))
    np.testing.assert_allclose(gaps, PEN, rtol=0.05)


@pytest.mark.parametrize(
    "region",
    [
        shapely.box(0, 0, 30, 12),
        shapely.Point(0, 0).buffer(10.0).difference(shapely.Point(2, 0).buffer(4.0)),
        shapely.Polygon([(0, 0), (30, 0), (30, 20), (15, 5), (0, 20)]),  # a notch: two arms
    ],
    ids=["rectangle", "ring", "notched"],
)
def test_the_ink_at_the_pen_s_width_covers_the_region_and_stays_inside(region: Any) -> None:
    lines = hatch(region, PEN) + outline(region)
    ink = shapely.MultiLineString([shapely.LineString(line) for line in lines]).buffer(PEN / 2)
    assert ink.intersection(region).area >= 0.95 * region.area
    outside = ink.difference(region.buffer(PEN / 2)).area
    assert outside <= 0.02 * ink.area
    for line in hatch(region, PEN):  # every hatch stroke, its joins too, inside the region
        assert region.buffer(0.05 * PEN).covers(shapely.LineString(line))


def test_a_convex_region_is_one_stroke_and_a_ring_a_few() -> None:
    assert len(hatch(shapely.box(0, 0, 30, 12), PEN, 0.3)) == 1
    ring = shapely.Point(0, 0).buffer(10.0).difference(shapely.Point(0, 0).buffer(4.0))
    count = len(hatch(ring, PEN))
    rows = len(rows_of(hatch(ring, PEN), math.radians(45.0)))
    assert 2 <= count <= 10 < rows  # the pen lifts where the hole splits the rows, not per row


def test_crosshatching_adds_the_lines_at_right_angles() -> None:
    square = shapely.box(0, 0, 10, 10)
    one = hatch(square, PEN, 0.0)
    both = hatch(square, PEN, 0.0, cross=True)
    assert len(both) == 2
    np.testing.assert_allclose(np.diff(rows_of(both[1:], math.pi / 2)), PEN, rtol=0.05)
    length = sum(float(np.linalg.norm(np.diff(x, axis=0), axis=1).sum()) for x in one)
    assert length == pytest.approx(10.0 * 10.0 / PEN, rel=0.15)  # area over spacing, with joins


def test_nothing_to_hatch_gives_no_lines() -> None:
    assert hatch(shapely.Polygon(), PEN) == []
    assert hatch(shapely.box(0, 0, 1, 1), 0.0) == []


def test_a_pen_or_spacing_no_pen_draws_is_refused_with_its_range(tmp_path: Path) -> None:
    import pandapen as pp

    svg = tmp_path / "square.svg"
    svg.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10" viewBox="0 0 10 10">'
        '<rect x="1" y="1" width="8" height="8"/></svg>'
    )
    for bad in ({"hatch_spacing_m": 1e-6}, {"pen_width_m": 0.2}):
        with pytest.raises(pp.InvalidParameterError, match=r"5e-05 to 0\.05 m"):
            pp.svg_drawing(svg, fills="hatch", **bad)  # type: ignore[arg-type]
