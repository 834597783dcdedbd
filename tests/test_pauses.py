"""Pauses for pen changes and refills: where they fall, the plan's rest, the run waiting there."""

from __future__ import annotations

import itertools
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from conftest import TILTED
from pandapen.io.planned import read_planned
from pandapen.run.execution import ExecutionRecord
from pandapen.run.journal import read_journal
from pandapen.run.pauses import AT_A_PAUSE, play_with_pauses, stream_pauses
from pandapen.run.preflight import RunStream
from pandapen_cli.main import cli
from test_execute import SIM, simulated_robot

TWO_PENS = """<svg xmlns="http://www.w3.org/2000/svg"
  xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape"
  width="40mm" height="20mm" viewBox="0 0 40 20">
  <g inkscape:groupmode="layer" inkscape:label="Black" id="layer1">
    <path d="M 2 18 L 10 2 L 18 18" fill="none" stroke="black"/>
  </g>
  <g inkscape:groupmode="layer" inkscape:label="Red" id="layer2">
    <circle cx="30" cy="10" r="7" fill="none" stroke="#e00000"/>
  </g>
</svg>
"""


def _strokes(lengths: list[float]) -> pp.Drawing:
    """Horizontal strokes of these lengths, one above the other [m]."""
    return pp.drawing_from_polylines(
        [[(0.0, 0.01 * k), (length, 0.01 * k)] for k, length in enumerate(lengths)]
    )


@pytest.mark.parametrize("split_m", [0.02, 0.05, 0.11])
def test_a_refill_comes_before_the_stroke_that_would_pass_the_split(split_m: float) -> None:
    rng = np.random.default_rng(7)
    lengths = list(rng.uniform(0.002, 0.04, 40))
    drawing = pp.with_pauses(_strokes(lengths), split_every_m=split_m)
    cuts = [0, *(p.before_stroke for p in drawing.pauses), len(lengths)]
    for a, b in itertools.pairwise(cuts):
        chunk = lengths[a:b]
        # Within the split (or one stroke longer than it, drawn whole)...
        assert sum(chunk) <= split_m + 1e-12 or len(chunk) == 1
        # ...and no earlier than it must: the next stroke would have passed it.
        if b < len(lengths):
            assert sum(chunk) + lengths[b] > split_m
    for pause in drawing.pauses:
        assert pause.reason == "refill"
        ink = sum(lengths[max(c for c in cuts if c < pause.before_stroke) : pause.before_stroke])
        assert pause.ink_before_m == pytest.approx(ink, abs=1e-12)


def test_a_pen_change_comes_before_each_layer_but_the_first(tmp_path: Path) -> None:
    svg = tmp_path / "pens.svg"
    svg.write_text(TWO_PENS)
    drawing = pp.with_pauses(pp.svg_drawing(svg, width_m=0.04, by_layer=True), between_layers=True)
    assert [(p.before_stroke, p.reason) for p in drawing.pauses] == [(1, "pen change")]
    assert drawing.pauses[0].layer.describe() == 'layer 2 "Red" (red, #e00000)'
    with pytest.raises(pp.InvalidParameterError, match="split-every"):
        pp.with_pauses(drawing, split_every_m=-1.0)


