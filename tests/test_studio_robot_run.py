"""The studio's robot: one run at a time, a question before it moves, pen changes asked,
and a stop from another thread, on franky-sim (CI starts it; skipped outside without it).
"""

from __future__ import annotations

import gc
import os
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

import pandapen as pp
from conftest import move_arm_to
from pandapen.io import read_planned, write_drawing_folder
from pandapen.io.planned import ROBOT_RATE_HZ
from pandapen.planning.approach import READY_POSE_RAD
from pandapen.run.journal import read_journal
from pandapen.studio import RobotRun, StudioSession
from pandapen.studio.robot_run import Prepared

pytest.importorskip("vpype")
pytest.importorskip("defusedxml")

DATA = Path(__file__).resolve().parent / "data"
HANG_S = 600.0
"""A thread that has not ended this long after a stop hangs."""


def simulated_robot() -> str:
    host = os.environ.get("PANDAPEN_TEST_ROBOT")
    if not host:
        if os.environ.get("CI") == "true":
            pytest.fail("no franky-sim server: .ci/run starts one and sets PANDAPEN_TEST_ROBOT")
        pytest.skip("no simulated robot: set PANDAPEN_TEST_ROBOT (.ci/run does)")
    gc.collect()  # no earlier test's connection left to close mid-run
    return host


@pytest.fixture(scope="module")
def layered(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """The two-layer test SVG for the FR3, 30 mm high, a pen change between its layers."""
    session = StudioSession("fr3")
    try:
        session.upload_svg("layers.svg", (DATA / "layers.svg").read_bytes())
        session.set_size(0.03, 0.0)
        session.set_pen_change(True)
        assert len(session.drawing.pauses) >= 1
        verdict = session.make_plan()
        assert verdict.feasible, verdict.headline
        assert session.plan is not None
        folder = tmp_path_factory.mktemp("layered") / "drawing"
        write_drawing_folder(session.plan, folder)
        yield folder
    finally:
        session.close()


@pytest.fixture(scope="module")
def robot_run() -> Iterator[RobotRun]:
    host = os.environ.get("PANDAPEN_TEST_ROBOT")
    if host:
        move_arm_to(host, READY_POSE_RAD)
    run = RobotRun()
    yield run
    run.close()


def test_a_run_asks_before_moving_and_at_each_pen_change(
    layered: Path, robot_run: RobotRun
) -> None:
    host = simulated_robot()
    prepared = robot_run.prepare(layered, host, ignore_realtime_kernel=True)
    assert robot_run.status().state == "ready"
    assert prepared.question.startswith(f"Move the FR3 at {host}?")
    pauses = len(read_planned(layered).pauses)
    assert pauses == 2  # three layers
    assert f"{pauses} pauses for you" in prepared.question
    asked: list[str] = []

    def ask(text: str) -> bool:
        asked.append(text)
        return True

    outcome = robot_run.go(prepared, ask)
    assert outcome == "the drawing is done"
    assert len(asked) == len(prepared.pauses) == pauses
    status = robot_run.status()
    assert status.state == "finished"
    assert status.share == 1.0
    assert read_journal(layered).status == "finished"
    assert (layered / "executed.csv").is_file()


def test_a_pen_change_answered_no_stops_the_run_there(layered: Path, robot_run: RobotRun) -> None:
    host = simulated_robot()
    prepared = robot_run.prepare(layered, host, ignore_realtime_kernel=True)
    outcome = robot_run.go(prepared, lambda _text: False)
    assert outcome.startswith("stopped: at the pause before stroke")
    assert 0.0 < robot_run.status().share < 1.0


def test_resume_goes_on_from_where_a_stopped_run_left_off(
    layered: Path, robot_run: RobotRun
) -> None:
    host = simulated_robot()
    prepared = robot_run.prepare(layered, host, ignore_realtime_kernel=True)
    robot_run.go(prepared, lambda _text: False)  # stopped at the first pen change
    stopped_at = read_journal(layered).drawn_sample
    resumed = robot_run.prepare(layered, host, ignore_realtime_kernel=True, resume=True)
    start = resumed.start_sample
    assert start is not None
    # Stopped pen up at the pause: it goes on at the next stroke's first sample, no ink
    # skipped between.
    stroke = read_planned(layered).stroke
    assert stroke is not None
    assert start > stopped_at
    assert stroke[start] >= 0
    assert np.all(stroke[stopped_at + 1 : start] < 0)
    outcome = robot_run.go(resumed, lambda _text: True)
    assert outcome == "the drawing is done"
    assert read_journal(layered).status == "finished"


def stopped_mid_run(
    robot_run: RobotRun, prepared: Prepared, while_running: Callable[[], None] = lambda: None
) -> tuple[list[str], float]:
    """Start the run in a thread, press Stop once 2% is drawn, wait for the run to end.

    Returns:
        What ``go`` returned, and how many of the plan's rows played after Stop.
    """
    done: list[str] = []
    thread = threading.Thread(target=lambda: done.append(robot_run.go(prepared, lambda _t: True)))
    thread.start()
    end = time.monotonic() + 60.0
    while robot_run.status().share < 0.02 and time.monotonic() < end:
        time.sleep(0.05)
    while_running()
    rows = len(prepared.plan.q_rad)
    at_stop = robot_run.status().share * rows
    robot_run.stop()
    thread.join(timeout=HANG_S)  # a bound on a hang only: a loaded machine runs slower
    assert not thread.is_alive()
    return done, robot_run.status().share * rows - at_stop


def test_one_run_at_a_time_and_stop_from_another_thread(layered: Path, robot_run: RobotRun) -> None:
    host = simulated_robot()
    prepared = robot_run.prepare(layered, host, ignore_realtime_kernel=True, dry_run=True)
    assert "a dry run, the pen 20 mm above the board" in prepared.question

    def refused_while_running() -> None:
        assert robot_run.status().state in ("running", "paused")
        with pytest.raises(pp.InfeasibleError, match="a run is on"):
            robot_run.prepare(layered, host, ignore_realtime_kernel=True)

    done, after_stop = stopped_mid_run(robot_run, prepared, refused_while_running)
    assert done == ["stopped: stopped from the studio"]
    assert robot_run.status().state == "stopped"
    # The arm stops within its deceleration, not at the next pause: at most a second of
    # the plan's rows played after the stop (a stop that missed the motion played on).
    assert after_stop <= ROBOT_RATE_HZ
    assert (layered / "executed-dry-run.csv").is_file()


def test_a_stop_that_misses_the_arm_is_sent_again_at_its_next_cycle(
    layered: Path, robot_run: RobotRun, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The first stop is lost (pressed as a part was starting, or the link dropped it): the
    # control loop's next cycle sees the stop and tells the arm again.
    host = simulated_robot()
    prepared = robot_run.prepare(layered, host, ignore_realtime_kernel=True, dry_run=True)
    sent: list[float] = []
    real = RobotRun._stop_robot

    def lossy(self: RobotRun) -> None:
        sent.append(time.monotonic())
        if len(sent) > 1:
            real(self)

    monkeypatch.setattr(RobotRun, "_stop_robot", lossy)
    done, after_stop = stopped_mid_run(robot_run, prepared)
    assert done == ["stopped: stopped from the studio"]
    assert len(sent) >= 2  # the lost one, then the one the control loop sent
    assert after_stop <= ROBOT_RATE_HZ
