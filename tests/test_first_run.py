"""The first run on a robot: what ``draw`` writes with its defaults runs from wherever the arm is.

On franky-sim (``.ci/run`` starts it; outside CI the tests skip without it): the arm is
first moved to a pose, then ``execute`` draws "HI" for the FR3 from a folder written by
``draw --robot fr3 --text HI`` alone, planning its approach from there.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from conftest import drawn_folder, move_arm_to
from pandapen.io.planned import read_planned
from pandapen_cli.main import cli
from test_execute import SIM, simulated_robot

POSES_RAD = {
    "the simulator's start pose": (0.0, 0.0, 0.0, -1.57, 0.0, 1.57, 0.785),
    "the ready pose": (0.0, -0.7854, 0.0, -2.3562, 0.0, 1.5708, 0.7854),
    "turned to the left": (1.5, -0.5, 0.0, -2.0, 0.0, 1.6, 0.785),
    "turned to the right, folded": (-1.6, -0.3, 0.3, -2.4, 0.2, 2.0, 0.0),
    "leaning back, stretched up": (0.0, -1.2, 0.0, -1.2, 0.0, 1.2, 0.785),
}
"""Where a user's arm may be before a run: three of them away from the board."""


@pytest.fixture(scope="module")
def hi(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return drawn_folder(tmp_path_factory.mktemp("hi"), "--robot", "fr3", "--text", "HI")


def test_draw_writes_a_folder_for_the_robot_by_default(hi: Path) -> None:
    meta = json.loads((hi / "drawing.json").read_text())
    assert meta["rate_hz"] == 1000.0
    assert meta["feasible"]
    check = CliRunner().invoke(cli, ["check", str(hi)])
    assert check.exit_code == 0, check.output


@pytest.mark.parametrize("pose", list(POSES_RAD))
def test_hi_runs_on_a_simulated_fr3_from_wherever_the_arm_is(hi: Path, pose: str) -> None:
    host = simulated_robot()
    where = move_arm_to(host, POSES_RAD[pose])
    result = CliRunner().invoke(cli, ["execute", str(hi), "--host", host, *SIM, "--json"])
    assert result.exit_code == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["stopped"] is None
    assert report["final_deviation_rad"] < 0.01
    executed = np.loadtxt(report["files"][0], delimiter=",", skiprows=1)
    # The approach started where the arm was (within what the arm settles to); franky's
    # own move there is not what is tested (it was seen once to end elsewhere).
    np.testing.assert_allclose(executed[0, 3:10], where, atol=0.05)
    plan = read_planned(hi)
    assert report["planned_samples"] >= len(plan.q_rad)