@pytest.fixture(scope="module")
def two_pens(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The two-layer drawing planned at 1 kHz with a pause between its layers, on the FR3."""
    folder = tmp_path_factory.mktemp("pens")
    svg = folder / "pens.svg"
    svg.write_text(TWO_PENS)
    out = folder / "out"
    result = CliRunner().invoke(
        cli,
        ["draw", str(svg), "--width", "0.04", "--robot", "fr3", *TILTED, "--rate", "1000",
         "--pause-between-layers", "--no-plot", "--out", str(out)],
    )  # fmt: skip
    assert result.exit_code == 0, result.stderr
    assert 'before stroke 1: pen change: the drawing goes on with layer 2 "Red"' in result.stdout
    return out


def test_the_plan_rests_pen_up_above_the_next_stroke_at_a_pause(two_pens: Path) -> None:
    plan = read_planned(two_pens)
    assert plan.board is not None
    assert plan.tip_in_world is not None
    assert plan.stroke is not None
    (pause,) = plan.pauses
    k = pause.sample
    assert pause.pause.before_stroke == 1
    # At rest (joint speed from the neighbours' difference) at the lift height...
    np.testing.assert_allclose((plan.q_rad[k + 1] - plan.q_rad[k - 1]) * 500.0, 0.0, atol=1e-6)
    uv, height = plan.board.to_board(plan.tip_in_world[k : k + 1])
    assert height[0] == pytest.approx(0.01, abs=1e-6)
    # ...above the start of the stroke it goes on with.
    first = int(np.flatnonzero(plan.stroke == 1)[0])
    start_uv, start_height = plan.board.to_board(plan.tip_in_world[first : first + 1])
    np.testing.assert_allclose(uv, start_uv, atol=1e-6)
    assert start_height[0] == pytest.approx(0.0, abs=1e-6)
    # Between the strokes the pen is up, never above the lift.
    _, between = plan.board.to_board(plan.tip_in_world[k - 200 : first])
    assert between.max() <= 0.01 + 1e-6
    assert plan.contact is not None
    assert plan.contact[k] == 0.0


def _stream(rows: int) -> RunStream:
    q = np.outer(np.linspace(0.0, 1.0, rows), np.ones(7))
    return RunStream(
        q, np.ones(rows), 0, None, np.zeros(rows), np.arange(rows, dtype=np.int64)
    )  # fmt: skip


class _Arm:
    """A robot whose measured joints are what the last part commanded."""

    def __init__(self) -> None:
        self.q = np.zeros(7)

    @property
    def state(self) -> Any:
        return type("State", (), {"q": self.q})()


def _player(arm: _Arm, parts: list[tuple[int, int]]) -> Any:
    def play_part(part: RunStream, follow: Any) -> ExecutionRecord:
        count = len(part.q_rad) + 5  # a hold of 5 cycles after the last row
        sample = np.minimum(np.arange(1, count + 1), len(part.q_rad) - 1)
        for k in sample if follow is not None else []:
            follow(int(k), part.q_rad[k])
        arm.q = part.q_rad[-1]
        parts.append((int(part.plan_sample[0]), int(part.plan_sample[-1])))  # type: ignore[index]
        q = part.q_rad[sample]
        return ExecutionRecord(np.arange(count) / 1000.0, sample, q, q, np.zeros_like(q), None)

    return play_part


def _seen(seen: list[Any], pause: Any) -> bool:
    seen.append(pause)
    return True


def test_a_run_is_played_in_parts_that_meet_at_its_pauses(two_pens: Path) -> None:
    plan = read_planned(two_pens)
    stream = _stream(len(plan.q_rad))
    stream = RunStream(plan.q_rad, stream.phase, 0, None, stream.contact, stream.plan_sample)
    pauses = stream_pauses(stream, plan)
    assert [p.row for p in pauses] == [plan.pauses[0].sample]
    arm, parts, seen, rows = _Arm(), list[tuple[int, int]](), list[Any](), list[int]()
    arm.q = plan.q_rad[0]
    record, waited = play_with_pauses(
        arm, stream, pauses, _player(arm, parts), lambda p: _seen(seen, p),
        lambda k, q: rows.append(k),
    )  # fmt: skip
    row = pauses[0].row
    assert parts == [(0, row), (row, len(plan.q_rad) - 1)]
    assert len(seen) == 1
    assert len(waited) == 1
    assert record.stopped is None
    # One run's record: the whole stream's rows in order, the first part's hold left out.
    assert np.all(np.diff(record.sample) >= 0)
    assert record.sample[-1] == len(plan.q_rad) - 1
    assert np.count_nonzero(record.sample == row) == 1
    assert np.all(np.diff(record.t_s) > 0)
    assert rows[-1] == len(plan.q_rad) - 1


def test_a_run_stops_at_a_pause_when_asked_or_when_the_arm_was_moved(two_pens: Path) -> None:
    plan = read_planned(two_pens)
    stream = RunStream(
        plan.q_rad, np.ones(len(plan.q_rad)), 0, None, np.zeros(len(plan.q_rad)),
        np.arange(len(plan.q_rad), dtype=np.int64),
    )  # fmt: skip
    pauses = stream_pauses(stream, plan)
    arm, parts = _Arm(), list[tuple[int, int]]()
    record, _ = play_with_pauses(arm, stream, pauses, _player(arm, parts), lambda p: False)
    assert record.stopped is not None
    assert record.stopped.startswith(AT_A_PAUSE)
    assert len(parts) == 1
    assert record.sample[-1] == pauses[0].row

    def nudged(pause: Any) -> bool:
        arm.q = arm.q + 0.01  # someone moved the arm while changing the pen
        return True

    record, _ = play_with_pauses(arm, stream, pauses, _player(arm, []), nudged)
    assert record.stopped is not None
    assert "the arm moved 0.01 rad during the pause" in record.stopped


def test_a_two_layer_drawing_pauses_once_on_franky_sim_and_goes_on(two_pens: Path) -> None:
    import gc

    host = simulated_robot()
    gc.collect()  # no connection of an earlier test left to close (and stop the arm) mid-run
    command = ["execute", str(two_pens), "--host", host, *SIM, "--json"]
    result = CliRunner().invoke(cli, command, input="\n")
    assert result.exit_code == 0, result.output
    prompts = result.stderr.count("paused, the pen 10 mm above the board")
    assert prompts == 1, result.stderr
    assert 'layer 2 "Red" (red, #e00000)' in result.stderr
    report = json.loads(result.stdout)
    assert report["stopped"] is None
    assert report["final_deviation_rad"] < 0.01, report
    assert [p["before_stroke"] for p in report["pauses"]] == [1]
    assert report["pauses"][0]["waited_s"] >= 0.0
    # The robot's time leaves the wait out: it is the plan's within 5%.
    assert report["measured_duration_s"] == pytest.approx(report["planned_duration_s"], rel=0.05)
    # At the end of input the run stops at the pause, and --resume goes on to the end.
    stopped = CliRunner().invoke(cli, ["execute", str(two_pens), "--host", host, *SIM], input="")
    assert stopped.exit_code == 1
    assert "stopped at the pause before stroke 1, as asked" in stopped.stderr
    assert "--resume' goes on" in stopped.stderr
    assert read_journal(two_pens).status.startswith("stopped: at the pause")
    resumed = CliRunner().invoke(
        cli, ["execute", str(two_pens), "--host", host, *SIM, "--resume", "--json"], input=""
    )
    assert resumed.exit_code == 0, resumed.output
    report = json.loads(resumed.stdout)
    plan = read_planned(two_pens)
    assert plan.stroke is not None
    assert report["resumed_from_sample"] == int(np.flatnonzero(plan.stroke == 1)[0])
    assert report["pauses"] == []
    assert report["final_deviation_rad"] < 0.01
    assert read_journal(two_pens).status == "finished"
