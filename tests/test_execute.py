"""Running a drawing on a robot: the checks before moving, and a run against franky-sim.

The run needs a simulated Franka server (franky-sim, which ``.ci/run`` installs and starts
on 127.0.0.2, naming it in ``PANDAPEN_TEST_ROBOT``): outside CI the test skips without it.
"""

from __future__ import annotations

import gc
import json
import os
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.io import read_samples, samples_path
from pandapen.io.planned import read_planned
from pandapen.run.playback import IMPEDANCE_STIFFNESS
from pandapen_cli.main import cli

SIM = ("--yes", "--ignore-realtime-kernel")
"""franky-sim runs on a kernel without real-time capabilities: connect anyway."""


def test_execute_without_a_robot_says_so_in_one_line(fr3_drawing: Path) -> None:
    result = CliRunner().invoke(
        cli, ["execute", str(fr3_drawing), "--host", "127.0.0.250", "--yes"]
    )
    assert result.exit_code == 4  # not 3, which says the motion is infeasible
    assert "cannot connect to the robot at 127.0.0.250" in result.stderr
    assert result.stderr.count("\n") == 1
    assert not (fr3_drawing / "executed.csv").exists()


def simulated_robot() -> str:
    host = os.environ.get("PANDAPEN_TEST_ROBOT")
    if not host:
        if os.environ.get("CI") == "true":
            pytest.fail("no franky-sim server: .ci/run starts one and sets PANDAPEN_TEST_ROBOT")
        pytest.skip(
            "no simulated robot: start one with 'python -m franky_sim.run_server -s mujoco "
            "--hostname 127.0.0.2' and set PANDAPEN_TEST_ROBOT=127.0.0.2 (.ci/run does)"
        )
    # No connection of an earlier test left to be collected, and so closed (which stops
    # the arm), in the middle of this test's run: the server takes one client at a time.
    gc.collect()
    return host


def test_a_drawing_runs_on_a_simulated_fr3_as_planned(fr3_drawing: Path) -> None:
    host = simulated_robot()
    result = CliRunner().invoke(cli, ["execute", str(fr3_drawing), "--host", host, *SIM, "--json"])
    assert result.exit_code == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["stopped"] is None
    # Commanded as planned: the reference is the plan's sample each cycle, on the path
    # whatever the timing; at the same instant within a dozen cycles of the plan's motion
    # (a loaded machine makes the client miss cycles: 13 mrad was seen on the approach,
    # where the arm moves at 1.2 rad/s).
    executed = np.loadtxt(report["files"][0], delimiter=",", skiprows=1)
    rows = np.diff(executed[:, 1]) > 0  # the plan's own speed, between commanded samples
    steps = np.abs(np.diff(executed[:, 10:17], axis=0))[rows] / np.diff(executed[:, 1])[rows, None]
    speed = float(steps.max()) / 1e-3  # [rad/s]
    assert report["max_commanded_path_deviation_rad"] < 1e-3
    assert report["max_commanded_deviation_rad"] < max(5e-3, 0.012 * speed)
    assert report["final_deviation_rad"] < 0.01
    assert executed.shape[1] == 24
    # Every sample of the run (approach, drawing, retreat) was commanded, then 1 s of
    # settling; the drawing's rows are its samples, in order.
    assert len(executed) >= report["stream_samples"] == report["planned_samples"]
    phase = executed[:, 2]
    assert set(phase) == {0.0, 1.0, 2.0}
    assert (np.diff(phase) >= 0).all()
    # The measured joints follow the command within a fraction of a second.
    assert 0.0 <= report["lag_s"] < 0.2
    # The run takes the plan's time by the robot's clock, within 5%.
    planned = report["planned_duration_s"]
    assert planned == pytest.approx((report["stream_samples"] - 1) / 1000.0)
    assert report["measured_duration_s"] == pytest.approx(planned, rel=0.05)


def test_the_pen_never_goes_behind_the_board_but_where_it_draws(fr3_drawing: Path) -> None:
    # The whole run on the simulated arm, the approach planned from wherever the arm is:
    # the measured pen tip stays in front of the board's surface wherever it is over the
    # board, but while it draws (pressing, by at most a few mm).
    host = simulated_robot()
    result = CliRunner().invoke(
        cli, ["execute", str(fr3_drawing), "--host", host, *SIM, "--press", "--json"]
    )
    assert result.exit_code == 0, result.stderr
    report = json.loads(result.stdout)
    start = report["drawing_start_sample"]
    executed = np.loadtxt(report["files"][0], delimiter=",", skiprows=1)
    plan = read_planned(fr3_drawing)
    assert plan.board is not None
    assert plan.contact is not None
    tips = pp.load_model(robot="fr3", locked_joints={}).pen_tip_positions(executed[:, 3:10])
    uv, height = plan.board.to_board(tips)
    width, tall = plan.board.size_m
    over = (np.abs(uv[:, 0]) <= width / 2) & (np.abs(uv[:, 1]) <= tall / 2)
    # The drawing's row commanded at each cycle, and whether the pen is drawing there:
    # going down to the board, on it, or lifting from it (below the lift height), or was
    # within the time the arm takes to follow. It lags the command and overshoots a
    # landing by about a millimetre (on a board: it lands a little early), and, with no
    # board to stop it here, comes back from the push once the force has ramped down.
    _, table = read_samples(samples_path(fr3_drawing))
    _, planned_height = plan.board.to_board(table[:, 15:18])  # x, y, z: the tip planned
    row = executed[:, 1].astype(int) - start
    inside = (row >= 0) & (row < len(table))
    near = np.zeros(len(row), dtype=bool)
    near[inside] = planned_height[row[inside]] < 0.01 - 1e-6  # below the lift height
    lag, rebound = round(report["lag_s"] * 1000.0) + 20, 300
    pressing = np.convolve(near, np.ones(lag + rebound + 1), mode="full")[: len(row)] > 0
    assert over.any()
    assert pressing.any()
    assert height[over & ~pressing].min() > 0.0
    assert height[pressing].min() > -3e-3


