"""A drawing for a robot, read back and checked for the arm before it connects."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from conftest import TILTED
from pandapen.io.planned import PlannedTrajectory, read_planned
from pandapen.io.robot_checks import check_for_robot
from pandapen_cli.main import cli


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
