"""The pieces of a drawing: rounded corners within the tolerance, hops, the timing grid."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import pandapen as pp
from pandapen.path.segments import Segment, drawing_segments
from pandapen.path.stroke_pieces import DEFAULT_CORNER_TOLERANCE_M

BOARD = pp.Board()


def _distance_to_polyline(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Each point's distance to the nearest chord of the polyline [m]."""
    a, b = polyline[:-1], polyline[1:]
    d = b - a
    t = np.clip(np.einsum("kij,ij->ki", points[:, None] - a[None], d) / (d * d).sum(1), 0, 1)
    nearest = a[None] + t[..., None] * d[None]
    return np.asarray(np.linalg.norm(points[:, None] - nearest, axis=2).min(axis=1))


def _pieces(stroke: np.ndarray, tolerance_m: float) -> list[Segment]:
    drawing = pp.drawing_from_polylines([stroke], "test")
    return drawing_segments(
        BOARD, drawing, lift_m=0.01, pen_speed_m_s=0.05, travel_speed_m_s=0.1,
        corner_deg=15.0, corner_tolerance_m=tolerance_m,
    )  # fmt: skip


def test_gentle_corners_are_rounded_and_sharp_ones_stop() -> None:
    # A polygon of 30 deg turns (a Hershey glyph's curve) with one 150 deg spike.
    angles = np.radians(np.arange(0, 181, 30))
    arc = 0.01 * np.column_stack([np.cos(angles), np.sin(angles)])
    stroke = np.vstack([arc, arc[-1] + [0.005, -0.0005]])
    rounded = [p for p in _pieces(stroke, DEFAULT_CORNER_TOLERANCE_M) if p.pen_down]
    stopped = [p for p in _pieces(stroke, 0.0) if p.pen_down]
    assert len(stopped) == len(stroke) - 1  # a stop at every corner
    assert len(rounded) == 2  # only at the spike


@pytest.mark.parametrize("tolerance_mm", [0.05, 0.2])
def test_the_pen_path_stays_within_the_tolerance_of_the_polyline(tolerance_mm: float) -> None:
    rng = np.random.default_rng(3)
    stroke = np.cumsum(rng.uniform(-0.004, 0.004, (40, 2)), axis=0)
    pieces = _pieces(stroke, tolerance_mm * 1e-3)
    down = [p for p in pieces if p.pen_down]
    points = np.vstack([p.at(np.linspace(0.0, p.length_m, 2000))[0] for p in down])
    uv, height = BOARD.to_board(points)
    np.testing.assert_allclose(height, 0.0, atol=1e-12)
    assert _distance_to_polyline(uv, stroke).max() <= tolerance_mm * 1e-3 + 1e-7
    # And fewer stops than corners where it could round them.
    assert len(down) < len(stroke) - 1


def test_the_timing_grid_is_finer_where_the_path_bends() -> None:
    stroke = np.array(
        [[0.0, 0.0], [0.02, 0.0], [0.02 + 0.02 * math.cos(0.5), 0.02 * math.sin(0.5)]]
    )
    (piece,) = [p for p in _pieces(stroke, DEFAULT_CORNER_TOLERANCE_M) if p.pen_down]
    grid = piece.grid(1e-3)
    assert grid[0] == 0.0
    assert grid[-1] == pytest.approx(piece.length_m, abs=1e-15)
    steps = np.diff(grid)
    assert steps.max() <= 1e-3 + 1e-12
    assert steps.min() < 0.1 * steps.max()  # around the rounded corner
    # A coarse grid (a search's) is refined less: never closer than a quarter of its step.
    coarse = np.diff(piece.grid(4e-3))
    assert coarse.min() >= 0.9e-3  # (the count of points rounds up)
    assert coarse.max() <= 4e-3 + 1e-12


def test_sized_hops_rise_to_their_height_and_the_ends_to_the_lift() -> None:
    strokes = [np.array([[0.0, 0.0], [0.01, 0.0]]), np.array([[0.014, 0.0], [0.02, 0.0]]),
               np.array([[0.08, 0.0], [0.09, 0.0]])]  # fmt: skip
    drawing = pp.drawing_from_polylines(strokes, "test")
    pieces = drawing_segments(
        BOARD, drawing, lift_m=0.01, pen_speed_m_s=0.05, travel_speed_m_s=0.1,
        corner_deg=15.0, touch_band_m=0.001, hop_m=0.002,
    )  # fmt: skip
    heights = [float(BOARD.to_board(p.points)[1].max()) for p in pieces if not p.pen_down]
    lower, *touches_and_hops, lift = heights
    np.testing.assert_allclose([lower, lift], [0.01, 0.01], rtol=1e-12)
    # Each hop: the rise through the band, the curve over, the touch-down through the band.
    touches, rises, hops = touches_and_hops[::3], touches_and_hops[1::3], touches_and_hops[2::3]
    np.testing.assert_allclose(touches, [0.001] * 3, rtol=1e-12)
    np.testing.assert_allclose(rises, [0.001] * 2, rtol=1e-12)
    np.testing.assert_allclose(hops, [0.001 + 0.002, 0.001 + 0.006], rtol=1e-9)  # 4, 60 mm


def test_a_hop_higher_than_the_lift_is_refused() -> None:
    with pytest.raises(pp.InvalidParameterError, match="hop"):
        pp.StrokeTiming(hop_m=0.02)


def test_lower_hops_shorten_the_estimated_drawing() -> None:
    drawing = pp.text_drawing("Sphinx", height_m=0.03)
    timing = pp.StrokeTiming(law="optimal", rate_hz=1000.0)
    lift = pp.estimate_duration(BOARD, drawing, timing)
    sized = pp.estimate_duration(BOARD, drawing, dataclasses.replace(timing, hop_m=0.002))
    assert sized.pen_up_s < 0.9 * lift.pen_up_s
    np.testing.assert_allclose(sized.pen_down_s, lift.pen_down_s, rtol=1e-12)