def test_press_pushes_the_pen_into_the_board_by_the_arm_s_compliance(fr3_drawing: Path) -> None:
    # The simulated arm has no board: with the planned contact torque fed forward the pen
    # tip goes beyond the plan into where the board would be, by about the compliance of
    # the joint impedance K^-1 mapped to the tip (J K^-1 J^T F, ~1.4 mm here), and not
    # without it. A wrong sign would pull the pen off the board instead.
    host = simulated_robot()
    depths = {}
    for flags in ([], ["--press"]):
        result = CliRunner().invoke(
            cli, ["execute", str(fr3_drawing), "--host", host, *SIM, "--json", *flags]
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
    # franky-sim's arm gives way less than its joint impedance alone predicts: 70% of it
    # at the start the locked search found, 33% at the seven-joint start (its wrist takes
    # less of the push); the sign and the order of magnitude are what this checks.
    pushed = depths[True] - depths[False]
    assert 0.25 * predicted < pushed < 1.5 * predicted
    assert abs(depths[False]) < 1e-3  # positions only: the pen near the planned surface


def test_press_needs_the_references_playback(fr3_drawing: Path) -> None:
    result = CliRunner().invoke(
        cli,
        ["execute", str(fr3_drawing), "--host", "127.0.0.250", "--yes", "--press",
         "--playback", "waypoints"],
    )  # fmt: skip
    assert result.exit_code != 0
    assert "press" in result.stderr
    assert "the references playback" in result.stderr


def test_answering_no_moves_nothing_and_exits_0(fr3_drawing: Path) -> None:
    import gc
    import subprocess
    import sys

    from pandapen.run.execution import connect

    host = simulated_robot()
    gc.collect()  # the server takes one client at a time: no earlier test's robot left
    robot = connect(host, 0.5, ignore_realtime_kernel=True)
    before = np.array(robot.state.q)
    del robot
    gc.collect()
    # In a process of its own, so that its connection is closed when it ends.
    done = subprocess.run(
        [sys.executable, "-m", "pandapen", "execute", str(fr3_drawing), "--host", host,
         "--ignore-realtime-kernel"],
        input="n\n", capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "nothing moved"
    assert "the FR3 at" in done.stderr  # the prompt names the arm franky reports
    robot = connect(host, 0.5, ignore_realtime_kernel=True)
    np.testing.assert_allclose(np.array(robot.state.q), before, atol=1e-4)
    del robot
    gc.collect()


def test_connecting_leaves_the_connecting_threads_scheduling_as_it_was() -> None:
    # libfranka's Robot makes its thread real-time (as root) for good: every thread and
    # process it starts after would inherit it. In a thread of its own, not pytest's.
    import gc
    import os
    import threading

    from pandapen.run.execution import connect

    host = simulated_robot()
    gc.collect()
    seen: list[tuple[int, int]] = []

    def run() -> None:
        seen.append((os.sched_getscheduler(0), os.sched_getparam(0).sched_priority))
        robot = connect(host, 0.5, ignore_realtime_kernel=True)
        seen.append((os.sched_getscheduler(0), os.sched_getparam(0).sched_priority))
        del robot
        gc.collect()

    thread = threading.Thread(target=run)
    thread.start()
    thread.join()
    assert seen[1] == seen[0]


class _Arm:
    def __init__(self, urdf: str | None) -> None:
        self._urdf = urdf

    @property
    def model_urdf(self) -> str:
        if self._urdf is None:
            raise RuntimeError("libfranka before 0.15 gives no model")
        return self._urdf


@pytest.mark.parametrize(
    ("urdf", "arm"),
    [
        ('<?xml version="1.0" ?>\n<robot name="fr3">\n<link name="base"/>', "fr3"),
        ('<robot name="panda"><link name="panda_link0"/></robot>', "panda"),
        ('<robot name="kuka"/>', None),
        (None, None),
    ],
)
def test_the_connected_arm_is_the_one_franky_reports_or_unknown(
    urdf: str | None, arm: str | None
) -> None:
    from pandapen.run import connected_arm

    assert connected_arm(_Arm(urdf)) == arm


def test_without_the_option_a_kernel_without_real_time_is_refused(fr3_drawing: Path) -> None:
    host = simulated_robot()
    result = CliRunner().invoke(cli, ["execute", str(fr3_drawing), "--host", host, "--yes"])
    assert result.exit_code != 0
    assert "realtime" in result.stderr
    assert "--ignore-realtime-kernel" in result.stderr
    assert result.stderr.count("\n") == 1
