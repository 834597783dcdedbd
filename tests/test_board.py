"""The board: its axes, the pen's orientation on it, and the fit to touched points."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp


def test_the_seed_board_has_right_along_minus_y_and_the_seed_pen_orientation(
    model: pp.PenModel,
) -> None:
    board = pp.Board()
    np.testing.assert_allclose(board.right_in_world, [0.0, -1.0, 0.0], atol=1e-15)
    # right = up x normal: the right of someone at the robot facing the board (+x).
    np.testing.assert_allclose(
        board.right_in_world, np.cross(board.up_in_world, board.normal_in_world), atol=1e-15
    )
    _, rotation = model.pen_tip_pose(model.seed_start())
    np.testing.assert_allclose(board.pen_rotation(0.0), rotation, atol=1e-12)


def test_up_is_made_perpendicular_to_the_normal_and_rolls_turn_about_the_pen() -> None:
    board = pp.Board((0.5, 0.0, 0.4), (-1.0, 0.0, 1.0), (0.0, 0.0, 1.0))
    np.testing.assert_allclose(board.normal_in_world, np.array([-1.0, 0.0, 1.0]) / np.sqrt(2))
    np.testing.assert_allclose(board.up_in_world, np.array([1.0, 0.0, 1.0]) / np.sqrt(2))
    for roll in (0.0, 0.7, -2.0):
        rotation = board.pen_rotation(roll)
        np.testing.assert_allclose(rotation.T @ rotation, np.eye(3), atol=1e-15)
        assert np.linalg.det(rotation) == pytest.approx(1.0)
        np.testing.assert_allclose(rotation[:, 2], -board.normal_in_world, atol=1e-15)
    turned = board.pen_rotation(0.0).T @ board.pen_rotation(0.7)
    np.testing.assert_allclose(
        turned[:2, :2], [[np.cos(0.7), -np.sin(0.7)], [np.sin(0.7), np.cos(0.7)]]
    )


def test_board_coordinates_round_trip(rng: np.random.Generator) -> None:
    board = pp.Board((0.5, 0.2, 0.4), (-1.0, 0.3, 0.8), (0.2, 0.1, 1.0))
    uv = rng.uniform(-0.2, 0.2, (50, 2))
    height = rng.uniform(0.0, 0.02, 50)
    back, back_height = board.to_board(board.to_world(uv, height))
    np.testing.assert_allclose(back, uv, atol=1e-15)
    np.testing.assert_allclose(back_height, height, atol=1e-15)


@pytest.mark.parametrize(
    ("normal", "up", "name"),
    [
        ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), "board_normal"),
        ((0.0, 0.0, 2.0), (0.0, 0.0, 1.0), "board_up"),
    ],
)
def test_a_zero_normal_or_up_along_the_normal_is_refused(
    normal: tuple[float, ...], up: tuple[float, ...], name: str
) -> None:
    with pytest.raises(pp.InvalidParameterError) as error:
        pp.Board((0.6, 0.0, 0.5), normal, up)
    assert error.value.name == name


def test_three_points_define_the_board_and_more_are_fitted(rng: np.random.Generator) -> None:
    truth = pp.Board((0.55, -0.1, 0.45), (-0.8, 0.2, 0.6), (0.6, 0.0, 0.8))
    uv = np.array([[0.0, 0.0], [0.3, 0.0], [0.1, 0.2], [-0.1, 0.15], [0.25, 0.3], [0.05, 0.1]])
    exact = pp.board_from_points(truth.to_world(uv[:3]))
    for name in ("normal_in_world", "up_in_world", "right_in_world"):
        np.testing.assert_allclose(getattr(exact.board, name), getattr(truth, name), atol=1e-12)
    assert exact.residual_m < 1e-12
    # The plate spans the touched points: its origin at their bounding rectangle's centre.
    np.testing.assert_allclose(
        exact.board.origin_in_world, truth.to_world(np.array([0.15, 0.1])), atol=1e-12
    )
    assert exact.board.size_m == pytest.approx((0.3, 0.2), abs=1e-12)
    sized = pp.board_from_points(truth.to_world(uv[:3]), (0.8, 0.6))
    assert sized.board.size_m == (0.8, 0.6)
    np.testing.assert_allclose(sized.board.origin_in_world, exact.board.origin_in_world)
    noise = rng.normal(0.0, 1e-4, len(uv))
    fit = pp.board_from_points(truth.to_world(uv, noise))
    assert fit.points == len(uv)
    assert 1e-5 < fit.residual_m < 1e-3
    angle = np.arccos(np.clip(fit.board.normal_in_world @ truth.normal_in_world, -1, 1))
    assert angle < 2e-3
    _, heights = fit.board.to_board(truth.to_world(uv, noise))
    np.testing.assert_allclose(np.abs(heights).max(), fit.residual_m, rtol=1e-9)


def test_corners_touched_in_order_give_the_board_and_its_size() -> None:
    # A whiteboard's corners, bottom left, bottom right, top right: the plate is theirs.
    corners = [[0.6, 0.3, 0.3], [0.6, -0.3, 0.3], [0.6, -0.3, 0.7], [0.6, 0.3, 0.7]]
    board = pp.board_from_points(corners).board
    np.testing.assert_allclose(board.origin_in_world, [0.6, 0.0, 0.5], atol=1e-12)
    np.testing.assert_allclose(board.normal_in_world, [-1.0, 0.0, 0.0], atol=1e-12)
    assert board.size_m == pytest.approx((0.6, 0.4), abs=1e-12)


def test_points_that_do_not_say_the_board_s_size_need_it_given() -> None:
    close = [[0.6, 0.0, 0.5], [0.6, -0.1, 0.5], [0.6, -0.1, 0.505]]
    with pytest.raises(pp.InvalidParameterError, match="board's size"):
        pp.board_from_points(close)
    assert pp.board_from_points(close, (0.3, 0.2)).board.size_m == (0.3, 0.2)


def test_collinear_or_too_few_points_are_refused() -> None:
    with pytest.raises(pp.InvalidParameterError, match="collinear"):
        pp.board_from_points([[0.5, 0.0, 0.4], [0.5, 0.1, 0.4], [0.5, 0.3, 0.4]])
    with pytest.raises(pp.InvalidParameterError, match="three"):
        pp.board_from_points([[0.5, 0.0, 0.4], [0.5, 0.1, 0.4]])
