"""The click front end: JSON, files, and one-line errors for every bad input."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import click
import numpy as np
import pytest
from click.testing import CliRunner

from pandapen.path import TIMINGS
from pandapen.tracking.conditioning import DEFAULT_HALT_CONDITION, DEFAULT_SLOWDOWN_CONDITION
from pandapen_cli.main import cli


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(cli, list(args))
    return result.exit_code, result.stdout, result.stderr


def test_trace_json_reports_the_seed_circle_and_its_limit_violations(tmp_path: Path) -> None:
    code, stdout, stderr = run("trace", "--json", "--out", str(tmp_path))
    assert code == 0
    report = json.loads(stdout)
    np.testing.assert_allclose(report["start"], [0.6735, 0.0, 0.8195], atol=1e-9)
    np.testing.assert_allclose(report["center"], [0.6735, 0.0, 0.7195], atol=1e-9)
    assert (report["radius"], report["period"], report["steps"]) == (0.1, 5.0, 1000)
    assert report["max_position_error_m"] < 1e-6
    assert report["max_orientation_error_rad"] < 1e-6
    assert report["joint_names"] == ["q1", "q2", "q3", "q4", "q5", "q6", "q7"]
    assert report["within_joint_limits"] is False
    assert report["joint_limit_violations"] == ["q5", "q7"]
    assert report["q_max"][4] == pytest.approx(2 * np.pi, abs=1e-6)
    assert report["q_min"][6] == pytest.approx(-2 * np.pi, abs=1e-6)
    assert sorted(Path(f).name for f in report["files"]) == [
        "feasibility.png",
        "trace.csv",
        "trace.png",
    ]
    assert "q5 position leaves" in stderr
    assert "q7 position leaves" in stderr


def test_torques_json_defaults_to_the_seed_force_and_200_s(tmp_path: Path) -> None:
    code, stdout, _ = run("torques", "--json", "--no-plot", "--out", str(tmp_path))
    assert code == 0
    report = json.loads(stdout)
    assert report["period"] == 200.0
    assert report["force"] == [-5.0, 0.0, 0.0]
    assert report["moment"] == [0.0, 0.0, 0.0]
    assert report["effort_limit_Nm"] == [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0]
    assert report["within_effort_limits"] is True
    assert report["tau_start_Nm"][1] == pytest.approx(-21.8143, abs=1e-4)
    assert [Path(f).name for f in report["files"]] == ["torques.csv"]
    for low, high in zip(report["tau_min_Nm"], report["tau_max_Nm"], strict=True):
        assert low <= high


def test_open_loop_reproduces_the_seed_and_reports_its_drift(tmp_path: Path) -> None:
    code, stdout, _ = run("trace", "--open-loop", "--json", "--no-plot", "--out", str(tmp_path))
    assert code == 0
    report = json.loads(stdout)
    assert report["closed_loop"] is False
    assert 1e-5 < report["max_position_error_m"] < 1e-3


def test_human_summary_says_plainly_that_the_seed_circle_breaks_limits(tmp_path: Path) -> None:
    code, stdout, _ = run("trace", "--no-plot", "--out", str(tmp_path))
    assert code == 0
    assert "NOT executable on a real Panda" in stdout
    assert "q5 exceeds its position limits" in stdout


BAD_INPUTS = [
    ("trace", "--radius", "0"),
    ("trace", "--radius", "-0.1"),
    ("trace", "--radius", "nan"),
    ("trace", "--radius", "inf"),
    ("trace", "--radius", "abc"),
    ("trace", "--period", "0"),
    ("trace", "--period", "-5"),
    ("trace", "--period", "nan"),
    ("trace", "--period", "inf"),
    ("trace", "--steps", "0"),
    ("trace", "--steps", "-3"),
    ("trace", "--steps", "2.5"),
    ("trace", "--steps", "nan"),
    ("torques", "--force", "5,0"),
    ("torques", "--force", "a,b,c"),
    ("torques", "--force", "1,2,3,4"),
    ("torques", "--force", "nan,0,0"),
    ("torques", "--moment", "0,inf,0"),
    ("trace", "--pen-length", "0"),
    ("trace", "--radius", "0.6"),
    ("trace", "--radius", "5"),
    ("torques", "--radius", "0.6"),
]


@pytest.mark.parametrize("args", BAD_INPUTS, ids=[" ".join(a) for a in BAD_INPUTS])
def test_bad_input_gets_one_line_and_writes_nothing(tmp_path: Path, args: tuple[str, ...]) -> None:
    out = tmp_path / "out"
    code, stdout, stderr = run(*args, "--out", str(out))
    assert code != 0
    assert stdout == ""
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert lines[0].startswith("error: ")
    assert "Traceback" not in stderr
    option = next((a for a in args if a.startswith("--")), None)
    if option and args[-1] not in ("0.6", "5"):
        assert option in lines[0]
    assert not out.exists()


def test_bad_value_exits_2_and_failed_tracking_exits_1(tmp_path: Path) -> None:
    assert run("trace", "--radius", "-1", "--out", str(tmp_path))[0] == 2
    code, _, stderr = run("trace", "--radius", "0.6", "--out", str(tmp_path))
    assert code == 1
    assert "t = " in stderr
    assert "singular" in stderr


@pytest.mark.parametrize("inside", [False, True])
def test_out_that_is_a_file_or_below_one_is_refused(tmp_path: Path, inside: bool) -> None:
    blocker = tmp_path / "blocker"
    blocker.write_text("keep me")
    out = blocker / "sub" if inside else blocker
    code, stdout, stderr = run("trace", "--no-plot", "--out", str(out))
    assert code == 1
    assert stdout == ""
    assert len(stderr.strip().splitlines()) == 1
    assert str(out) in stderr
    assert blocker.read_text() == "keep me"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["blocker"]


def test_files_are_complete_and_no_temporaries_are_left(tmp_path: Path) -> None:
    code, _, _ = run("torques", "--period", "5", "--out", str(tmp_path))
    assert code == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["torques.csv", "torques.png"]
    assert (tmp_path / "torques.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len((tmp_path / "torques.csv").read_text().splitlines()) == 1002


def console_script() -> Path:
    return Path(sys.executable).parent / "pandapen"


def test_installed_console_script_runs_the_trace(tmp_path: Path) -> None:
    done = subprocess.run(
        [
            str(console_script()),
            "trace",
            "--steps",
            "200",
            "--json",
            "--no-plot",
            "--out",
            str(tmp_path),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["steps"] == 200
    assert (tmp_path / "trace.csv").exists()


def test_python_dash_m_pandapen_runs_the_cli() -> None:
    done = subprocess.run(
        [sys.executable, "-m", "pandapen", "torques", "--help"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0
    assert "--force" in done.stdout
    assert "board applies to the pen" in done.stdout


def test_help_and_import_load_neither_numpy_nor_pinocchio_nor_matplotlib() -> None:
    probe = (
        "import sys\n"
        "from pandapen_cli.main import cli\n"
        "try:\n"
        "    cli(['--help'])\n"
        "except SystemExit:\n"
        "    pass\n"
        "assert 'numpy' not in sys.modules, 'numpy'\n"
        "import pandapen\n"
        "heavy = {'pinocchio', 'matplotlib'} & set(sys.modules)\n"
        "assert not heavy, heavy\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr


def test_cli_defaults_repeat_the_library_constants() -> None:
    # The CLI spells these out so that --help does not import numpy; keep them in step.
    from pandapen_cli.main import check as check_command

    defaults = {p.name: p.default for p in check_command.params}
    assert defaults["slowdown_condition"] == DEFAULT_SLOWDOWN_CONDITION
    assert defaults["halt_condition"] == DEFAULT_HALT_CONDITION
    timing = next(p for p in check_command.params if p.name == "timing")
    assert isinstance(timing.type, click.Choice)
    assert tuple(timing.type.choices) == TIMINGS


def test_a_result_with_a_number_that_is_not_finite_is_refused_naming_where() -> None:
    from pandapen_cli.output import Job, emit

    table = [[0.1 * i, 0.2, 0.3] for i in range(1000)]
    emit(Job({"rows": table, "name": "x"}, ["ok"]), as_json=False)  # finite: shown
    table[700][2] = math.nan
    with pytest.raises(click.ClickException, match=r"the result trace\.rows is not finite"):
        emit(Job({"trace": {"rows": table}}, []), as_json=False)
    mixed = ["a label", 1.0, [2.0, math.inf]]
    with pytest.raises(click.ClickException, match=r"the result mixed is not finite"):
        emit(Job({"mixed": mixed}, []), as_json=True)


def test_no_help_text_shows_markup() -> None:
    for name in cli.commands:
        text = CliRunner().invoke(cli, [name, "--help"]).output
        assert "``" not in text, name


@pytest.mark.parametrize(
    ("arguments", "said"),
    [
        (["simulate", "{folder}", "--force-law", "--plan-force"], "--force-law and --plan-force"),
        (["simulate", "{folder}", "--pen-travel", "5"], "give --pen-spring too"),
        (["check", "{folder}", "--radius", "0.2"], "--radius is the circle's"),
        (["place", "--text", "I", "--kind", "table", "--tilt", "10:20"], "--tilt with --kind"),
        (["draw", "--text", "I", "--board-origin", "550,0,300"], "look like millimetres"),
        (["draw", "--text", "I", "--speed-factor", "2"], "invalid --speed-factor 2.0"),
    ],
)
def test_options_that_contradict_each_other_are_refused_in_one_line(
    arguments: list[str], said: str, tmp_path: Path
) -> None:
    folder = tmp_path / "folder"
    folder.mkdir()
    words = [str(folder) if word == "{folder}" else word for word in arguments]
    result = CliRunner().invoke(
        cli, [*words, "--out", str(tmp_path / "out")] if words[0] in ("place", "draw") else words
    )
    assert result.exit_code == 2, result.output
    assert said in result.stderr
    assert result.stderr.count("\n") == 1
