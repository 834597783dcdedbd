"""What a first user hits with ``draw`` and ``check``: one clear line, and what to change."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen_cli.main import cli

TILTED = ("--board-origin", "0.5,0.1,0.45", "--board-normal", "-1,0,1", "--board-up", "1,0,1")
FAST = ("--rate", "50", "--no-plot")


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(cli, list(args))
    return result.exit_code, result.stdout, result.stderr


def test_text_the_font_lacks_is_refused_naming_the_characters(tmp_path: Path) -> None:
    code, stdout, stderr = run("draw", "--text", "Héllo ✓", *FAST, "--out", str(tmp_path))
    assert code == 2
    assert "'é'" in stderr
    assert "'✓'" in stderr
    assert stderr.count("\n") == 1
    assert stdout == ""
    assert list(tmp_path.iterdir()) == []


def test_an_svg_s_text_elements_and_fills_are_named_and_only_when_there(tmp_path: Path) -> None:
    svg = tmp_path / "label.svg"
    svg.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="100" height="50" viewBox="0 0 100 50">'
        '<path d="M 10 10 L 90 10 L 90 40" fill="none" stroke="black"/>'
        '<text x="20" y="30">Hi</text><text x="50" y="30">there</text></svg>'
    )
    code, _, stderr = run("draw", str(svg), "--width", "0.05", *TILTED, *FAST,
                          "--out", str(tmp_path / "out"))  # fmt: skip
    assert code == 0, stderr
    assert "2 text elements drawn in a single-stroke Hershey font" in stderr
    assert "fills" not in stderr  # the one path is not filled


def test_a_drawing_larger_than_its_board_is_refused_naming_both_sizes(tmp_path: Path) -> None:
    code, _, stderr = run("draw", "--text", "pandapen", "--width", "0.3", "--board-size",
                          "0.2,0.1", *FAST, "--out", str(tmp_path))  # fmt: skip
    assert code == 2
    assert "300.0 x" in stderr
    assert "200 x 100 mm" in stderr
    assert stderr.count("\n") == 1


def test_a_board_given_in_millimetres_gets_a_hint(tmp_path: Path) -> None:
    # Bad input (exit 2), said before any planning, not an infeasible board (exit 3).
    code, _, stderr = run("draw", "--text", "o", "--board-origin", "600,0,700", *FAST,
                          "--out", str(tmp_path / "out"))  # fmt: skip
    assert code == 2
    assert "these look like millimetres: give metres" in stderr
    assert not (tmp_path / "out").exists()


def test_a_normal_pointing_away_from_the_robot_says_to_flip_it(tmp_path: Path) -> None:
    code, stdout, _ = run("draw", "--text", "o", "--height", "0.02", "--board-origin",
                          "0.6,0,0.5", "--board-normal", "1,0,0", *FAST,
                          "--out", str(tmp_path))  # fmt: skip
    assert code == 3
    assert "points away from the robot" in stdout
    assert "flip it (-1,-0,-0)" in stdout or "flip it (-1,0,0)" in stdout


def test_a_refusal_names_the_first_failure_and_what_helps(tmp_path: Path) -> None:
    # The README's word pressed with 200 N: the wrist cannot hold J^T F.
    code, stdout, _ = run("draw", "--text", "pandapen", "--height", "0.04", *TILTED,
                          "--pen-force", "200", *FAST, "--out", str(tmp_path))  # fmt: skip
    assert code == 3
    assert "nothing written: drawing: q6 effort leaves [-12, 12] Nm" in stdout
    assert "what helps: a joint's torque is too high: a lower --pen-force" in stdout
    assert "--pen-force" in stdout
    assert list(tmp_path.iterdir()) == []


def test_options_that_never_work_are_not_offered() -> None:
    code, stdout, _ = run("draw", "--help")
    assert code == 0
    assert "seed-dh" not in stdout
    assert "seed|auto" not in stdout
    code, _, stderr = run("draw", "--text", "o", "--start", "seed")
    assert code == 2
    assert "a drawing takes auto or q1,...,q7" in stderr


def test_the_top_level_help_does_not_say_draw_locks_joint_3() -> None:
    _, stdout, _ = run("--help")
    text = " ".join(stdout.split())
    assert "seed's circle, with joint 3 locked at 0" in text
    assert "The Panda has joint 3 locked at 0" not in text


def test_check_re_checks_a_drawing_folder_for_the_robot(fr3_drawing: Path) -> None:
    code, stdout, _ = run("check", str(fr3_drawing))
    assert code == 0
    assert "holds the FR3's position and rate limits at 1 kHz" in stdout
    assert "approach" in stdout
    code, stdout, _ = run("check", str(fr3_drawing), "--robot", "panda", "--json")
    assert code == 3
    report = json.loads(stdout)
    assert report["feasible"] is False
    assert "planned for the fr3, not the panda" in report["first_failure"]


def test_a_library_call_writes_a_plan_as_the_folder_execute_reads(tmp_path: Path) -> None:
    from pandapen.io import read_planned, write_drawing_folder

    board = pp.Board((0.5, 0.1, 0.45), (-1, 0, 1), (1, 0, 1))
    plan = pp.plan_drawing(
        pp.text_drawing("i", height_m=0.02), board, pp.StrokeTiming(rate_hz=1000.0)
    )
    files = write_drawing_folder(plan, tmp_path)
    assert sorted(f.name for f in files) == [
        "approach.csv",
        "drawing.json",
        "drawing.parquet",
        "retreat.csv",
    ]
    back = read_planned(tmp_path)
    np.testing.assert_allclose(back.q_rad, plan.trace.q_rad, atol=1e-11)
    assert plan.approach is not None
    assert back.approach_q_rad is not None
    np.testing.assert_allclose(back.approach_q_rad, plan.approach.q_rad, atol=1e-11)
    assert back.approach_line_start == plan.approach.line_start
    assert back.feasible is True
    assert back.board is not None
    np.testing.assert_allclose(back.board.normal_in_world, board.normal_in_world, atol=1e-11)


@pytest.mark.parametrize("first", ["draw", "trace"])
def test_a_folder_never_mixes_two_runs_files(tmp_path: Path, first: str) -> None:
    draw = ("draw", "--text", "i", "--height", "0.02", *TILTED, *FAST, "--out", str(tmp_path))
    trace = ("trace", "--no-plot", "--out", str(tmp_path))
    runs = (draw, trace) if first == "draw" else (trace, draw)
    code, _, stderr = run(*runs[0])
    assert code == 0, stderr
    code, stdout, stderr = run(*runs[1])
    assert code == 0, stderr
    names = sorted(p.name for p in tmp_path.iterdir())
    if first == "draw":  # the circle's run replaced the drawing's files, and said so
        assert names == ["trace.csv"]
        assert "removed an earlier run's" in stdout or "removed an earlier run's" in stderr
    else:
        assert names == ["approach.csv", "drawing.json", "drawing.parquet", "retreat.csv"]
        assert "removed an earlier run's trace.csv" in stdout
