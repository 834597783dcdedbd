"""The pen-force law: its steps, a misplaced board, and MuJoCo replays on one."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.run.pen_force import PenForceLaw, PenForceState, misplaced_board
from pandapen_cli.main import cli

BOARD = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))


def test_a_misplaced_board_is_moved_along_its_normal_and_tilted_about_its_right() -> None:
    moved = misplaced_board(BOARD, 0.002, 2.0)
    np.testing.assert_allclose(
        moved.origin_in_world - BOARD.origin_in_world, 0.002 * BOARD.normal_in_world, atol=1e-15
    )
    angle = math.degrees(math.acos(float(moved.normal_in_world @ BOARD.normal_in_world)))
    np.testing.assert_allclose(angle, 2.0, atol=1e-9)
    np.testing.assert_allclose(moved.right_in_world, BOARD.right_in_world, atol=1e-12)
    assert misplaced_board(BOARD, 0.0, 0.0) is BOARD


def test_in_the_air_the_law_follows_the_plan_then_lands_where_the_board_is() -> None:
    law = PenForceLaw()
    state = PenForceState(law)
    # In the air, nothing touched: the plan itself, no force.
    assert state.step(0.0, 5.0, 0.01, 0.01, 0.0, 1e-3) == (0.0, False)
    assert state.offset_m == 0.0
    # A touch 2 mm above the planned board while the plan comes down: that is the surface.
    state.step(0.0, 5.0, 0.002, 0.004, 3.0, 1e-3)
    assert state.surface_m == pytest.approx(0.002)
    # The plan presses and the pen touches: the normal is left free, the force taken up at
    # the push's rate and then fed forward whole.
    forces = [state.step(1.0, 5.0, 0.002, 0.0, 5.0, 1e-3) for _ in range(40)]
    assert all(free for _, free in forces)
    steps = np.diff([0.0] + [f for f, _ in forces])
    assert steps.max() <= law.push_rate_N_s * 1e-3 + 1e-12
    assert forces[-1][0] == pytest.approx(5.0 + state.correction_N)
    assert abs(state.correction_N) < 0.5


def test_a_ringing_contact_does_not_flip_the_law_out_of_contact() -> None:
    law = PenForceLaw()
    state = PenForceState(law)
    for _ in range(50):
        state.step(1.0, 5.0, 0.0, 0.0, 5.0, 2.5e-4)
    assert state.in_contact
    # The contact rings: a step of twice the force, a step of none, for 10 ms.
    for k in range(40):
        _, free = state.step(1.0, 5.0, 0.0, 0.0, 10.0 * (k % 2), 2.5e-4)
        assert free
        assert state.in_contact
    # Gone for longer than release_s: the pen has left the board.
    for _ in range(round(law.release_s / 2.5e-4) + 40):
        state.step(1.0, 5.0, 0.0, 0.0, 0.0, 2.5e-4)
    assert not state.in_contact


def test_in_contact_the_law_integrates_the_force_error_within_its_bounds() -> None:
    law = PenForceLaw(gain_per_s=20.0, filter_s=0.0)
    state = PenForceState(law)
    dt, steps = 1e-3, 30
    for _ in range(steps):  # the pen pushes 1 N short of the plan's 5 N
        force, _ = state.step(1.0, 5.0, 0.0, 0.0, 4.0, dt)
    np.testing.assert_allclose(state.correction_N, law.gain_per_s * 1.0 * steps * dt, rtol=1e-9)
    np.testing.assert_allclose(force, 5.0 + state.correction_N, rtol=1e-12)
    for _ in range(10_000):  # never more than the planned force again
        state.step(1.0, 5.0, 0.0, 0.0, 2.0, dt)
    assert state.correction_N == pytest.approx(5.0)
    # Beyond its band the integral is dropped and the push goes: the pen yields.
    for _ in range(100):
        force, free = state.step(1.0, 5.0, 0.0, 0.0, 16.0, dt)
    assert force == 0.0
    assert free
    assert state.correction_N == 0.0


def test_pressed_but_touching_nothing_the_law_goes_to_find_the_board_at_the_touch_speed() -> None:
    law = PenForceLaw(touch_m_s=0.01)
    state = PenForceState(law)
    for _ in range(100):
        force, free = state.step(1.0, 5.0, 0.0, 0.0, 0.0, 1e-3)
    assert not free
    assert force == 0.0  # no push into the air: the search is the reference's
    np.testing.assert_allclose(state.offset_m, -0.001, rtol=1e-9)  # 0.1 s at 10 mm/s
    for _ in range(10_000):
        state.step(1.0, 5.0, -0.01, 0.0, 0.0, 1e-3)
    assert state.offset_m == pytest.approx(-law.max_search_m)


def test_a_touch_down_ending_on_the_planned_board_goes_on_searching_beyond_it() -> None:
    law = PenForceLaw(touch_m_s=0.01)
    state = PenForceState(law)
    for _ in range(200):  # the plan rests on its board, nothing touched
        force, free = state.step(0.0, 5.0, 0.0, 0.0, 0.0, 1e-3)
    assert (force, free) == (0.0, False)
    np.testing.assert_allclose(state.offset_m, -0.002, rtol=1e-9)
    state.step(0.0, 5.0, -0.002, 0.0, 3.0, 1e-3)  # the board, 2 mm further than planned
    assert state.surface_m == pytest.approx(-0.002)


def test_a_search_that_found_nothing_is_remembered_by_the_next_landing() -> None:
    # The first touch-down searched 3 mm beyond the planned board and found nothing: the
    # board is at least that far, so the next landing goes there, not to the plan's board.
    law = PenForceLaw(touch_m_s=0.01)
    state = PenForceState(law)
    for _ in range(300):  # 0.3 s at 10 mm/s: 3 mm
        state.step(0.0, 5.0, 0.0, 0.0, 0.0, 1e-3)
    np.testing.assert_allclose(state.searched_m, -0.003, rtol=1e-9)
    for _ in range(400):  # the plan lifts the pen 10 mm for a hop: the offset follows it
        state.step(0.0, 5.0, 0.01, 0.01, 0.0, 1e-3)
    np.testing.assert_allclose(state.offset_m, -0.003, rtol=1e-9)
    assert state.surface_m is None


def test_where_a_landing_touched_the_reference_goes_no_deeper_until_the_pen_lifts() -> None:
    # A plane fitted deeper than the board is here (a tilted board): once the pen has
    # touched, the reference must not be pushed into the board, neither while it touches
    # nor when the stiff contact lets go for a moment; the next hop forgets it.
    law = PenForceLaw()
    state = PenForceState(law)
    state.felt.add((0.0, 0.0), -0.001, 1.0)  # felt 1 mm further than planned, elsewhere
    state.surface_m, state.offset_m = -0.001, -0.0002
    for force in [4.0] * 20 + [0.0] * 200:  # touched 0.2 mm further than planned, then not
        state.step(0.0, 5.0, -0.0002, 0.0, force, 2.5e-4, (0.0, 0.0))
        assert state.offset_m >= -0.0002 - 1e-12
    for _ in range(400):  # lifted for a hop: the felt plane again
        state.step(0.0, 5.0, 0.01, 0.01, 0.0, 2.5e-4, (0.0, 0.0))
    np.testing.assert_allclose(state.offset_m, -0.001, atol=1e-6)


@pytest.fixture(scope="module")
def word(panda_hi: Path) -> Path:
    return panda_hi


def replayed(folder: Path, offset_mm: float, tilt_deg: float) -> dict[str, Any]:
    """``simulate FOLDER`` against the board moved and tilted, with the law: its report."""
    pytest.importorskip("mujoco")
    result = CliRunner().invoke(
        cli,
        ["simulate", str(folder), "--board-offset", str(offset_mm), "--board-tilt-error",
         str(tilt_deg), "--force-law", "--no-plot", "--json"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    return dict(json.loads(result.stdout))


@pytest.mark.parametrize(
    ("offset_mm", "tilt_deg"), [(-5, 0), (-2, 0), (0, 0), (2, 0), (5, 0), (0, 2)]
)
def test_the_law_presses_the_planned_force_on_a_misplaced_board(
    word: Path, offset_mm: float, tilt_deg: float
) -> None:
    report = replayed(word, offset_mm, tilt_deg)
    assert report["force_law"] is True
    assert report["force_median_N"] == pytest.approx(5.0, abs=0.5)
    assert report["drawing_contact_share"] >= 0.95
    assert report["travel_free_share"] >= 0.95
    assert report["ink_in_plane_max_m"] <= 0.5e-3
    assert report["force_peak_N"] >= report["force_max_N"]
    # Landings included: the default touch speed (2.5 mm/s) meets a rigid board softly.
    assert report["force_peak_N"] < 10.0
    # Without the law the same board is far off: the pen floats, or drags on the board.
    without = report["with_the_other"]
    if offset_mm == 0 and tilt_deg == 0:
        return  # the board where it was planned: both hold
    assert (
        without["drawing_contact_share"] < 0.5
        or without["travel_free_share"] < 0.95
        or abs(without["force_median_N"] - 5.0) > 0.5
        or without["ink_in_plane_max_m"] > 0.5e-3
    )


@pytest.fixture(scope="module")
def desk_word(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """ "HI" 40 mm high on a low 45 deg desk, time-optimal at 1 kHz, the default landing."""
    from conftest import drawn_folder

    return drawn_folder(
        tmp_path_factory.mktemp("desk"), "--text", "HI", "--height", "0.04", "--timing",
        "optimal", "--board-origin", "0.55,0,0.3", "--board-normal", "-1,0,1", "--board-up",
        "1,0,1",
    )  # fmt: skip


@pytest.mark.parametrize(("offset_mm", "tilt_deg"), [(-5, 0), (0, 2)])
def test_a_desk_off_its_plan_is_landed_on_under_10_n(
    desk_word: Path, offset_mm: float, tilt_deg: float
) -> None:
    # On the desk the arm meets the board with more of its mass than on the vertical
    # board. The compensation of the reference's speed, low-passed over 5 ms, went on
    # pushing the pen in after it met the board (15.7 N for the board 5 mm further, 18.2 N
    # tilted 2 deg, with the same law); it is dropped along the normal where the pen lands
    # and where the law changes what the reference is.
    report = replayed(desk_word, offset_mm, tilt_deg)
    assert report["force_median_N"] == pytest.approx(5.0, abs=0.5)
    assert report["drawing_contact_share"] >= 0.95
    assert report["force_peak_N"] < 10.0


def test_a_compliant_pen_is_simulated_and_softens_the_push(word: Path) -> None:
    # A spring-loaded holder (1000 N/m): the arm must travel the spring's compression
    # to build the force; what the law does with it is reported, not yet good (see docs).
    pytest.importorskip("mujoco")
    runner = CliRunner()
    rigid = json.loads(runner.invoke(
        cli, ["simulate", str(word), "--board-offset", "2", "--plan-force", "--no-plot", "--json"]
    ).stdout)  # fmt: skip
    soft = runner.invoke(
        cli, ["simulate", str(word), "--board-offset", "2", "--plan-force", "--pen-spring",
              "1000", "--no-plot", "--json"],
    )  # fmt: skip
    assert soft.exit_code == 0, soft.output
    report = json.loads(soft.stdout)
    assert report["pen_spring_N_m"] == 1000.0
    # The drag on a nearer board is far smaller through the spring than through the rigid pen.
    assert report["force_max_N"] < rigid["force_max_N"]
    assert report["drawing_contact_share"] > 0.9


def test_an_offset_along_the_normal_lands_within_a_micrometre_where_one_step_does_not() -> None:
    import pinocchio as pin

    from pandapen.run.force_controller import offset_along_normal

    model = pp.load_model(0.1, 0.0, {})
    data = model.full.createData()
    q = np.array([0.1, -0.3, 0.2, -2.0, 0.1, 2.0, 0.7])
    normal = BOARD.normal_in_world
    jacobian = pin.computeFrameJacobian(
        model.full, data, q, model.full_pen_frame_id, pin.LOCAL_WORLD_ALIGNED
    )[:3]
    direction = np.linalg.pinv(jacobian) @ normal
    start = model.pen_tip_pose(q)[0]
    for offset in (-0.005, 0.002, 0.005):
        moved = offset_along_normal(model, data, q, normal, offset, direction)
        along = float(normal @ (model.pen_tip_pose(moved)[0] - start))
        one_step = float(normal @ (model.pen_tip_pose(q + direction * offset)[0] - start))
        assert abs(along - offset) < 1e-6
        assert abs(along - offset) < 0.1 * abs(one_step - offset)
