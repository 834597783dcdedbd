"""Going on after a stop: the journal, killed outright, and --resume on franky-sim."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner

from conftest import TILTED, drawn_folder, on_a_terminal
from pandapen.io.planned import read_planned
from pandapen.run.journal import (
    JournalRecord,
    along_strokes,
    drawing_hash,
    read_journal,
    resume_sample,
)
from pandapen_cli.main import cli
from test_execute import SIM, simulated_robot


@pytest.fixture(scope="module")
def word(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return drawn_folder(
        tmp_path_factory.mktemp("word"), "--robot", "fr3", "--text", "Hi", "--height", "0.03",
        *TILTED, "--rate", "1000",
    )  # fmt: skip


def _run_to_its_end(word: Path, *flags: str) -> dict[str, Any]:
    """``execute`` on franky-sim with these flags: it ends, unstopped, at the plan's end."""
    host = simulated_robot()
    result = CliRunner().invoke(cli, ["execute", str(word), "--host", host, *SIM, *flags, "--json"])
    assert result.exit_code == 0, result.output
    report: dict[str, Any] = json.loads(result.stdout)
    assert report["stopped"] is None
    assert report["final_deviation_rad"] < 0.01
    return report


def test_a_resume_starts_the_overlap_back_along_the_stroke(word: Path) -> None:
    plan = read_planned(word)
    assert plan.stroke is not None
    assert plan.tip_in_world is not None
    along = along_strokes(plan.tip_in_world, plan.stroke)
    middle = int(np.flatnonzero(plan.stroke == 1)[200])
    record = JournalRecord(drawing_hash(word), middle, 1, float(along[middle]), "running", 1.0)
    back = resume_sample(record, plan.stroke, along, 0.002)
    assert plan.stroke[back] == 1
    np.testing.assert_allclose(along[middle] - along[back], 0.002, atol=1e-4)
    # Off the board (a hop), it goes on from the next stroke's first sample.
    hop = int(np.flatnonzero(plan.stroke < 0)[len(plan.stroke) // 3])
    off = JournalRecord(record.drawing_sha256, hop, -1, 0.0, "running", 1.0)
    nxt = resume_sample(off, plan.stroke, along, 0.002)
    assert plan.stroke[nxt] >= 0
    assert plan.stroke[nxt - 1] < 0


def test_a_drawing_killed_at_40_percent_resumes_to_its_end(word: Path) -> None:
    host = simulated_robot()
    env = dict(os.environ)
    command = [sys.executable, "-m", "pandapen", "execute", str(word), "--host", host, *SIM]
    meta = json.loads((word / "drawing.json").read_text())
    process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    # Wait until the journal says the drawing is 40% through with the pen down on a
    # stroke, then kill it outright: the pen is left on the board.
    plan = read_planned(word)
    assert plan.stroke is not None
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline:
        try:
            drawn = read_journal(word).drawn_sample
            if drawn > 0.4 * len(plan.q_rad) and plan.stroke[drawn] >= 0:
                break
        except Exception:  # not written yet
            pass
        time.sleep(0.005)
    process.send_signal(signal.SIGKILL)
    process.wait()
    record = read_journal(word)  # consistent on disk: the last complete record
    assert record.status == "running"
    assert 0.35 * len(plan.q_rad) < record.drawn_sample < 0.7 * len(plan.q_rad)
    assert record.drawing_sha256 == drawing_hash(word)
    assert meta["rate_hz"] == 1000.0
    assert plan.stroke[record.drawn_sample] >= 0  # stopped mid-stroke
    report = _run_to_its_end(word, "--resume")
    start = report["resumed_from_sample"]
    # Every planned pen-down sample drawn by one run or the other: none between where the
    # first stopped and where the second starts (a hop's, if any)...
    assert not (plan.stroke[record.drawn_sample + 1 : start] >= 0).any()
    # ...and the ink drawn twice at most 3 mm: from the resume's start to where the first
    # run's journal says it had reached (the journal is at most 20 ms behind the arm).
    assert plan.tip_in_world is not None
    along = along_strokes(plan.tip_in_world, plan.stroke)
    twice = along[record.drawn_sample] - along[start] if plan.stroke[start] >= 0 else 0.0
    assert twice <= 0.003
    assert read_journal(word).status == "finished"
    # A changed drawing is refused.
    (word / "drawing.json").write_text((word / "drawing.json").read_text() + " ")
    refused = CliRunner().invoke(cli, ["execute", str(word), "--host", host, *SIM, "--resume"])
    assert refused.exit_code == 2
    assert "changed since it ran" in refused.output


def test_a_dry_run_raises_every_sample_along_the_normal(word: Path) -> None:
    from pandapen.robot.loading import load_model
    from pandapen.run.dry_run import raised_plan

    plan = read_planned(word)
    raised = raised_plan(plan, 0.01)
    assert plan.board is not None
    model = load_model(plan.pen_length_m, plan.pen_mass_kg, {}, robot=plan.robot)
    before, after = model.pen_tip_positions(plan.q_rad), model.pen_tip_positions(raised.q_rad)
    np.testing.assert_allclose(after - before, np.tile(0.01 * plan.board.normal_in_world,
                                                       (len(before), 1)), atol=1e-8)  # fmt: skip
    # The pen still points into the board at every sample (its axis is kept).
    axis = [model.pen_tip_pose(q)[1][:, 2] for q in raised.q_rad[::500]]
    np.testing.assert_allclose(axis, np.tile(-plan.board.normal_in_world, (len(axis), 1)),
                               atol=1e-8)  # fmt: skip
    assert raised.contact is not None
    assert not raised.contact.any()
    # A smooth shift: the joints move as little more than the plan's own steps.
    steps = np.abs(np.diff(raised.q_rad, axis=0)).max()
    assert steps < 2.0 * np.abs(np.diff(plan.q_rad, axis=0)).max() + 1e-6


def test_a_dry_run_plays_on_franky_sim_with_the_pen_above_the_board(word: Path) -> None:
    report = _run_to_its_end(word, "--dry-run", "0.01")
    assert report["dry_run_m"] == 0.01


def test_force_control_runs_on_franky_sim_and_bounds_its_search(word: Path) -> None:
    # franky-sim has no board: the law presses on nothing, searches at most 10 mm beyond
    # where the board was planned, and the run goes on to its end. What it cannot show:
    # the force on a real board (simulate shows it in MuJoCo).
    law = _run_to_its_end(word, "--force-control")["force_control"]
    assert -0.0101 <= law["deepest_offset_m"] <= -0.005


def test_execute_shows_its_progress_on_a_terminal_and_never_in_json(word: Path) -> None:
    host = simulated_robot()
    command = ["execute", str(word), "--host", host, *SIM]
    _, shown = on_a_terminal(command)
    plan = read_planned(word)
    assert plan.stroke is not None
    count = int(plan.stroke.max()) + 1
    assert "drawing" in shown
    assert f"stroke 1 of {count}" in shown  # what it is drawing, as it goes
    assert f"stroke {count} of {count}" in shown
    # The time left by the plan's clock, never click's guess from the bar's pace (which
    # read minutes for a run of seconds while the approach drew no sample).
    left = [int(s) for s in re.findall(r"(\d+) s left", shown)]
    planned_s = (
        len(plan.q_rad) + (0 if plan.retreat_q_rad is None else len(plan.retreat_q_rad))
    ) / 1e3
    assert left
    assert max(left) <= planned_s + 1
    assert "eta" not in shown.lower()
    stdout, shown = on_a_terminal([*command, "--json"])
    assert "stroke" not in shown
    assert json.loads(stdout)["stopped"] is None


def test_a_journal_left_by_an_interrupt_or_a_signal_says_it_stopped(word: Path) -> None:
    from pandapen.run.journal import Journal

    plan = read_planned(word)
    assert plan.stroke is not None
    assert plan.tip_in_world is not None
    along = along_strokes(plan.tip_in_world, plan.stroke)
    samples = np.arange(len(plan.q_rad))
    for error, said in ((KeyboardInterrupt(), "interrupted"), (RuntimeError("lost"), "lost")):
        with pytest.raises(type(error)), Journal(word, plan.q_rad, plan.stroke, along, samples):
            raise error
        assert read_journal(word).status == f"stopped: {said}"
    (word / "execute.journal.json").unlink()


def test_sigterm_during_a_run_leaves_a_journal_that_says_so(word: Path) -> None:
    host = simulated_robot()
    command = [sys.executable, "-m", "pandapen", "execute", str(word), "--host", host, *SIM]
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    plan = read_planned(word)
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline:
        try:
            if read_journal(word).drawn_sample > 0.2 * len(plan.q_rad):
                break
        except Exception:  # not written yet
            pass
        time.sleep(0.01)
    process.send_signal(signal.SIGTERM)
    _, stderr = process.communicate(timeout=60)
    assert process.returncode == 143, stderr
    assert read_journal(word).status == "stopped: terminated (SIGTERM)"
