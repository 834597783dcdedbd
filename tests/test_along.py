"""Tracking a timed drawing on its joint path: on the pen's pose, near that path, checked."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import pandapen as pp
from pandapen.path.drawing_path import segments
from pandapen.timing.optimal import GRID_STEP_M
from pandapen.tracking.along import joint_path_at, track_along

BOARD = pp.Board((0.5, 0.1, 0.45), normal_in_world=(-1, 0, 1), up_in_world=(1, 0, 1))


@pytest.fixture(scope="module")
def planned() -> pp.Plan:
    drawing = pp.text_drawing("Hi", height_m=0.03)
    timing = pp.StrokeTiming(law="optimal", rate_hz=500.0)
    return pp.plan_drawing(drawing, BOARD, timing, from_rad=None)


def _joint_path(plan: pp.Plan) -> np.ndarray:
    """The 1 mm joint path the plan's time laws were found on."""
    assert plan.optimal is not None
    assert plan.optimal.q_grid_rad is not None
    return plan.optimal.q_grid_rad


def _grids(plan: pp.Plan) -> list[np.ndarray]:
    assert plan.drawing is not None
    assert plan.timing is not None
    return [p.grid(GRID_STEP_M) for p in segments(plan.board, plan.drawing, plan.timing)]


def test_every_sample_is_on_the_pen_s_pose_by_forward_kinematics(planned: pp.Plan) -> None:
    # The trace's joints through the model's own forward kinematics (not the tracker's
    # measurements): the tip on the path and the pen's axis into the board, to 1e-9.
    trace = planned.trace
    axis = planned.path.rotation_in_world[:, 2]
    for k in range(0, planned.path.samples, 37):
        position, rotation = planned.model.pen_tip_pose(trace.q_rad[k])
        np.testing.assert_allclose(position, planned.path.position_in_world[k], atol=1e-9)
        np.testing.assert_allclose(rotation[:, 2], axis, atol=1e-9)
    assert trace.position_error_m.max() < 1e-9
    assert trace.orientation_error_rad.max() < 1e-9


def test_the_joints_are_the_joint_path_s_at_each_sample_s_arc_length(planned: pp.Plan) -> None:
    # The spline of the 1 mm joint path at the samples' arc lengths is already within a
    # few micrometres of the pen's pose: the correction moves the joints by little.
    q_grid = _joint_path(planned)
    path = planned.path
    assert path.piece is not None
    assert path.piece_s_m is not None
    spline = joint_path_at(_grids(planned), q_grid, path.piece, path.piece_s_m)
    np.testing.assert_allclose(planned.trace.q_rad, spline, atol=1e-4)
    assert np.abs(planned.trace.q_rad - spline).max() > 0.0  # corrected, not copied


def test_the_joint_path_is_met_at_its_own_grid_points(planned: pp.Plan) -> None:
    q_grid = _joint_path(planned)
    grids = _grids(planned)
    piece = np.concatenate([np.full(len(g), i) for i, g in enumerate(grids)])
    q = joint_path_at(grids, q_grid, piece, np.concatenate(grids))
    rows = np.concatenate([[0], np.cumsum([len(g) - 1 for g in grids])])
    starts = [q_grid[r] for r in rows[:-1]]
    firsts = np.cumsum([0] + [len(g) for g in grids[:-1]])
    np.testing.assert_allclose(q[firsts], starts, atol=1e-12)


def test_the_speeds_are_the_joints_differences(planned: pp.Plan) -> None:
    trace = planned.trace
    np.testing.assert_allclose(
        trace.qd_rad_s[:-1], np.diff(trace.q_rad, axis=0) / planned.path.dt_s, rtol=1e-12
    )
    np.testing.assert_array_equal(trace.qd_rad_s[-1], np.zeros(7))


def test_a_path_without_its_pieces_or_a_mismatched_joint_path_is_refused(
    planned: pp.Plan,
) -> None:
    q_grid = _joint_path(planned)
    grids = _grids(planned)
    bare = dataclasses.replace(planned.path, piece_s_m=None)
    with pytest.raises(pp.InvalidParameterError, match="pieces known"):
        track_along(planned.model, bare, grids, q_grid)
    with pytest.raises(pp.InvalidParameterError, match="grids' rows"):
        track_along(planned.model, planned.path, grids, q_grid[1:])


def test_a_joint_path_that_strays_is_reported_as_off_the_path(planned: pp.Plan) -> None:
    # Joints far from the pen's pose (a joint path of another drawing, say): Newton's
    # few steps do not bring them back, and the check says where the pen is off.
    q_grid = _joint_path(planned)
    wrong = q_grid.copy()
    middle = len(wrong) // 2
    wrong[middle - 40 : middle + 40, 0] += 1.5
    with pytest.raises(pp.TrackingError):
        track_along(planned.model, planned.path, _grids(planned), wrong)
