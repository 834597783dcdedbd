"""The smoothest curve within a tolerance of a polyline: exact ends, held to the tolerance."""

from __future__ import annotations

import numpy as np
from scipy.interpolate import CubicSpline

from pandapen.path.smoothing import smoothest_curve

RADIUS_M = 0.01
TOLERANCE_M = 2.5e-5


def _font_like_arc() -> tuple[np.ndarray, np.ndarray]:
    """A half circle 10 mm across with a vertex every 6 deg, on a 20 um grid as a font's."""
    angle = np.radians(np.arange(0.0, 181.0, 6.0))
    points = np.round(RADIUS_M * np.column_stack([np.cos(angle), np.sin(angle)]) / 2e-5) * 2e-5
    u = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    return u, points


def _curvature_per_m(curve: CubicSpline, u: np.ndarray) -> np.ndarray:
    first, second = curve(u, 1), curve(u, 2)
    cross = first[:, 0] * second[:, 1] - first[:, 1] * second[:, 0]
    return np.asarray(np.abs(cross) / np.linalg.norm(first, axis=1) ** 3)


def test_the_curve_starts_and_ends_on_the_polyline_and_keeps_within_the_tolerance() -> None:
    u, points = _font_like_arc()
    curve = smoothest_curve(u, points, TOLERANCE_M)
    assert curve is not None
    np.testing.assert_allclose(curve(u[[0, -1]]), points[[0, -1]], atol=1e-15)
    along = np.linspace(0.0, 1.0, 9)[1:-1]
    at = np.concatenate([u, (u[:-1, None] + along * np.diff(u)[:, None]).ravel()])
    on_chords = points[:-1, None, :] + along[None, :, None] * np.diff(points, axis=0)[:, None, :]
    held = np.concatenate([points, on_chords.reshape(-1, 2)])
    # At the vertices and along the chords (finer than the fit was held to).
    assert np.linalg.norm(curve(at) - held, axis=1).max() <= 1.05 * TOLERANCE_M


def test_the_curve_bends_as_the_circle_the_font_rounded_where_the_spline_through_it_wiggles() -> (
    None
):
    u, points = _font_like_arc()
    curve = smoothest_curve(u, points, TOLERANCE_M)
    assert curve is not None
    inner = np.linspace(u[3], u[-4], 2000)
    smooth = _curvature_per_m(curve, inner) * RADIUS_M  # 1 on the circle itself
    through = _curvature_per_m(CubicSpline(u, points, bc_type="natural"), inner) * RADIUS_M
    assert np.abs(smooth - 1.0).max() < 0.2
    assert np.abs(through - 1.0).max() > 0.35


def test_a_stroke_of_four_points_keeps_the_spline_through_them() -> None:
    points = np.array([[0.0, 0.0], [0.01, 0.0], [0.02, 0.001], [0.03, 0.003]])
    u = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    assert smoothest_curve(u, points, TOLERANCE_M) is None


def test_a_wider_tolerance_smooths_more_and_one_no_curve_keeps_gives_none() -> None:
    u, points = _font_like_arc()
    tight, wide = smoothest_curve(u, points, 2e-5), smoothest_curve(u, points, 1e-4)
    assert tight is not None
    assert wide is not None
    assert np.linalg.norm(wide(u) - points, axis=1).max() <= 1e-4
    inner = np.linspace(u[3], u[-4], 2000)
    spread = [np.ptp(_curvature_per_m(c, inner)) for c in (tight, wide)]
    assert spread[1] < spread[0]
    # The arc bows off its chords by 14 um at their middles: no curve keeps within 1e-8.
    assert smoothest_curve(u, points, 1e-8) is None


def test_the_same_shape_elsewhere_gets_the_same_curve_moved_there() -> None:
    u, points = _font_like_arc()
    flat = np.column_stack([points, np.zeros(len(points))])
    turn = np.array([[0.0, -0.6, 0.8], [1.0, 0.0, 0.0], [0.0, 0.8, 0.6]])  # a rotation
    moved = flat @ turn.T + np.array([0.5, 0.1, 0.45])
    here, there = smoothest_curve(u, flat, TOLERANCE_M), smoothest_curve(u, moved, TOLERANCE_M)
    assert here is not None
    assert there is not None
    at = np.linspace(0.0, u[-1], 500)
    np.testing.assert_allclose(there(at), here(at) @ turn.T + [0.5, 0.1, 0.45], atol=1e-9)
