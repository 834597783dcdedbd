"""Collisions: the floor, the arm itself and the board, with pairs and times named."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import numpy as np
from click.testing import CliRunner

import pandapen as pp
from pandapen_cli.main import cli

# A configuration where link 2 and the pen overlap, the arm well above the floor.
FOLDED = [-2.709, -1.127, 0.0, -3.026, 0.372, 0.704, 1.545]


def held(trace: pp.Trace, q: list[float]) -> pp.Trace:
    return dataclasses.replace(trace, q_rad=np.repeat(np.array([q]), len(trace.t_s), axis=0))


def test_the_seed_circle_collides_with_nothing(model: pp.PenModel, seed_trace: pp.Trace) -> None:
    report = pp.check_collisions(model, seed_trace)
    assert report.ok
    clearance = {c.kind: c.distance_m for c in report.clearances}
    assert clearance["floor"] > 0.1
    assert clearance["self"] > 0.05
    # The pen's tip is on the board by design: the board's clearance is the arm's links'.
    board = next(c for c in report.clearances if c.kind == "board")
    assert "pen" not in board.pair
    assert board.distance_m > 0.05
    # Nor does the base, standing on the floor, or link 1 turning above it, say anything.
    floor = next(c for c in report.clearances if c.kind == "floor")
    assert not {"panda_link0_0", "panda_link1_0"} & set(floor.pair)


def test_equal_clearances_report_the_earliest_sample(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    # Held at one pose, every sample has the same distances: t = 0 for every kind.
    report = pp.check_collisions(model, held(seed_trace, list(seed_trace.q_rad[400])))
    assert {c.time_s for c in report.clearances} == {0.0}


def test_a_self_collision_names_the_pair_and_the_time(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    report = pp.check_collisions(model, held(seed_trace, FOLDED), board=False)
    assert report.first_collision is not None
    assert report.first_collision.kind == "self"
    assert set(report.first_collision.pair) == {"panda_link2_0", "pen"}
    assert report.first_collision.time_s == 0.0


def test_the_floor_is_a_plane_at_any_height(model: pp.PenModel, seed_trace: pp.Trace) -> None:
    report = pp.check_collisions(model, seed_trace, board=False)
    floor = next(c for c in report.clearances if c.kind == "floor")
    # Raising the floor by the clearance plus 1 cm makes that body hit it by 1 cm.
    raised = pp.check_collisions(model, seed_trace, floor_z_m=floor.distance_m + 0.01, board=False)
    assert raised.first_collision is not None
    hit = next(c for c in raised.clearances if c.kind == "floor")
    np.testing.assert_allclose(hit.distance_m, -0.01, atol=1e-6)


def test_a_board_through_the_arm_is_a_board_collision(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    # A large board standing through the elbow (x = 0.3 m), facing the robot.
    wall = pp.Board((0.3, 0.0, 0.6), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (1.0, 1.0))
    moved = dataclasses.replace(seed_trace, path=dataclasses.replace(seed_trace.path, board=wall))
    report = pp.check_collisions(model, moved)
    assert report.first_collision is not None
    assert report.first_collision.kind == "board"
    assert report.first_collision.pair[1] == "board"


def test_check_reports_the_floor_and_exits_3_for_the_large_circle(tmp_path: Path) -> None:
    result = CliRunner().invoke(cli, ["check", "--radius", "0.5", "--json"])
    assert result.exit_code == 3
    report = json.loads(result.stdout)
    assert report["collisions"]["first_collision"]["kind"] == "floor"
    # trace keeps its answer and warns.
    warned = CliRunner().invoke(
        cli, ["trace", "--radius", "0.5", "--no-plot", "--out", str(tmp_path)]
    )
    assert warned.exit_code == 0
    assert "warning: floor collision: panda_link6_0 collides with floor" in warned.stderr


def test_draw_below_the_floor_is_refused_naming_the_floor(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = CliRunner().invoke(
        cli,
        ["draw", "--text", "Hi", "--height", "0.05", "--board-origin", "0.5,0,-0.05",
         "--board-normal", "0,0,1", "--board-up", "1,0,0", "--rate", "50", "--out", str(out)],
    )  # fmt: skip
    assert result.exit_code == 3
    assert "first: floor collision: pen collides with floor" in result.stdout
    assert not out.exists()
