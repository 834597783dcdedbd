"""A hop between two strokes: one smooth curve off the normal and onto it, sized to its jump."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp
from pandapen.path.hops import HOP_SHORTEST, hop_curves, hop_height_m

BOARD = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))  # tilted 45 deg


@pytest.mark.parametrize(
    ("jump_mm", "band_mm", "hop_mm", "height_mm"),
    [
        (5.0, 0.0, 2.0, 2.0),  # a short jump: the least clearance
        (50.0, 0.0, 2.0, 5.0),  # a long one: a tenth of it
        (50.0, 3.0, 2.0, 8.0),  # over the band where the board may be
        (200.0, 0.0, 2.0, 10.0),  # never above the lift
        (5.0, 0.0, 0.0, 10.0),  # 0: the lift, whatever the jump
    ],
)
def test_a_hop_sized_to_its_jump_rises_the_band_and_its_clearance(
    jump_mm: float, band_mm: float, hop_mm: float, height_mm: float
) -> None:
    height = hop_height_m(jump_mm * 1e-3, 0.01, band_mm * 1e-3, hop_mm * 1e-3)
    np.testing.assert_allclose(height, height_mm * 1e-3, rtol=1e-12)


def _curvature_per_m(points: np.ndarray) -> np.ndarray:
    """Each inner point's curvature: one over the radius of the circle through it and its
    two neighbours [1/m]."""
    a, b, c = points[:-2], points[1:-1], points[2:]
    cross = np.linalg.norm(np.cross(b - a, c - b), axis=1)
    sides = np.prod([np.linalg.norm(x - y, axis=1) for x, y in ((b, a), (c, b), (c, a))], axis=0)
    return np.asarray(2.0 * cross / sides)


@pytest.mark.parametrize("touch_m", [0.0, 0.001])
def test_a_hop_leaves_and_lands_along_the_normal_and_never_rises_above_its_height(
    touch_m: float,
) -> None:
    start, end = np.array([0.01, 0.02]), np.array([0.05, -0.01])
    *rise, curve = hop_curves(BOARD, start, end, 0.01, touch_m)
    uv, height = BOARD.to_board(curve)
    at_start = BOARD.to_world(start[None, :], np.array([touch_m]))[0]
    np.testing.assert_allclose(curve[0], at_start, atol=1e-12)
    np.testing.assert_allclose(uv[-1], end, atol=1e-12)
    np.testing.assert_allclose(height[-1], touch_m, atol=1e-12)
    np.testing.assert_allclose(height.max(), 0.01, rtol=1e-3)
    assert height.max() <= 0.01 + 1e-12
    assert height.min() >= touch_m - 1e-12
    # With a band, the pen first rises straight through it and stops at its top.
    assert len(rise) == (1 if touch_m > 0.0 else 0)
    for line in rise:
        line_uv, line_height = BOARD.to_board(line)
        np.testing.assert_allclose(line_uv, np.broadcast_to(start, line_uv.shape), atol=1e-12)
        np.testing.assert_allclose(line_height[[0, -1]], [0.0, touch_m], atol=1e-12)
    # It leaves and lands along the normal: the first and last steps' sideways share.
    steps = np.diff(curve, axis=0)
    for step in (steps[0], steps[-1]):
        along = abs(float(step @ BOARD.normal_in_world)) / float(np.linalg.norm(step))
        assert along > 0.99


def test_a_hop_bends_at_its_top_as_its_bezier_curve_does() -> None:
    # Jump d, height h: control points h / 0.75 up the normals; at the top the curve's
    # velocity is 1.5 d and its acceleration 6 h / 0.75 along the normal, so its curvature
    # is (8 / 3) (h / 0.75) / d^2.
    jump, height = 0.03, 0.006
    (curve,) = hop_curves(BOARD, np.zeros(2), np.array([jump, 0.0]), height)
    top = int(np.argmax(BOARD.to_board(curve)[1]))
    kappa = _curvature_per_m(curve[top - 1 : top + 2])[0]
    np.testing.assert_allclose(kappa, 8.0 / 3.0 * (height / 0.75) / jump**2, rtol=1e-2)


def test_a_jump_shorter_than_its_share_of_the_lift_goes_up_across_and_down() -> None:
    start = np.array([0.0, 0.0])
    short = hop_curves(BOARD, start, np.array([0.5 * HOP_SHORTEST * 0.01, 0.0]), 0.01)
    assert len(short) == 3
    assert len(hop_curves(BOARD, start, start, 0.01)) == 2  # no jump: up and down
