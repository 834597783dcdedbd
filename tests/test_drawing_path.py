"""A drawing's pen path: on the board while down, lifts along the normal, rest at the ends."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import pandapen as pp

TILTED = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))
SQUARE_AND_LINE = pp.drawing_from_polylines(
    [
        [(-0.02, -0.02), (0.02, -0.02), (0.02, 0.02), (-0.02, 0.02), (-0.02, -0.02)],
        [(0.03, 0.0), (0.06, 0.0)],
    ]
)


@pytest.fixture(scope="module")
def path() -> pp.PenPath:
    return pp.drawing_path(TILTED, SQUARE_AND_LINE, pp.StrokeTiming(rate_hz=500.0))


def test_pen_down_samples_lie_on_the_strokes_and_the_board(path: pp.PenPath) -> None:
    uv, height = TILTED.to_board(path.position_in_world)
    down = path.pen_down
    np.testing.assert_allclose(height[down], 0.0, atol=1e-15)
    for index, stroke in enumerate(SQUARE_AND_LINE.strokes):
        rows = path.stroke == index
        assert rows.any()
        assert down[rows].all()
        # Every sample is on one of the stroke's segments; the first and last are its ends.
        a, b = stroke[:-1], stroke[1:]
        for point in uv[rows]:
            along = np.clip(np.einsum("ij,ij->i", point - a, b - a) / ((b - a) ** 2).sum(1), 0, 1)
            distance = np.linalg.norm(a + along[:, None] * (b - a) - point, axis=1).min()
            assert distance < 1e-12
        np.testing.assert_allclose(uv[rows][[0, -1]], stroke[[0, -1]], atol=1e-12)
    assert set(np.unique(path.stroke[~down])) == {-1}


def test_hops_follow_their_curve_to_the_lift_midway_and_never_cross_the_board(
    path: pp.PenPath,
) -> None:
    uv, height = TILTED.to_board(path.position_in_world)
    assert height.min() >= -1e-15
    assert height.max() == pytest.approx(0.01, abs=1e-6)  # never above the lift
    np.testing.assert_allclose(height[[0, -1]], 0.01, atol=1e-12)  # starts and ends above
    strokes = SQUARE_AND_LINE.strokes
    for index, (a, b) in enumerate((s[-1], t[0]) for s, t in itertools.pairwise(strokes)):
        jump = float(np.linalg.norm(b - a))
        after = np.flatnonzero(path.stroke == index)[-1]
        mine = np.arange(after + 1, np.flatnonzero(path.stroke == index + 1)[0])
        assert not path.pen_down[mine].any()
        lateral = np.cross(np.append(b - a, 0.0), np.column_stack([uv[mine] - a, 0 * mine]))
        np.testing.assert_allclose(lateral[:, 2] / jump, 0.0, atol=1e-9)  # over the jump
        across = ((uv[mine] - a) @ (b - a)) / jump
        # Every sample lies on the cubic Bezier curve over the jump: at t, across
        # jump (3t^2 - 2t^3) and up 4 lift t (1 - t).
        t = np.linspace(0.0, 1.0, 20_001)
        curve = np.column_stack([jump * t * t * (3.0 - 2.0 * t), 0.04 * t * (1.0 - t)])
        samples = np.column_stack([across, height[mine]])
        nearest = [float(np.linalg.norm(curve - point, axis=1).min()) for point in samples]
        assert max(nearest) < 2e-5
        assert height[mine].max() == pytest.approx(0.01, abs=2e-5)


def test_the_path_is_at_rest_at_both_ends_and_its_velocity_is_its_rate(path: pp.PenPath) -> None:
    np.testing.assert_allclose(path.velocity_in_world[[0, -1]], 0.0, atol=1e-15)
    rate = np.gradient(path.position_in_world, path.dt_s, axis=0)
    # Central differences against the analytic speed profile (quintic ramps), O(dt^2).
    np.testing.assert_allclose(rate[1:-1], path.velocity_in_world[1:-1], atol=2e-3)
    speed = np.linalg.norm(path.velocity_in_world, axis=1)
    assert speed[path.pen_down].max() == pytest.approx(0.05, rel=1e-9)
    assert speed.max() <= 0.1 + 1e-12


def test_sharp_corners_stop_the_pen_and_gentle_bends_do_not() -> None:
    angle = np.linspace(0.0, 2.0 * np.pi, 73)  # 5 degrees a vertex
    circle = pp.drawing_from_polylines([0.03 * np.column_stack([np.cos(angle), np.sin(angle)])])
    smooth = pp.drawing_path(pp.Board(), circle)
    speed = np.linalg.norm(smooth.velocity_in_world, axis=1)[smooth.pen_down]
    assert (speed[len(speed) // 10 : -len(speed) // 10] > 0.049).all()
    square = pp.drawing_path(pp.Board(), SQUARE_AND_LINE)
    uv, _ = pp.Board().to_board(square.position_in_world)
    corner = np.linalg.norm(uv - [0.02, -0.02], axis=1).argmin()
    assert np.linalg.norm(square.velocity_in_world[corner]) < 1e-3
