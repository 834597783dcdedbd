"""board.json: written and read back, bad files refused, draw --board drawing on it."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.io import BoardRecord, board_file_text, read_board_file
from pandapen.run.pen_force import misplaced_board
from pandapen_cli.main import cli

GUESS = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0), (0.4, 0.3))


def test_a_board_file_reads_back_what_was_written(tmp_path: Path) -> None:
    board = misplaced_board(GUESS, 0.004, 2.0)
    points = board.to_world(np.array([[0.0, 0.0], [0.05, 0.0], [0.0, 0.05]]))
    record = BoardRecord(
        board, "located", 0.0012, points, np.array([1e-5, -2e-5, 1e-5]), 0.004, 2.0
    )
    path = tmp_path / "board.json"
    path.write_text(board_file_text(record))
    back = read_board_file(path)
    np.testing.assert_allclose(back.board.origin_in_world, board.origin_in_world, atol=1e-15)
    np.testing.assert_allclose(back.board.normal_in_world, board.normal_in_world, atol=1e-15)
    np.testing.assert_allclose(back.board.up_in_world, board.up_in_world, atol=1e-15)
    assert back.board.size_m == board.size_m
    np.testing.assert_allclose(back.points_in_world, points, atol=1e-15)
    assert (back.source, back.uncertainty_m, back.offset_m, back.tilt_deg) == (
        "located",
        0.0012,
        0.004,
        2.0,
    )


@pytest.mark.parametrize(
    ("text", "says"),
    [
        ("not json", "JSON"),
        ('{"origin": [0, 0, 0]}', "a board file"),
        ('{"format": "pandapen board 1", "origin": [0, 0], "normal": [-1, 0, 0], '
         '"up": [0, 0, 1], "size": [0.4, 0.3]}', "origin"),
        ('{"format": "pandapen board 1", "origin": [0.5, 0, NaN], "normal": [-1, 0, 0], '
         '"up": [0, 0, 1], "size": [0.4, 0.3]}', "origin"),
        ('{"format": "pandapen board 1", "origin": [0.5, 0, 0.5], "normal": [-1, 0, 0], '
         '"up": [0, 0, 1], "size": [0.4, 0.3], "uncertainty_m": 1}', "uncertainty"),
    ],
)  # fmt: skip
def test_a_file_that_is_not_a_board_file_is_refused_naming_what(
    tmp_path: Path, text: str, says: str
) -> None:
    path = tmp_path / "board.json"
    path.write_text(text)
    with pytest.raises(pp.InvalidParameterError, match=says):
        read_board_file(path)


@pytest.fixture(scope="module")
def located(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("board") / "board.json"
    board = misplaced_board(GUESS, 0.003, 1.0)
    path.write_text(board_file_text(BoardRecord(board, "located", 0.001, offset_m=0.003)))
    return path


def test_draw_on_a_board_file_plans_on_its_board_with_its_uncertainty_as_the_band(
    located: Path, tmp_path: Path
) -> None:
    result = CliRunner().invoke(
        cli, ["draw", "--text", "I", "--height", "0.02", "--board", str(located),
              "--no-plot", "--out", str(tmp_path)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    meta = json.loads((tmp_path / "drawing.json").read_text())
    board = read_board_file(located).board
    np.testing.assert_allclose(meta["board"]["origin"], board.origin_in_world, atol=1e-12)
    np.testing.assert_allclose(meta["board"]["normal"], board.normal_in_world, atol=1e-12)
    assert meta["touch_band_m"] == pytest.approx(0.001)
    assert "touch-down" in result.stdout


def test_a_board_file_and_a_typed_board_together_are_refused(located: Path) -> None:
    result = CliRunner().invoke(
        cli, ["draw", "--text", "I", "--board", str(located), "--board-origin", "0.5,0,0.5"]
    )
    assert result.exit_code == 2
    assert "--board" in result.stderr
    assert "one or the other" in result.stderr


def test_board_difference_is_the_offset_and_tilt_that_made_the_board() -> None:
    from pandapen.io import board_difference

    offset, tilt = board_difference(GUESS, misplaced_board(GUESS, -0.006, 1.5))
    assert offset == pytest.approx(-0.006, abs=1e-12)
    assert tilt == pytest.approx(1.5, abs=1e-9)


@pytest.fixture(scope="module")
def drawn(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("drawn")
    origin = ",".join(f"{v:g}" for v in GUESS.origin_in_world)
    result = CliRunner().invoke(
        cli, ["draw", "--text", "I", "--height", "0.02", "--board-origin", origin,
              "--board-normal", "-1,0,1", "--board-up", "1,0,1", "--board-size", "0.4,0.3",
              "--no-plot", "--out", str(out)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    return out


def test_check_and_execute_refuse_a_drawing_planned_on_another_board(
    drawn: Path, located: Path
) -> None:
    # The file's board is 3 mm nearer than the one the drawing was planned on, and sure
    # to 1 mm: the drawing is for another board.
    check = CliRunner().invoke(cli, ["check", str(drawn), "--board", str(located)])
    assert check.exit_code == 3
    assert "+3.0 mm along its normal" in check.stdout
    assert f"plan it again with draw --board {located}" in check.stdout
    run = CliRunner().invoke(
        cli, ["execute", str(drawn), "--host", "127.0.0.250", "--board", str(located), "--yes"]
    )
    assert run.exit_code == 3  # refused before connecting: not 4
    assert "planned on a board" in run.stderr
    # On its own board it holds.
    own = drawn / "own.json"
    own.write_text(board_file_text(BoardRecord(GUESS, "located", 0.001)))
    assert CliRunner().invoke(cli, ["check", str(drawn), "--board", str(own)]).exit_code == 0


def test_simulate_replays_against_a_board_files_board(drawn: Path, located: Path) -> None:
    pytest.importorskip("mujoco")
    result = CliRunner().invoke(
        cli, ["simulate", str(drawn), "--board", str(located), "--no-plot", "--json"]
    )
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["force_law"] is True  # a board elsewhere than planned: the law by default
    assert report["board_offset_mm"] == pytest.approx(3.0, abs=1e-6)
    assert report["board_tilt_error_deg"] == pytest.approx(1.0, abs=1e-6)
    assert report["force_median_N"] == pytest.approx(5.0, abs=0.5)
    both = CliRunner().invoke(
        cli, ["simulate", str(drawn), "--board", str(located), "--board-offset", "1"]
    )
    assert both.exit_code == 2
