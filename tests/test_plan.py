"""Planning a drawing: forward kinematics of every sample against the board and the strokes."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp

TILTED = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))
DRAWING = pp.drawing_from_polylines(
    [
        [(-0.02, -0.02), (0.02, -0.02), (0.02, 0.02), (-0.02, 0.02), (-0.02, -0.02)],
        [(0.03, 0.0), (0.05, 0.01)],
    ]
)


@pytest.fixture(scope="module")
def plan() -> pp.Plan:
    return pp.plan_drawing(DRAWING, TILTED, pp.StrokeTiming(rate_hz=100.0))


def test_the_pen_tip_is_on_the_board_along_its_normal_while_down(plan: pp.Plan) -> None:
    trace, path = plan.trace, plan.path
    for k in range(0, path.samples, 7):
        position, rotation = plan.model.pen_tip_pose(trace.q_rad[k])
        np.testing.assert_allclose(position, path.position_in_world[k], atol=1e-9)
        np.testing.assert_allclose(rotation[:, 2], -TILTED.normal_in_world, atol=1e-9)
        _, height = TILTED.to_board(position)
        if path.pen_down[k]:
            assert abs(height) < 1e-9
        else:
            assert -1e-9 < height < 0.01 + 1e-5
    assert trace.max_position_error_m < 1e-9
    assert trace.max_orientation_error_rad < 1e-9


def test_the_ink_is_the_drawing_in_board_coordinates(plan: pp.Plan) -> None:
    uv, _ = TILTED.to_board(plan.trace.pen_tip_in_world)
    for index, stroke in enumerate(DRAWING.strokes):
        ink = uv[plan.path.stroke == index]
        # The first and last samples fall within 10 ms of the stroke's ends, where the pen
        # ramps from rest (s ~ t^4): within a micrometre of them.
        np.testing.assert_allclose(ink[[0, -1]], stroke[[0, -1]], atol=1e-6)
        # The ink's extent is the stroke's.
        np.testing.assert_allclose(ink.min(axis=0), stroke.min(axis=0), atol=1e-6)
        np.testing.assert_allclose(ink.max(axis=0), stroke.max(axis=0), atol=1e-6)


def test_torques_follow_the_pen_state(plan: pp.Plan) -> None:
    import pinocchio as pin

    full = plan.model.full
    data = full.createData()
    frame = plan.model.full_pen_frame_id
    force = 5.0 * TILTED.normal_in_world
    down = int(np.flatnonzero(plan.path.pen_down)[10])
    up = int(np.flatnonzero(~plan.path.pen_down)[3])
    for k, pushed in ((down, True), (up, False)):
        q = plan.trace.q_rad[k]
        gravity = pin.computeGeneralizedGravity(full, data, q)
        jacobian = pin.computeFrameJacobian(full, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        wrench = np.concatenate([force if pushed else np.zeros(3), np.zeros(3)])
        np.testing.assert_allclose(plan.torques.tau_Nm[k], gravity - jacobian.T @ wrench, atol=1e-9)
        np.testing.assert_allclose(plan.torques.wrench_in_world[k], wrench)


def test_a_given_start_is_refined_and_keeps_its_roll(plan: pp.Plan) -> None:
    rounded = np.round(plan.trace.q_rad[0], 3)
    again = pp.plan_drawing(DRAWING, TILTED, pp.StrokeTiming(rate_hz=100.0), start=rounded)
    np.testing.assert_allclose(again.trace.q_rad[0], plan.trace.q_rad[0], atol=5e-3)
    # The roll is the given configuration's: the rounding's, within 1e-3 rad.
    np.testing.assert_allclose(again.path.rotation_in_world, plan.path.rotation_in_world, atol=1e-3)
    with pytest.raises(pp.InvalidParameterError, match="above the first stroke"):
        pp.plan_drawing(DRAWING, TILTED, start=pp.SEED_START)


def test_a_drawing_out_of_reach_names_its_first_point() -> None:
    far = pp.Board((1.5, 0.0, 0.5), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0))
    with pytest.raises(
        pp.InfeasibleError, match=r"out of reach: the point \(u, v\) = \(-20.0, -20.0\) mm"
    ):
        pp.plan_drawing(DRAWING, far)


def test_the_seed_circle_plan_is_the_seed_trace(seed_trace: pp.Trace) -> None:
    plan = pp.plan_circle(pp.CircleSpec(radius_m=0.1, period_s=5.0, steps=1000))
    np.testing.assert_array_equal(plan.trace.q_rad, seed_trace.q_rad)
    np.testing.assert_allclose(plan.wrench.force_in_world_N, [-5.0, 0.0, 0.0])
    assert plan.start is None
    assert plan.drawing is None


def test_the_ink_of_an_svg_on_a_tilted_board_is_the_svgs_own_geometry() -> None:
    from pathlib import Path

    svg = Path(__file__).parent / "data" / "shapes.svg"
    drawing = pp.svg_drawing(svg, width_m=0.06)
    plan = pp.plan_drawing(drawing, TILTED, pp.StrokeTiming(rate_hz=100.0))
    # SVG content box 20..170 x 10..90 (y down): the L's corner (20, 60) lands at
    # ((20 - 95) s, -(60 - 50) s) with s = 0.06 / 150, its top (20, 10) above it.
    scale = 0.06 / 150.0
    corner = np.array([(20.0 - 95.0) * scale, -(60.0 - 50.0) * scale])
    top = np.array([(20.0 - 95.0) * scale, -(10.0 - 50.0) * scale])
    uv, _ = TILTED.to_board(plan.trace.pen_tip_in_world[plan.path.pen_down])
    for point in (corner, top):
        assert np.linalg.norm(uv - point, axis=1).min() < 1e-6
    # Reached in the world by forward kinematics: on the tilted plane, not mirrored.
    k = int(np.flatnonzero(plan.path.pen_down)[0])
    position, _ = plan.model.pen_tip_pose(plan.trace.q_rad[k])
    np.testing.assert_allclose(TILTED.to_board(position)[1], 0.0, atol=1e-9)


def test_the_checks_made_while_planning_are_the_final_plan_s_own() -> None:
    # The time-optimal planning checks its trace; the plan it returns (with its force and
    # moves) keeps that report, which is what checking its trace afresh gives.
    timing = pp.StrokeTiming(law="optimal", rate_hz=200.0)
    planned = pp.plan_drawing(DRAWING, TILTED, timing)
    assert "feasibility" in planned.__dict__  # made while planning, not on this access
    fresh = pp.check_feasibility(
        planned.model, planned.trace, planned.wrench,
        slowdown_condition=planned.slowdown_condition,
        halt_condition=planned.halt_condition, floor_z_m=planned.floor_z_m,
    )  # fmt: skip
    kept = planned.feasibility
    assert kept.feasible == fresh.feasible
    assert kept.violations == fresh.violations
    for mine, theirs in zip(kept.joints, fresh.joints, strict=True):
        assert mine == theirs


def test_a_joint_3_lock_given_is_kept_or_refused_never_moved() -> None:
    drawing = pp.text_drawing("HI", height_m=0.04)
    try:
        plan = pp.plan_drawing(drawing, lock_joint3=0.5)
    except pp.InfeasibleError:
        return  # refused: no start with joint 3 at 0.5 rad
    np.testing.assert_allclose(plan.trace.q_rad[:, 2], 0.5, atol=1e-12)


def test_both_sizes_fit_inside_and_say_which_binds() -> None:
    wide = pp.text_drawing("HI", width_m=0.3, height_m=0.04)
    np.testing.assert_allclose(wide.size_m[1], 0.04, rtol=1e-9)
    assert wide.size_m[0] < 0.3
    assert any("the height binds" in note for note in wide.notes)
    narrow = pp.text_drawing("HI", width_m=0.01, height_m=0.04)
    np.testing.assert_allclose(narrow.size_m[0], 0.01, rtol=1e-9)
    assert any("the width binds" in note for note in narrow.notes)
    assert not pp.text_drawing("HI", height_m=0.04).notes


def test_a_spec_of_the_wrong_type_is_pandapens_own_error(model: pp.PenModel) -> None:
    with pytest.raises(pp.InvalidParameterError, match="expected a CircleSpec"):
        pp.trace_circle(model, "x")  # type: ignore[arg-type]
    with pytest.raises(pp.InvalidParameterError, match="expected a Drawing"):
        pp.plan_drawing("x")  # type: ignore[arg-type]


def test_planning_says_each_stage_as_it_begins() -> None:
    begun: list[str] = []
    pp.plan_drawing(DRAWING, TILTED, pp.StrokeTiming(rate_hz=100.0), progress=begun.append)
    assert begun == list(pp.PLAN_STAGES)
    begun.clear()
    pp.plan_drawing(DRAWING, TILTED, pp.StrokeTiming(rate_hz=100.0), from_rad=None,
                    progress=begun.append)  # fmt: skip
    assert begun == list(pp.PLAN_STAGES[:2])  # no moves planned


def test_a_drawing_sure_to_be_too_long_is_refused_before_planning(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from pandapen.planning import drawing_plan

    def never(*args: object, **kwargs: object) -> None:
        raise AssertionError("the start search ran")

    monkeypatch.setattr(drawing_plan, "search_drawing_start", never)
    rows = np.linspace(-0.07, 0.07, 1500)  # 1,500 lines of 0.14 m: 210 m of ink
    zigzag = np.array(
        [(u, v) for k, v in enumerate(rows) for u in ((-0.07, 0.07)[:: 1 - 2 * (k % 2)])]
    )
    drawing = pp.drawing_from_polylines([zigzag])
    with pytest.raises(pp.InvalidParameterError, match=r"at least 4[0-9]{3} s at 1000 Hz"):
        pp.plan_drawing(drawing, pp.Board(), pp.StrokeTiming(rate_hz=1000.0))


def test_every_touch_down_keeps_its_touch_speed_at_constant_speed() -> None:
    # The constant-speed law caps each piece from its joint path; a touch-down's own
    # speed (10 mm/s through the 5 mm band) is its nominal, not the pen-up travel speed.
    from pandapen.path.drawing_path import segments

    timing = pp.StrokeTiming(rate_hz=1000.0, touch_band_m=0.005, touch_speed_m_s=0.01)
    planned = pp.plan_drawing(DRAWING, TILTED, timing, from_rad=None)
    path = planned.path
    assert path.piece is not None
    touch = [i for i, piece in enumerate(segments(TILTED, DRAWING, timing)) if piece.touch]
    assert len(touch) == len(DRAWING.strokes)
    speed = np.linalg.norm(np.diff(path.position_in_world, axis=0), axis=1) / path.dt_s
    for index in touch:
        inside = np.flatnonzero(path.piece[:-1] == index)
        assert speed[inside].max() <= 0.01 * (1.0 + 1e-6)
        # 5 mm at 10 mm/s, with its ramps from and to rest (the first one then rests
        # where the board should be, its search, which is not motion).
        moving = np.count_nonzero(speed[inside] > 1e-6) * path.dt_s
        assert 0.5 <= moving <= 0.56


def test_a_constant_speed_plan_goes_along_the_joint_path_its_caps_were_found_on() -> None:
    # The caps come from the joint path tracked at every millimetre of the drawing; the
    # timed samples are read on that same path (then corrected onto the pen's pose), not
    # tracked again step by step, which wanders from it by tens of microradians.
    from pandapen.path.drawing_path import geometric_path, segments
    from pandapen.planning.drawing_start import FINE_STEP_M
    from pandapen.planning.locked_start import given_drawing_start
    from pandapen.tracking.along import joint_path_at
    from pandapen.tracking.track import track

    drawing = pp.text_drawing("Hi", height_m=0.03)
    timing = pp.StrokeTiming(rate_hz=500.0)
    found = pp.plan_drawing(drawing, TILTED, timing, from_rad=None)
    start = [float(v) for v in found.trace.q_rad[0]]
    plan = pp.plan_drawing(drawing, TILTED, timing, start=start, from_rad=None)
    _, q_start, roll = given_drawing_start(start, TILTED, drawing, timing, (0.1, 0.0), "urdf",
                                           "panda")  # fmt: skip
    pieces = segments(TILTED, drawing, timing)
    fine = geometric_path(TILTED, drawing, timing, roll, FINE_STEP_M, pieces)
    q_grid = track(plan.model, fine, q_start=q_start, velocity_limited=False).q_rad
    path = plan.path
    assert path.piece is not None
    assert path.piece_s_m is not None
    grids = [piece.grid(FINE_STEP_M) for piece in pieces]
    on_path = joint_path_at(grids, q_grid, path.piece, path.piece_s_m)
    np.testing.assert_allclose(plan.trace.q_rad, on_path, atol=1e-5)
    assert plan.feasible
