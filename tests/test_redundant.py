"""The seven-joint tracker: the pen's five-number task (roll free), limits kept, scale-free."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp
from pandapen.tracking.task import TILT_LENGTH_M, task_jacobian

BOARD = pp.Board((0.5, 0.1, 0.45), normal_in_world=(-1, 0, 1), up_in_world=(1, 0, 1))


@pytest.fixture(scope="module")
def seven() -> pp.PenModel:
    return pp.load_model(locked_joints={})


@pytest.fixture(scope="module")
def drawing_trace(seven: pp.PenModel) -> pp.Trace:
    plan = pp.plan_drawing(pp.text_drawing("pandapen", height_m=0.04), BOARD, from_rad=None)
    assert len(plan.model.free_indices) == 7
    return plan.trace


def test_the_task_rows_are_the_tip_s_velocity_and_the_pen_s_tilt(
    seven: pp.PenModel, rng: np.random.Generator
) -> None:
    # Against finite differences: the tip's position, and the pen axis's tilt about the
    # tip's x and y axes (its roll about z is not part of the task).
    q = rng.uniform(seven.lower_limits_rad + 0.3, seven.upper_limits_rad - 0.3)
    position, rotation = seven.pen_tip_pose(q)
    task = task_jacobian(seven.pen_tip_jacobian(q), rotation, roll_free=True)
    assert task.shape == (5, 7)
    step = 1e-7
    for j in range(7):
        moved = q.copy()
        moved[j] += step
        position_j, rotation_j = seven.pen_tip_pose(moved)
        np.testing.assert_allclose((position_j - position) / step, task[:3, j], atol=1e-6)
        tilt = np.cross(rotation[:, 2], rotation_j[:, 2]) / step  # axis turned, world
        np.testing.assert_allclose(
            TILT_LENGTH_M * (rotation[:, :2].T @ tilt), task[3:, j], atol=1e-6
        )


def test_the_task_s_condition_number_does_not_depend_on_the_unit_of_length(
    seven: pp.PenModel, rng: np.random.Generator
) -> None:
    # In millimetres every row of the task is 1000 times larger (the tilt rows through the
    # 0.2 m length): its condition number is the same. The 6 x 7 Jacobian's, rows in
    # m/s and rad/s, changes by orders of magnitude with the unit.
    q = rng.uniform(seven.lower_limits_rad + 0.3, seven.upper_limits_rad - 0.3)
    _, rotation = seven.pen_tip_pose(q)
    jacobian = seven.pen_tip_jacobian(q)
    in_mm = jacobian.copy()
    in_mm[:3] *= 1000.0
    metres = np.linalg.cond(task_jacobian(jacobian, rotation, roll_free=True))
    millimetres = np.linalg.cond(1000.0 * task_jacobian(jacobian, rotation, roll_free=True))
    assert metres == pytest.approx(millimetres, rel=1e-12)
    assert np.linalg.cond(in_mm) > 20.0 * np.linalg.cond(jacobian)


def test_seven_joints_follow_a_drawing_within_1e9_and_inside_the_limits(
    seven: pp.PenModel, drawing_trace: pp.Trace
) -> None:
    assert drawing_trace.task_jacobian is not None
    assert drawing_trace.task_jacobian.shape[1:] == (5, 7)
    assert drawing_trace.max_position_error_m < 1e-9
    assert drawing_trace.max_orientation_error_rad < 1e-9  # the axis, into the board
    q = drawing_trace.q_rad
    assert (q >= seven.lower_limits_rad).all()
    assert (q <= seven.upper_limits_rad).all()
    axes = np.array([seven.pen_tip_pose(row)[1][:, 2] for row in q[::200]])
    np.testing.assert_allclose(axes, np.broadcast_to(-BOARD.normal_in_world, axes.shape), atol=1e-9)
    # Joint 3 moves: the redundancy is used, not locked away.
    assert np.ptp(q[:, 2]) > 1e-3


def test_the_joint_path_does_not_depend_on_the_time_law(seven: pp.PenModel) -> None:
    # The pull to mid-range follows the path's length, not time: the same drawing at two
    # sample rates passes through the same configurations where the pen is.
    drawing = pp.text_drawing("o", height_m=0.02)
    plans = [
        pp.plan_drawing(drawing, BOARD, pp.StrokeTiming(rate_hz=rate), from_rad=None)
        for rate in (100.0, 400.0)
    ]
    slow, fast = (plan.trace for plan in plans)
    np.testing.assert_allclose(slow.q_rad[0], fast.q_rad[0], atol=1e-12)
    np.testing.assert_allclose(slow.q_rad[-1], fast.q_rad[-1], atol=2e-3)
