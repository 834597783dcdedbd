"""Running a drawing on a robot: the checks before moving, and a run against franky-sim.

The run needs a simulated Franka server (franky-sim, which ``.ci/run`` installs and starts
on 127.0.0.2, naming it in ``PANDAPEN_TEST_ROBOT``): outside CI the test skips without it.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.execution import IMPEDANCE_STIFFNESS
from pandapen.planned import PlannedTrajectory, check_for_robot, read_planned
from pandapen_cli.main import cli

TILTED = ("--board-origin", "0.5,0.1,0.45", "--board-normal", "-1,0,1", "--board-up", "1,0,1")


@pytest.fixture(scope="module")
def fr3_drawing(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("fr3")
    result = CliRunner().invoke(
        cli,
        ["draw", "--robot", "fr3", "--text", "Hi", "--height", "0.03", *TILTED,
         "--timing", "optimal", "--rate", "1000", "--no-plot", "--out", str(out)],
    )  # fmt: skip
    assert result.exit_code == 0, result.stderr
    return out


def test_a_drawing_for_the_other_arm_or_rate_is_refused(fr3_drawing: Path) -> None:
    plan = read_planned(fr3_drawing)
    assert plan.robot == "fr3"
    assert plan.rate_hz == pytest.approx(1000.0)
    check_for_robot(plan, "fr3", plan.q_rad[0])
    with pytest.raises(pp.InfeasibleError, match="planned for the fr3, not the panda"):
        check_for_robot(plan, "panda", None)
    slow = PlannedTrajectory(plan.t_s * 5, plan.q_rad, "fr3", 0.5, 5.0)
    with pytest.raises(pp.InfeasibleError, match="200 Hz; the robot needs 1000 Hz"):
        check_for_robot(slow, "fr3", None)
    jumpy = plan.q_rad.copy()
    jumpy[100:, 0] += 0.01  # a 10 mrad step in one millisecond
    with pytest.raises(pp.InfeasibleError, match="q1 velocity"):
        check_for_robot(PlannedTrajectory(plan.t_s, jumpy, "fr3", 0.5, 5.0), "fr3", None)


def test_an_fr3_plan_too_fast_near_a_position_limit_is_refused() -> None:
    # Joint 1 at 0.3 rad/s (an eighth of its 2.62 rad/s) up to 2.74 rad, 0.004 rad from
    # its limit, where the FR3 allows it almost nothing: refused for the FR3.
    t = np.arange(2001) / 1000.0
    q = np.tile(pp.load_model(robot="fr3").seed_start(), (t.size, 1))
    q[:, 0] = np.minimum(2.14 + 0.3 * t, 2.74)
    with pytest.raises(pp.InfeasibleError, match="q1 velocity leaves the fr3's limit"):
        check_for_robot(PlannedTrajectory(t, q, "fr3", None, 5.0), "fr3", None)
    # Slowing down as it nears the limit (a quintic from rest to rest to 2.74 rad): allowed.
    x = t / t[-1]
    q[:, 0] = 2.70 + 0.04 * x**3 * (10.0 - 15.0 * x + 6.0 * x**2)
    check_for_robot(PlannedTrajectory(t, q, "fr3", None, 5.0), "fr3", None)


def test_execute_without_a_robot_says_so_in_one_line(fr3_drawing: Path) -> None:
    result = CliRunner().invoke(
        cli, ["execute", str(fr3_drawing), "--host", "127.0.0.250", "--yes"]
    )
    assert result.exit_code != 0
    assert result.stderr.count("\n") == 1
    assert not (fr3_drawing / "executed.csv").exists()


def simulated_robot() -> str:
    host = os.environ.get("PANDAPEN_TEST_ROBOT")
    if not host:
        if os.environ.get("CI") == "true":
            pytest.fail("no franky-sim server: .ci/run starts one and sets PANDAPEN_TEST_ROBOT")
        pytest.skip("no simulated robot (franky-sim): CI starts one, PANDAPEN_TEST_ROBOT names it")
    return host


def test_a_drawing_runs_on_a_simulated_fr3_as_planned(fr3_drawing: Path) -> None:
    host = simulated_robot()
    result = CliRunner().invoke(
        cli, ["execute", str(fr3_drawing), "--host", host, "--yes", "--json"]
    )
    assert result.exit_code == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["stopped"] is None
    # Commanded as planned: the reference is the plan's sample each cycle, on the path
    # whatever the timing; at the same instant within a few cycles of the plan's motion
    # (a loaded machine makes the client miss cycles: 1.8 mrad was seen so).
    assert report["max_commanded_path_deviation_rad"] < 1e-3
    assert report["max_commanded_deviation_rad"] < 5e-3
    assert report["final_deviation_rad"] < 0.01
    executed = np.loadtxt(fr3_drawing / "executed.csv", delimiter=",", skiprows=1)
    assert executed.shape[1] == 22
    # Every planned sample was commanded, then 1 s of settling.
    assert len(executed) >= report["planned_samples"]
    # The measured joints follow the command within a fraction of a second.
    assert 0.0 <= report["lag_s"] < 0.2


def test_press_pushes_the_pen_into_the_board_by_the_arm_s_compliance(fr3_drawing: Path) -> None:
    # The simulated arm has no board: with the planned contact torque fed forward the pen
    # tip goes beyond the plan into where the board would be, by about the compliance of
    # the joint impedance K^-1 mapped to the tip (J K^-1 J^T F, ~1.4 mm here), and not
    # without it. A wrong sign would pull the pen off the board instead.
    host = simulated_robot()
    depths = {}
    for flags in ([], ["--press"]):
        result = CliRunner().invoke(
            cli, ["execute", str(fr3_drawing), "--host", host, "--yes", "--json", *flags]
        )
        assert result.exit_code == 0, result.stderr
        depths[bool(flags)] = json.loads(result.stdout)["pen_depth_median_m"]
    plan = read_planned(fr3_drawing)
    assert plan.contact is not None
    assert plan.contact_torque_Nm is not None
    assert plan.board_normal_in_world is not None
    arm = pp.load_model(robot="fr3", locked_joints={})
    stiffness = np.array(IMPEDANCE_STIFFNESS)
    pressing = np.flatnonzero(plan.contact >= 1.0)
    predicted = np.median(
        [
            -plan.board_normal_in_world
            @ (arm.pen_tip_jacobian(plan.q_rad[k])[:3] @ (plan.contact_torque_Nm[k] / stiffness))
            for k in pressing[::50]
        ]
    )
    assert 1e-3 < predicted < 2e-3
    pushed = depths[True] - depths[False]
    assert 0.4 * predicted < pushed < 1.5 * predicted
    assert abs(depths[False]) < 0.5e-3  # positions only: the pen stays on the planned surface


def test_press_needs_the_references_playback(fr3_drawing: Path) -> None:
    result = CliRunner().invoke(
        cli,
        ["execute", str(fr3_drawing), "--host", "127.0.0.250", "--yes", "--press",
         "--playback", "waypoints"],
    )  # fmt: skip
    assert result.exit_code != 0
    assert "press" in result.stderr
    assert "the references playback" in result.stderr


def test_a_drawing_written_infeasible_is_refused_before_connecting(tmp_path: Path) -> None:
    # Drawn below the floor (a collision) and written only because it was asked for.
    result = CliRunner().invoke(
        cli,
        ["draw", "--robot", "fr3", "--text", "o", "--height", "0.02", *TILTED,
         "--floor-z", "0.5", "--rate", "1000", "--no-plot", "--allow-infeasible",
         "--out", str(tmp_path)],
    )  # fmt: skip
    assert result.exit_code == 3
    plan = read_planned(tmp_path)
    assert plan.feasible is False
    assert plan.first_failure is not None
    assert "floor" in plan.first_failure
    with pytest.raises(pp.InfeasibleError, match="planned infeasible"):
        check_for_robot(plan, "fr3", None)
    check_for_robot(plan, "fr3", None, allow_infeasible=True)  # the rate checks pass
    refused = CliRunner().invoke(cli, ["execute", str(tmp_path), "--host", "127.0.0.250"])
    assert refused.exit_code != 0
    assert refused.stderr.count("\n") == 1
    assert "planned infeasible" in refused.stderr
    assert "cannot connect" not in refused.stderr
