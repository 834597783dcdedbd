"""``pandapen draw``: files, JSON, the refusal to write an unsafe trajectory, bad input."""

from __future__ import annotations

import json
import shlex
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.io import SAMPLE_TABLES, read_samples
from pandapen_cli.main import cli

SHAPES = Path(__file__).parent / "data" / "shapes.svg"
TILTED = ("--board-origin", "0.5,0.1,0.45", "--board-normal", "-1,0,1", "--board-up", "1,0,1")


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(cli, list(args))
    return result.exit_code, result.stdout, result.stderr


@pytest.fixture(scope="module")
def drawn(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    out = tmp_path_factory.mktemp("draw")
    code, stdout, stderr = run(
        "draw", "--text", "Hi", "--height", "0.03", *TILTED, "--rate", "100", "--json",
        "--out", str(out),
    )  # fmt: skip
    assert code == 0, stderr
    return out, json.loads(stdout)


def test_draw_writes_the_drawing_table_its_figures_and_json(
    drawn: tuple[Path, dict[str, Any]],
) -> None:
    out, report = drawn
    assert sorted(p.name for p in out.iterdir()) == [
        "approach.csv",
        "drawing.json",
        "drawing.parquet",
        "drawing.png",
        "feasibility.png",
        "retreat.csv",
    ]
    header, table = read_samples(out / "drawing.parquet")
    names = [f"q{j}" for j in range(1, 8)]
    assert header == [
        "t", *names, *[f"qd{j}" for j in range(1, 8)], "x", "y", "z", "x_des", "y_des", "z_des",
        "pen_down", "stroke", "contact", *[f"tau{j}" for j in range(1, 8)],
        *[f"tau_contact{j}" for j in range(1, 8)],
    ]  # fmt: skip
    assert report["sample_columns"] == header
    np.testing.assert_allclose(np.array(report["samples"]), table, rtol=1e-11, atol=1e-12)
    down, stroke = table[:, header.index("pen_down")], table[:, header.index("stroke")]
    assert set(down) == {0.0, 1.0}
    assert ((stroke >= 0) == (down == 1)).all()
    assert report["stroke_count"] == len(report["strokes"]) == int(stroke.max()) + 1
    board = pp.Board(report["board"]["origin"], report["board"]["normal"], report["board"]["up"])
    _, height = board.to_board(table[:, header.index("x") : header.index("x") + 3])
    assert np.abs(height[down == 1]).max() < 1e-9
    assert report["feasibility"]["feasible"] is True
    assert report["max_position_error_m"] < 1e-9
    assert report["duration_s"] == pytest.approx(table[-1, 0])
    # The contact torque is -J^T F with the board pushing back on the pen along its normal.
    arm = pp.load_model(locked_joints={})
    q = table[:, header.index("q1") : header.index("q1") + 7]
    contact = table[:, header.index("tau_contact1") : header.index("tau_contact1") + 7]
    share = table[:, header.index("contact")]
    force = report["pen_force_N"] * np.array(report["board"]["normal"])
    for k in (int(np.argmax(share)), int(np.argmin(share))):
        expected = -arm.pen_tip_jacobian(q[k])[:3].T @ (share[k] * force)
        np.testing.assert_allclose(contact[k], expected, atol=1e-9)


def test_board_points_fit_the_board_and_report_the_residual(tmp_path: Path) -> None:
    truth = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))
    points = truth.to_world(np.array([[0.0, 0.0], [0.2, 0.0], [0.05, 0.1], [-0.1, 0.05]]))
    text = ";".join(",".join(f"{v:.9f}" for v in p) for p in points)
    code, stdout, stderr = run(
        "draw", "--text", "o", "--height", "0.02", "--board-points", text, "--rate", "50",
        "--no-plot", "--out", str(tmp_path),
    )  # fmt: skip
    assert code == 0, stderr
    assert "board fitted to 4 points: residual up to" in stdout


def test_an_infeasible_drawing_exits_3_and_writes_nothing(tmp_path: Path) -> None:
    # Out of reach: the board 1.5 m away. A refusal has one shape, whatever its cause: the
    # summary says why on stdout (the JSON object with --json), and nothing is written.
    out = str(tmp_path / "out")
    code, stdout, stderr = run("draw", "--text", "Hi", "--board-origin", "1.5,0,0.5", "--out", out)
    assert code == 3
    assert stderr == ""
    assert stdout.startswith("NOT feasible: the drawing is out of reach")
    assert "mm on the board" in stdout
    assert "nothing written" in stdout
    assert not any((tmp_path / "out" / name).exists() for name in SAMPLE_TABLES.values())
    code, stdout, _ = run("draw", "--text", "Hi", "--board-origin", "1.5,0,0.5", "--out", out,
                          "--json")  # fmt: skip
    assert code == 3
    report = json.loads(stdout)
    assert report["feasible"] is False
    assert "out of reach" in report["first_failure"]
    assert report["files"] == []


