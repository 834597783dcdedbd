"""``pandapen locate`` on franky-sim with a real board in its scene, a known way off.

The test starts its own franky-sim server (``franky_server.py``: the FR3 with a pen
and a board, the board's push on the pen logged each step) on 127.0.0.3: like the other
franky-sim tests it runs in CI and skips outside it unless ``PANDAPEN_TEST_ROBOT`` is set.
Then "HI" is drawn on the located board with ``execute --force-control``.
"""

from __future__ import annotations

import gc
import json
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from franky_server import serving_for_tests
from pandapen.planning.approach import READY_POSE_RAD
from pandapen.run.pen_force import misplaced_board
from pandapen_cli.main import cli

HOST = "127.0.0.3"
GUESS = pp.Board()
"""The board typed: the seed's vertical board."""
TRUE = misplaced_board(GUESS, 0.004, 2.0)
"""Where it is: 4 mm nearer and tilted 2 deg."""
SIM = ["--robot", "fr3", "--ignore-realtime-kernel", "--yes"]


FORCES = "forces.csv"
"""The server's log of the board's push on the pen, beside the scene's board file."""


@pytest.fixture(scope="module")
def board_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    yield from serving_for_tests(tmp_path_factory, "scene", HOST, TRUE, FORCES)


def test_locate_finds_a_board_4_mm_off_and_then_the_law_draws_on_it(
    board_server: Path, tmp_path: Path
) -> None:
    result = CliRunner().invoke(
        cli, ["locate", "--host", HOST, *SIM, "--out", str(tmp_path), "--json"]
    )
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    # Within 0.3 mm and 0.2 deg of where the board is, no probe pushing 10 N.
    assert report["offset_m"] == pytest.approx(0.004, abs=3e-4)
    assert report["tilt_deg"] == pytest.approx(2.0, abs=0.2)
    normal = np.asarray(report["normal"])
    angle = np.degrees(np.arccos(min(1.0, float(normal @ TRUE.normal_in_world))))
    assert angle < 0.2
    heights = (np.asarray(report["points"]) - TRUE.origin_in_world) @ TRUE.normal_in_world
    np.testing.assert_allclose(heights, 0.0, atol=3e-4)  # every point on the real board
    assert report["max_force_N"] < 10.0
    assert len(report["probes"]) == 5
    # The simulator's own push at each contact (its ideal estimate of the external wrench).
    assert max(p["robot_force_N"] for p in report["probes"]) < 10.0
    written = json.loads((tmp_path / "board.json").read_text())
    assert written["source"] == "located"
    # The drawing planned on it, and drawn with the pen-force law on the real board.
    board = tmp_path / "board.json"
    drawn = CliRunner().invoke(
        cli, ["draw", "--robot", "fr3", "--text", "HI", "--board", str(board), "--no-plot",
              "--out", str(tmp_path / "hi")],
    )  # fmt: skip
    assert drawn.exit_code == 0, drawn.output
    forces = board_server / FORCES
    forces.write_text("")
    gc.collect()  # locate's connection closed: the server takes one client at a time
    run = CliRunner().invoke(
        cli, ["execute", str(tmp_path / "hi"), "--host", HOST, "--ignore-realtime-kernel",
              "--yes", "--force-control", "--board", str(board), "--json"],
    )  # fmt: skip
    assert run.exit_code == 0, run.output
    executed = json.loads(run.stdout)
    assert executed["stopped"] is None
    assert executed["force_control"]["touching_cycles"] > 5000
    pushed = np.loadtxt(forces)
    pressed = pushed[pushed > 1.0]
    assert pressed.size > 5000
    assert float(np.median(pressed)) == pytest.approx(5.0, abs=0.5)
    assert float(pushed.max()) < 20.0


def test_locate_refuses_when_no_board_is_within_the_band(
    board_server: Path, tmp_path: Path
) -> None:
    from conftest import move_arm_to

    gc.collect()
    move_arm_to(HOST, tuple(READY_POSE_RAD))
    # Typed 40 mm nearer than it is: the probes go 15 mm beyond the guess and feel nothing.
    origin = GUESS.origin_in_world + 0.04 * GUESS.normal_in_world
    result = CliRunner().invoke(
        cli, ["locate", "--host", HOST, *SIM, "--points", "3", "--board-origin",
              ",".join(f"{v:.6f}" for v in origin), "--out", str(tmp_path)],
    )  # fmt: skip
    assert result.exit_code == 3, result.output
    assert "no board felt within 15 mm" in result.stderr
    assert not (tmp_path / "board.json").exists()
