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
from pandapen.io.planned import read_planned
from pandapen.run.execution import IMPEDANCE_STIFFNESS
from pandapen_cli.main import cli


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