def test_a_limit_broken_refuses_the_file_unless_allowed(tmp_path: Path) -> None:
    # A board tilted 27 degrees, low and close, planned the seed's way (joint 3 locked):
    # the best start found nears a singularity (the condition number passes 30). With all
    # seven joints, the default, it draws.
    common = (
        "draw", "--text", "Hi", "--height", "0.05", "--board-origin", "0.55,0,0.35",
        "--board-normal", "-1,0,0.5", "--board-up", "1,0,1", "--rate", "100", "--no-plot",
        "--lock-joint3",
    )  # fmt: skip
    code, stdout, _ = run(*common, "--out", str(tmp_path / "refused"))
    assert code == 3
    assert "nothing written" in stdout
    assert not (tmp_path / "refused").exists()
    code, stdout, _ = run(*common, "--allow-infeasible", "--json", "--out", str(tmp_path / "kept"))
    assert code == 3
    assert json.loads(stdout)["feasibility"]["feasible"] is False
    assert (tmp_path / "kept" / "drawing.parquet").is_file()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("no-such.svg",), "existing"),
        ((str(SHAPES), "--text", "a"), "one of them"),
        ((), "one of them"),
        (("--text", ""), "non-empty"),
        (("--text", "a", "--font", "nope"), "futural"),
        (("--text", "a", "--board-normal", "0,0,0"), "non-zero"),
        (("--text", "a", "--board-up", "-2,0,0"), "not parallel"),
        (("--text", "a", "--board-points", "0.5,0,0.4;0.5,0.1,0.4;0.5,0.2,0.4"), "collinear"),
        (("--text", "a", "--board-points", "0.5,0,0.4;0.5,0.1,0.4"), "at least 3"),
        (("--text", "a", "--width", "-1"), "> 0"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(
    tmp_path: Path, args: tuple[str, ...], message: str
) -> None:
    code, stdout, stderr = run("draw", *args, "--out", str(tmp_path / "out"))
    assert code == 2, stderr
    assert stderr.count("\n") == 1
    assert message in stderr
    assert "Traceback" not in stderr
    assert stdout == ""
    assert not any((tmp_path / "out" / name).exists() for name in SAMPLE_TABLES.values())


def test_snapshot_of_a_drawing_is_written_with_its_files(tmp_path: Path) -> None:
    snapshot = tmp_path / "arm.png"
    code, _, stderr = run(
        "draw", str(SHAPES), "--width", "0.05", *TILTED, "--rate", "50", "--no-plot",
        "--snapshot", str(snapshot), "--out", str(tmp_path / "out"),
    )  # fmt: skip
    assert code == 0, stderr
    assert "warning: 1 filled shape hatched every 0.50 mm at 45 deg" in stderr
    assert snapshot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_ros2_export_reads_back_as_a_joint_trajectory_message(tmp_path: Path) -> None:
    from rosbags.typesys import Stores, get_typestore
    from ruamel.yaml import YAML

    code, _, stderr = run(
        "draw", "--robot", "fr3", "--text", "i", "--height", "0.02", *TILTED, "--rate", "1000",
        "--no-plot", "--export", "ros2", "--out", str(tmp_path),
    )  # fmt: skip
    assert code == 0, stderr
    data = YAML(typ="safe").load((tmp_path / "drawing.ros2.yaml").read_text())
    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    points = [
        types["trajectory_msgs/msg/JointTrajectoryPoint"](
            positions=np.array(p["positions"]),
            velocities=np.array(p["velocities"]),
            accelerations=np.array(p["accelerations"]),
            effort=np.array(p["effort"], dtype=np.float64),
            time_from_start=types["builtin_interfaces/msg/Duration"](**p["time_from_start"]),
        )
        for p in data["points"]
    ]
    header = types["std_msgs/msg/Header"](
        stamp=types["builtin_interfaces/msg/Time"](**data["header"]["stamp"]),
        frame_id=data["header"]["frame_id"],
    )
    message = types["trajectory_msgs/msg/JointTrajectory"](
        header=header, joint_names=data["joint_names"], points=points
    )
    name = "trajectory_msgs/msg/JointTrajectory"
    back: Any = store.deserialize_cdr(store.serialize_cdr(message, name), name)
    assert back.joint_names == [f"fr3_joint{j}" for j in range(1, 8)]
    _, table = read_samples(tmp_path / "drawing.parquet")
    positions = np.array([p.positions for p in back.points])
    np.testing.assert_allclose(positions, table[:, 1:8], atol=1e-11)
    times = np.array(
        [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in back.points]
    )
    np.testing.assert_allclose(times, table[:, 0], atol=1e-9)
    # Central differences, and at rest (exactly 0) at both ends: the arm stands still.
    velocities = np.array([p.velocities for p in back.points])
    central = (table[2:, 1:8] - table[:-2, 1:8]) / 2e-3
    np.testing.assert_allclose(velocities[1:-1], central, atol=1e-6)
    assert not velocities[[0, -1]].any()
    assert not table[[0, -1], 8:15].any()  # the samples' qd1..qd7 too


def test_a_board_only_ill_conditioned_starts_reach_says_so_and_the_band_can_be_raised(
    tmp_path: Path,
) -> None:
    # On this board every start the search finds has a condition number above 30: draw
    # refuses, says that every other limit holds, and with the bands raised it writes.
    board = ("--board-origin", "0.6,-0.2,0.6", "--board-normal", "-1,0.3,0.2",
             "--board-up", "0,0,1")  # fmt: skip
    common = ("draw", "--text", "o", "--height", "0.02", *board, "--timing", "optimal",
              "--rate", "100", "--no-plot", "--lock-joint3", "--out", str(tmp_path))  # fmt: skip
    code, stdout, _ = run(*common)
    assert code == 3
    assert "every limit holds but the conditioning" in stdout
    assert "--halt-condition raises the band" in stdout
    assert not (tmp_path / "drawing.parquet").exists()
    code, stdout, stderr = run(*common, "--halt-condition", "120", "--slowdown-condition", "60")
    assert code == 0, stderr
    assert "FEASIBLE" in stdout
    assert (tmp_path / "drawing.parquet").exists()
    code, _, stderr = run(*common, "--halt-condition", "10")
    assert code == 2
    assert "--slowdown-condition" in stderr


def test_an_infeasible_ros2_export_says_so_in_its_first_line(tmp_path: Path) -> None:
    code, _, _ = run(
        "draw", "--text", "o", "--height", "0.02", "--floor-z", "0.5", "--rate", "100",
        "--no-plot", "--allow-infeasible", "--export", "ros2", "--out", str(tmp_path),
    )  # fmt: skip
    assert code == 3
    first = (tmp_path / "drawing.ros2.yaml").read_text().splitlines()[0]
    # The approach meets the raised floor first (the drawing would too).
    assert first.startswith("# NOT feasible on a real Panda: approach: floor collision")


def test_the_docs_second_example_draws_as_written() -> None:
    # pandapen draw examples/svg/logo.svg --width 0.12 --board-points "..." (docs), from
    # the repository's root: the logo ships in examples/, the board is touched at three
    # corners of a whiteboard 0.6 m ahead.
    root = Path(__file__).resolve().parents[1]
    page = (root / "docs" / "draw.md").read_text()
    line = next(x for x in page.splitlines() if x.startswith("pandapen draw examples/svg/logo"))
    words = shlex.split(line)[1:]  # draw, the file, the options
    words[1] = str(root / words[1])  # the example's path, from the root
    with tempfile.TemporaryDirectory() as out:
        result = CliRunner().invoke(cli, [*words, "--no-plot", "--out", out])
    assert result.exit_code == 0, result.stdout + result.stderr
    assert "FEASIBLE on a real Panda" in result.stdout


def test_draw_shows_its_progress_on_a_terminal_and_never_in_json(tmp_path: Path) -> None:
    from conftest import on_a_terminal

    arguments = ["draw", "--text", "o", "--height", "0.02", "--rate", "50", "--no-plot",
                 "--out", str(tmp_path)]  # fmt: skip
    _, shown = on_a_terminal(arguments)
    assert "planning" in shown
    stdout, shown = on_a_terminal([*arguments, "--json"])
    assert "planning" not in shown
    assert json.loads(stdout)["feasible"] is True


def test_a_path_that_cannot_be_followed_is_a_refusal_with_what_helps(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import pandapen_cli.draw as draw_command

    def cannot(options: object, progress: object = None) -> None:
        raise pp.TrackingError(
            1.0, 100, 0.01, "the path cannot be followed within the joint limits from this start"
        )

    monkeypatch.setattr(draw_command, "plan_from_options", cannot)
    monkeypatch.setattr(draw_command, "_add_nearby", lambda *args: None)
    result = CliRunner().invoke(cli, ["draw", "--text", "I", "--out", str(tmp_path / "out")])
    assert result.exit_code == 3, result.output  # infeasible, not "the task failed" (1)
    assert "NOT feasible: tracking failed" in result.stdout
    assert "what helps:" in result.stdout
    assert not any((tmp_path / "out" / name).exists() for name in SAMPLE_TABLES.values())
