"""Moves that find their way: the planner's path keeps clear where a straight one collides."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import pandapen as pp
from pandapen.checks.clearance import Scene
from pandapen.errors import InfeasibleError
from pandapen.planning.approach import READY_POSE_RAD, joined_move, plan_approach, plan_retreat
from pandapen.planning.free_space import EDGE_RESOLUTION_RAD, MIN_MARGIN_M, free_path
from pandapen.planning.pen_lines import departure
from pandapen.tracking.start import solve_start

pytest.importorskip("ompl")

SIM_START_RAD = np.array([0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785])
"""franky-sim's start pose: the arm upright, its wrist near the seed's vertical board."""
BOARD = pp.Board()
"""The seed's vertical board in front of the robot."""


@pytest.fixture(scope="module")
def free() -> pp.PenModel:
    return pp.load_model(robot="fr3", locked_joints={})


@pytest.fixture(scope="module")
def drawing_start(free: pp.PenModel) -> np.ndarray:
    """Where "HI" on the seed's board starts for the FR3: the pen 10 mm off the board."""
    timing = pp.StrokeTiming(rate_hz=1000.0)
    plan = pp.plan_drawing(pp.text_drawing("HI", height_m=0.04), BOARD, timing, robot="fr3")
    return np.asarray(plan.trace.q_rad[0])


def edge_clearances(scene: Scene, waypoints: np.ndarray) -> np.ndarray:
    """The scene's clearance every half edge step along the straight lines between waypoints."""
    found = []
    for a, b in itertools.pairwise(waypoints):
        steps = int(np.ceil(np.abs(b - a).max() / (0.5 * EDGE_RESOLUTION_RAD))) + 1
        found += [scene.clearance_m(a + s * (b - a)) for s in np.linspace(0.0, 1.0, steps)]
    return np.array(found)


def test_the_straight_approach_from_the_simulators_start_pose_hits_the_board(
    free: pp.PenModel, drawing_start: np.ndarray
) -> None:
    # The case a new user met: the straight routes all collide; the planned one does not.
    lift = SIM_START_RAD[None, :]
    straight = joined_move(
        "approach", free, lift, drawing_start[None, :], BOARD, speed_factor=0.5,
        rate_hz=1000.0, floor_z_m=0.0,
    )  # fmt: skip
    assert not straight.feasible
    assert straight.report.first_failure_kind == "board collision"
    move = plan_approach(free, SIM_START_RAD, drawing_start, BOARD, lift_m=0.01)
    assert move.feasible, move.first_failure
    np.testing.assert_array_equal(move.q_rad[0], SIM_START_RAD)
    np.testing.assert_allclose(move.q_rad[-1], drawing_start, atol=1e-9)
    # An independent check of the whole timed move: nothing closer than the ends allow.
    scene = Scene(free, BOARD)
    clear = np.array([scene.clearance_m(q) for q in move.q_rad[: move.line_start : 5]])
    assert clear.min() > 0.0


def test_every_edge_of_a_planned_path_keeps_its_margin(
    free: pp.PenModel, drawing_start: np.ndarray
) -> None:
    scene = Scene(free, BOARD)
    top = plan_approach(free, READY_POSE_RAD, drawing_start, BOARD, lift_m=0.01)
    goal = top.q_rad[top.line_start]
    waypoints = free_path(free, SIM_START_RAD, goal, BOARD)
    np.testing.assert_array_equal(waypoints[0], SIM_START_RAD)
    np.testing.assert_array_equal(waypoints[-1], goal)
    ends = min(scene.clearance_m(SIM_START_RAD), scene.clearance_m(goal))
    margin = max(min(0.01, 0.5 * ends), MIN_MARGIN_M)
    # Sampled twice as finely as the planner checked: a little below its margin at most.
    assert edge_clearances(scene, waypoints).min() > 0.5 * margin
    low, high = free.lower_limits_rad, free.upper_limits_rad
    assert ((waypoints >= low) & (waypoints <= high)).all()


def test_a_goal_inside_the_board_is_refused_naming_what_it_touches(free: pp.PenModel) -> None:
    # The simulator's start pose holds the pen 0.1 m beyond this board's surface.
    behind = pp.Board(origin_in_world=(0.45, 0.0, 0.5))
    with pytest.raises(InfeasibleError, match="at its goal, pen tip touches board"):
        free_path(free, np.asarray(READY_POSE_RAD), SIM_START_RAD, behind)


def test_a_pen_on_the_board_lifts_along_the_normal_first(
    free: pp.PenModel, drawing_start: np.ndarray
) -> None:
    # The drawing's first configuration moved 10 mm + 0.3 mm along the normal: the pen
    # pressed 0.3 mm past the board's surface, as a stop mid-stroke can leave it.
    tip, rotation = free.pen_tip_pose(drawing_start)
    pressed = tip - 0.0103 * BOARD.normal_in_world
    q_pressed = solve_start(free, drawing_start, pressed, rotation)
    assert q_pressed is not None
    lift, touching = departure(free, q_pressed, BOARD, hover_m=0.05, rate_hz=1000.0)
    uv, height = BOARD.to_board(free.pen_tip_positions(lift))
    np.testing.assert_allclose(height[0], -0.0003, atol=1e-6)
    np.testing.assert_allclose(height[-1], 0.05, atol=1e-9)
    np.testing.assert_allclose(uv, np.broadcast_to(uv[0], uv.shape), atol=1e-8)
    assert touching[0]
    assert not touching[-1]
    assert (touching == (np.arange(len(lift)) <= np.flatnonzero(height <= 1e-3).max())).all()
    # The whole approach from there is allowed its contact, and nothing else.
    move = plan_approach(free, q_pressed, drawing_start, BOARD, lift_m=0.01)
    assert move.feasible, move.first_failure
    np.testing.assert_allclose(move.q_rad[: len(lift)], lift, atol=1e-12)


def test_a_retreat_that_collides_straight_is_planned_around(
    free: pp.PenModel, drawing_start: np.ndarray
) -> None:
    move = plan_retreat(free, drawing_start, SIM_START_RAD, BOARD, lift_m=0.01)
    assert move.feasible, move.first_failure
    np.testing.assert_allclose(move.q_rad[0], drawing_start, atol=1e-9)
    np.testing.assert_array_equal(move.q_rad[-1], SIM_START_RAD)
