"""The moves to and from a drawing: planned from the rest pose, checked like the drawing."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp
from pandapen.checks.move import check_move
from pandapen.planning.approach import READY_POSE_RAD, plan_approach
from pandapen.planning.joint_moves import joint_move
from pandapen.robot.limits import published_limits

BOARD = pp.Board((0.5, 0.1, 0.45), normal_in_world=(-1, 0, 1), up_in_world=(1, 0, 1))
"""The README's board, tilted 45 degrees."""


@pytest.fixture(scope="module")
def fr3_plan() -> pp.Plan:
    timing = pp.StrokeTiming(rate_hz=1000.0)
    return pp.plan_drawing(pp.text_drawing("Hi", height_m=0.03), BOARD, timing, robot="fr3")


def test_the_moves_join_the_rest_pose_and_the_drawing_at_rest(fr3_plan: pp.Plan) -> None:
    approach, retreat = fr3_plan.approach, fr3_plan.retreat
    assert approach is not None
    assert retreat is not None
    q = fr3_plan.trace.q_rad
    np.testing.assert_array_equal(approach.q_rad[0], READY_POSE_RAD)
    np.testing.assert_allclose(approach.q_rad[-1], q[0], atol=1e-9)
    np.testing.assert_allclose(retreat.q_rad[0], q[-1], atol=1e-9)
    np.testing.assert_array_equal(retreat.q_rad[-1], READY_POSE_RAD)
    for move in (approach, retreat):
        assert move.feasible, move.first_failure
        step = np.diff(move.q_rad, axis=0) * 1000.0
        np.testing.assert_allclose(step[[0, -1]], 0.0, atol=1e-3)  # at rest at both ends
    assert fr3_plan.feasible


def test_the_approach_ends_straight_down_the_normal_from_the_hover_height(
    fr3_plan: pp.Plan,
) -> None:
    approach = fr3_plan.approach
    assert approach is not None
    free = pp.load_model(robot="fr3", locked_joints={})
    tips = free.pen_tip_positions(approach.q_rad[approach.line_start :])
    uv, height = BOARD.to_board(tips)
    # From 50 mm above the first stroke's start down to the lift height, on its normal.
    np.testing.assert_allclose(height[0], 0.05, atol=1e-9)
    np.testing.assert_allclose(height[-1], 0.01, atol=1e-9)
    np.testing.assert_allclose(uv, np.broadcast_to(uv[-1], uv.shape), atol=1e-9)
    assert (np.diff(height) <= 1e-12).all()
    # The pen's tip is in front of the board all along the approach.
    _, whole = BOARD.to_board(free.pen_tip_positions(approach.q_rad))
    assert whole.min() >= 0.01 - 1e-9


def test_the_joint_motion_keeps_every_limit_on_one_straight_line() -> None:
    free = pp.load_model(locked_joints={})
    goal = np.array([0.9, -0.2, -0.6, -2.2, -1.0, 2.4, -0.5])
    q = joint_move(free, READY_POSE_RAD, goal, speed_factor=0.5, rate_hz=1000.0)
    np.testing.assert_array_equal(q[0], READY_POSE_RAD)
    np.testing.assert_array_equal(q[-1], goal)
    # Every joint on the straight line between the two (ruckig's phase synchronisation).
    share = (q - q[0]) / (goal - q[0])
    np.testing.assert_allclose(share, np.broadcast_to(share[:, :1], share.shape), atol=1e-12)
    report = check_move(free, np.arange(len(q)) / 1000.0, q, None)
    assert report.violations == ()
    limits = published_limits("panda")
    velocity = np.abs(np.diff(q, axis=0)).max(axis=0) * 1000.0
    assert (velocity <= 0.5 * limits.qd_max_rad_s + 1e-6).all()


def test_a_move_whose_pen_tip_passes_behind_the_board_is_caught() -> None:
    # The pen straight into the seed's board and out again: the tip goes 20 mm behind its
    # surface over the plate, which no body collision sees (the pen's capsule stops 12 mm
    # short of its tip).
    model = pp.load_model()
    free = pp.load_model(locked_joints={})
    board = pp.Board()
    q0 = model.seed_start()
    depth = 0.02 * np.sin(np.linspace(0.0, np.pi, 201)) ** 2
    line = pp.PenPath(
        t_s=np.linspace(0.0, 20.0, 201),
        position_in_world=np.column_stack([0.6735 + depth, np.zeros(201), np.full(201, 0.8195)]),
        velocity_in_world=np.zeros((201, 3)),
        acceleration_in_world=np.zeros((201, 3)),
        rotation_in_world=model.pen_tip_pose(q0)[1],
        pen_down=np.zeros(201, dtype=bool),
        stroke=np.full(201, -1),
        board=pp.Board((0.6735, 0.0, 0.7195), (-1, 0, 0), (0, 0, 1), (0.6, 0.4)),
        contact=np.zeros(201),
    )
    q = pp.track(model, line, q_start=q0).q_rad
    report = check_move(free, line.t_s, q, board)
    assert not report.feasible
    assert report.first_failure_kind == "board collision"
    assert report.collisions is not None
    hit = report.collisions.first_collision
    assert hit is not None
    assert hit.pair == ("pen tip", "board")
    assert report.first_failure is not None
    assert "mm deep" in report.first_failure


def test_an_approach_from_beside_the_board_meets_the_normal_higher_or_says_what_collides(
    fr3_plan: pp.Plan,
) -> None:
    # A rest pose from which the direct joint motion takes the pen's tip behind the board
    # (found by a seeded search): the approach then comes straight down the normal from
    # higher up, or, if that collides too, says which body and how deep.
    free = pp.load_model(robot="fr3", locked_joints={})
    q0 = fr3_plan.trace.q_rad[0]
    rng = np.random.default_rng(1)
    for _ in range(300):
        rest = np.clip(
            q0 + rng.normal(0.0, 0.8, 7), free.lower_limits_rad + 0.1, free.upper_limits_rad - 0.1
        )
        _, start_height = BOARD.to_board(free.pen_tip_positions(rest[None]))
        if start_height[0] < 0.05:
            continue
        direct = joint_move(free, rest, q0, speed_factor=0.5, rate_hz=200.0)
        report = check_move(free, np.arange(len(direct)) / 200.0, direct, BOARD)
        hit = None if report.collisions is None else report.collisions.first_collision
        if hit is not None and hit.pair == ("pen tip", "board"):
            break
    else:
        pytest.fail("no rest pose whose direct motion takes the pen behind the board")
    approach = plan_approach(fr3_plan.model, rest, q0, BOARD, lift_m=0.01, rate_hz=200.0)
    if approach.feasible:
        _, height = BOARD.to_board(free.pen_tip_positions(approach.q_rad))
        assert height.min() > 0.0
    else:
        assert approach.first_failure is not None
        assert "collision" in approach.first_failure
        assert "mm deep" in approach.first_failure


def test_the_plan_without_moves_has_none(fr3_plan: pp.Plan) -> None:
    timing = pp.StrokeTiming(rate_hz=50.0)
    plan = pp.plan_drawing(pp.text_drawing("i", height_m=0.02), BOARD, timing, from_rad=None)
    assert plan.moves == ()
    assert plan.feasible == plan.feasibility.feasible
    with pytest.raises(pp.InvalidParameterError, match="lift height"):
        pp.plan_drawing(pp.text_drawing("i", height_m=0.02), BOARD, timing, hover_m=0.005)
