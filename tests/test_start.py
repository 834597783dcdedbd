"""Start configurations: the pen pose they reach, and the circle from the one found."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.tracking.start import given_start
from pandapen_cli.main import cli

# The configuration, rounded: joint 3 locked at -2.0.
ROUNDED = [1.2, 0.89, -2.0, -1.44, 1.86, 2.47, -0.86]


@pytest.fixture(scope="module")
def auto() -> tuple[pp.PenModel, pp.StartChoice, pp.Trace]:
    spec = pp.CircleSpec(timing="smooth")
    model, choice = pp.find_start(spec)
    return model, choice, pp.trace_circle(model, spec, q_start=choice.q_rad)


def test_given_start_is_refined_onto_the_seed_pen_pose(model: pp.PenModel) -> None:
    locked, q = given_start(ROUNDED)
    assert dict(locked.locked_joints) == {"q3": -2.0}
    position, rotation = locked.pen_tip_pose(q)
    target_position, target_rotation = model.pen_tip_pose(model.seed_start())
    np.testing.assert_allclose(position, target_position, atol=1e-9)
    np.testing.assert_allclose(rotation, target_rotation, atol=1e-9)
    assert np.abs(q - ROUNDED).max() < 0.01


def test_given_start_far_from_the_pose_says_how_far(model: pp.PenModel) -> None:
    far = list(model.seed_start())
    far[1] = 0.3
    with pytest.raises(pp.InvalidParameterError, match=r"puts it 0\.\d+ m and 0\.3 rad away"):
        given_start(far)


def test_auto_start_reaches_s_and_keeps_every_limit(
    model: pp.PenModel, auto: tuple[pp.PenModel, pp.StartChoice, pp.Trace]
) -> None:
    locked, choice, trace = auto
    np.testing.assert_allclose(
        trace.circle.start_in_world, model.pen_tip_pose(model.seed_start())[0], atol=1e-9
    )
    assert trace.max_position_error_m < 1e-6
    assert choice.q_rad[2] != 0.0  # joint 3 locked elsewhere than the seed's 0
    # Independent of the search's own screening: every sample inside the limits.
    assert np.all(trace.q_rad >= locked.lower_limits_rad)
    assert np.all(trace.q_rad <= locked.upper_limits_rad)
    assert np.all(np.abs(pp.joint_motion(locked, trace).qd_rad_s) <= locked.velocity_limits_rad_s)
    assert pp.check_feasibility(locked, trace).feasible
    assert choice.feasible >= 1
    assert choice.candidates >= choice.feasible
    assert "largest margin" in choice.reason


def test_no_start_fits_a_circle_too_fast_for_the_joints() -> None:
    with pytest.raises(pp.InfeasibleError, match="no start configuration"):
        pp.find_start(pp.CircleSpec(radius_m=0.1, period_s=0.2, steps=200), guesses_per_lock=2)


def test_seven_joint_tracking_from_the_auto_start_is_feasible(
    auto: tuple[pp.PenModel, pp.StartChoice, pp.Trace],
) -> None:
    _, choice, _ = auto
    free = pp.load_model(locked_joints={})
    trace = pp.trace_circle_redundant(free, pp.CircleSpec(timing="smooth"), q_start=choice.q_rad)
    assert trace.jacobian.shape == (1001, 6, 7)
    assert trace.max_position_error_m < 1e-6
    assert np.ptp(trace.q_rad[:, 2]) > 1e-3  # joint 3 does move
    report = pp.check_feasibility(free, trace)
    assert report.feasible, report.first_failure


def test_seven_joint_tracking_from_the_seed_pose_is_blocked_by_the_limits() -> None:
    free = pp.load_model(locked_joints={})
    with pytest.raises(pp.TrackingError, match="cannot be met within the joint limits"):
        pp.trace_circle_redundant(free, pp.CircleSpec(steps=400))


def test_cli_start_auto_with_check_exits_0_and_seed_exits_3(tmp_path: Path) -> None:
    runner = CliRunner()
    seed = runner.invoke(cli, ["check", "--json"])
    assert seed.exit_code == 3
    assert json.loads(seed.stdout)["feasible"] is False
    auto = runner.invoke(cli, ["check", "--start", "auto", "--timing", "smooth", "--json"])
    assert auto.exit_code == 0, auto.output
    report = json.loads(auto.stdout)
    assert report["feasible"] is True
    assert "joint 3 locked at" in report["start_choice"]
    assert not any(tmp_path.iterdir())


@pytest.mark.parametrize(
    ("start", "message"),
    [
        ("sideways", "is not seed, auto or seven numbers"),
        ("1,2,3", "has 3 values; give 7"),
        ("0,0,0,-1.57,0,3.14,nan", "not finite"),
        ("0,0.3,0,-1.5708,0,3.1416,0", "rad away"),
        ("0,0,9,-1.5708,0,3.1416,0", "q3 lock value"),
    ],
)
def test_cli_bad_start_is_a_one_line_error(start: str, message: str, tmp_path: Path) -> None:
    result = CliRunner().invoke(cli, ["trace", "--start", start, "--out", str(tmp_path)])
    assert result.exit_code == 2
    assert message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert not any(tmp_path.iterdir())


def test_cli_free_joint3_refuses_open_loop(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        cli, ["trace", "--free-joint3", "--open-loop", "--out", str(tmp_path)]
    )
    assert result.exit_code == 2
    assert "--free-joint3" in result.stderr


def test_a_denser_second_search_finds_the_fr3_a_start_for_the_seed_circle() -> None:
    # The FR3's narrower wrist range and its velocity limits near the position limits
    # leave no start among the first pass's; the denser pass finds one, and the circle
    # from it is feasible on a real FR3 (an independent check of every limit).
    spec = pp.CircleSpec(radius_m=0.1, period_s=5.0, timing="smooth")
    with pytest.raises(pp.InfeasibleError, match="no start configuration"):
        pp.find_start(spec, robot="fr3", widen=False)
    locked, choice = pp.find_start(spec, robot="fr3")
    assert choice.candidates > 18
    trace = pp.trace_circle(locked, spec, q_start=choice.q_rad)
    assert pp.check_feasibility(locked, trace).feasible


def test_many_guesses_solved_at_once_give_each_guess_s_own_solution(
    model: pp.PenModel, rng: np.random.Generator
) -> None:
    # Random guesses towards eight pen rolls, solved as one stack and one by one: the
    # same configurations (or the same failures), and each on the pose by forward
    # kinematics.
    from pandapen.tracking.start import solve_start, solve_starts

    position, rotation = (
        pp.pen_pose_target(model)
        if hasattr(pp, "pen_pose_target")
        else (model.pen_tip_pose(model.seed_start()))
    )
    turns = [
        rotation @ np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
        for a in np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
    ]
    guesses = [rng.uniform(model.lower_limits_rad, model.upper_limits_rad) for _ in range(24)]
    for guess in guesses:
        guess[2] = model.seed_start()[2]
    rotations = [turns[i % 8] for i in range(len(guesses))]
    together = solve_starts(model, guesses, position, rotations)
    outcomes = set()
    for guess, turn, found in zip(guesses, rotations, together, strict=True):
        alone = solve_start(model, guess, position, turn)
        outcomes.add(alone is None)
        if alone is None:
            assert found is None
            continue
        assert found is not None
        np.testing.assert_allclose(found, alone, rtol=0, atol=1e-9)
        reached, oriented = model.pen_tip_pose(found)
        np.testing.assert_allclose(reached, position, atol=1e-9)
        np.testing.assert_allclose(oriented, turn, atol=1e-9)
    assert outcomes == {True, False}  # some guesses converge, some do not
    with pytest.raises(pp.InvalidParameterError, match="one per guess"):
        solve_starts(model, guesses, position, rotations[:-1])
