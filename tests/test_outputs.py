"""Outputs: all of a run's files or none, never over what is not a regular file, no debris."""

from __future__ import annotations

import fcntl
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.io.export import write_csv
from pandapen.io.outputs import OutputSet
from pandapen.path.circle import time_law
from pandapen.tracking.start import solve_start
from pandapen_cli.main import cli


def run(*args: str) -> tuple[int, str, str]:
    result = CliRunner().invoke(cli, list(args))
    return result.exit_code, result.stdout, result.stderr


def test_a_device_or_a_link_is_refused_never_replaced(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.png"
    os.mkfifo(fifo)
    link = tmp_path / "link.png"
    link.symlink_to(tmp_path / "target.png")
    for target, reason in ((fifo, "not a regular file"), (link, "symbolic link")):
        code, _, stderr = run(
            "trace", "--steps", "50", "--out", str(tmp_path), "--snapshot", str(target)
        )
        assert code == 1
        assert reason in stderr
        assert stderr.count("\n") == 1
    assert fifo.is_fifo()
    assert link.is_symlink()
    assert not (tmp_path / "target.png").exists()
    # Nothing of the refused runs is left: no trace.csv, no temporaries.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.png", "pipe.png"]


def test_dev_null_stays_a_device() -> None:
    before = os.stat("/dev/null").st_mode
    code, _, stderr = run(
        "trace", "--steps", "50", "--no-plot", "--out", "/tmp", "--snapshot", "/dev/null"
    )
    assert code == 1
    assert "not a regular file" in stderr
    assert os.stat("/dev/null").st_mode == before


def test_a_failing_output_leaves_none_of_the_runs_files(tmp_path: Path) -> None:
    long_name = tmp_path / ("x" * 250 + ".png")
    code, _, stderr = run(
        "trace", "--steps", "50", "--out", str(tmp_path / "out"), "--snapshot", str(long_name)
    )
    assert code == 1
    assert "too long" in stderr
    out = tmp_path / "out"
    assert not out.exists() or list(out.iterdir()) == []


def test_output_set_commits_all_or_discards_all(tmp_path: Path) -> None:
    with OutputSet() as outputs:
        write_csv(outputs.stage(tmp_path / "a.csv"), ["x"], np.zeros((2, 1)))
        staged = outputs.stage(tmp_path / "b.csv")
    assert not staged.exists()
    assert [p.name for p in tmp_path.iterdir()] == []
    with OutputSet() as outputs:
        write_csv(outputs.stage(tmp_path / "a.csv"), ["x"], np.zeros((2, 1)))
        outputs.stage(tmp_path / "b.csv")  # staged, never written
        with pytest.raises(pp.OutputError, match="not written"):
            outputs.commit()
    assert sorted(p.name for p in tmp_path.iterdir()) == []


def test_sigterm_cleans_up_and_says_so_in_one_line(tmp_path: Path) -> None:
    # No race with the planning's speed: the test holds the folder's lock, so the run
    # stages all its files and then waits to rename them; it is signalled once its staged
    # files are there (what it shows of its progress on disk), at the last moment.
    out = tmp_path / "out"
    out.mkdir()
    command = [
        sys.executable, "-m", "pandapen", "draw", "--text", "pandapen", "--out", str(out),
    ]  # fmt: skip
    handle = os.open(out, os.O_RDONLY | os.O_DIRECTORY)
    try:
        fcntl.flock(handle, fcntl.LOCK_EX)
        process = subprocess.Popen(
            command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        deadline = time.monotonic() + 120.0
        while not any(".staged" in p.name for p in out.iterdir()):
            assert process.poll() is None, process.communicate()[1]
            assert time.monotonic() < deadline, "the run never staged its files"
            time.sleep(0.05)
        while sum(".staged" in p.name for p in out.iterdir()) < 4:  # csv, json, the moves
            assert time.monotonic() < deadline
            time.sleep(0.05)
        process.send_signal(signal.SIGTERM)
        _, stderr = process.communicate(timeout=60)
    finally:
        os.close(handle)
    assert process.returncode == 143, stderr
    assert stderr.strip().splitlines()[-1].startswith("error: pandapen: terminated")
    assert list(out.iterdir()) == []


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--period", "1e-300"), "0.001 to"),
        (("--pen-mass", "1e308"), "payload"),
        (("--pen-length", "1e308"), "0 < L <= 1"),
        (("--steps", "1000000000"), "exhaust memory"),
        (("--steps", "99999999999999999999999"), "exhaust memory"),
        (("--steps", "3"), "fewer cannot follow"),
        (("--steps", "1"), "fewer cannot follow"),
        (("--out", ""), "empty folder name is not accepted"),
    ],
)
def test_numbers_that_cannot_be_computed_are_refused_in_one_line(
    args: tuple[str, ...], message: str
) -> None:
    code, stdout, stderr = run("trace", "--no-plot", *args)
    assert code in (1, 2), stderr
    assert message in stderr
    assert stderr.count("\n") == 1
    assert "Traceback" not in stderr
    assert stdout == ""


def test_library_calls_raise_pandapen_errors(model: pp.PenModel, seed_trace: pp.Trace) -> None:
    with pytest.raises(pp.InvalidParameterError, match="Wrench"):
        pp.torque_profile(model, seed_trace, [-5, 0, 0])  # type: ignore[arg-type]
    with pytest.raises(pp.InvalidParameterError, match="a number"):
        pp.load_model(locked_joints={"q3": "abc"})  # type: ignore[dict-item]
    with pytest.raises(pp.InvalidParameterError, match="mapping"):
        pp.load_model(locked_joints=["q3"])  # type: ignore[arg-type]
    with pytest.raises(pp.InvalidParameterError, match="period_s"):
        time_law(np.zeros(3), 0.0)
    with pytest.raises(pp.InvalidParameterError, match="3x3"):
        solve_start(model, model.seed_start(), np.zeros(3), np.eye(2))
    with pytest.raises(pp.InvalidParameterError, match="finite"):
        solve_start(model, model.seed_start(), np.array([np.nan, 0, 0]), np.eye(3))
    with pytest.raises(pp.InvalidParameterError, match="columns"):
        write_csv("unused.csv", ["a", "b"], np.zeros((3, 5)))
    with pytest.raises(pp.InvalidParameterError, match="1 to 50"):
        pp.plot_snapshot(model, seed_trace, "unused.png", instants=10**6)


def test_a_figure_named_as_one_of_the_runs_own_files_is_refused_before_any_work(
    tmp_path: Path,
) -> None:
    (tmp_path / "drawing.csv").write_text("an earlier drawing\n")
    cases = [
        ("draw", "--text", "I", "--snapshot", str(tmp_path / "drawing.csv")),
        ("trace", "--steps", "50", "--animate", str(tmp_path / "trace.csv")),
        ("trace", "--steps", "50", "--snapshot", str(tmp_path / "trace.png")),
    ]
    for case in cases:
        code, stdout, stderr = run(*case, "--out", str(tmp_path))
        assert code == 1, stdout
        assert "is one of this run's own files" in stderr
        assert stderr.count("\n") == 1
    assert (tmp_path / "drawing.csv").read_text() == "an earlier drawing\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["drawing.csv"]


def test_a_robots_record_is_never_removed_by_a_later_run(tmp_path: Path) -> None:
    record = tmp_path / "executed.csv"
    record.write_text("t,sample\n0,0\n")
    journal = tmp_path / "execute.journal.json"
    journal.write_text("{}\n")
    for case in (("trace", "--steps", "50"), ("torques", "--steps", "50"), ("draw", "--text", "I")):
        code, _, stderr = run(*case, "--out", str(tmp_path))
        assert code == 1
        assert "execute.journal.json, executed.csv, recorded on the robot" in stderr
    assert record.read_text() == "t,sample\n0,0\n"
    assert journal.read_text() == "{}\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["execute.journal.json", "executed.csv"]


def test_one_run_cannot_stage_two_outputs_under_one_name(tmp_path: Path) -> None:
    with OutputSet() as outputs:
        outputs.stage(tmp_path / "a.csv")
        with pytest.raises(pp.OutputError, match="two outputs of this run"):
            outputs.stage(tmp_path / "." / "a.csv")


def test_each_execution_record_gets_a_name_of_its_own(tmp_path: Path) -> None:
    from pandapen.io import new_record_path

    assert new_record_path(tmp_path) == tmp_path / "executed.csv"
    (tmp_path / "executed.csv").write_text("")
    (tmp_path / "executed-2.csv").write_text("")
    assert new_record_path(tmp_path) == tmp_path / "executed-3.csv"
    assert new_record_path(tmp_path, "executed-dry-run") == tmp_path / "executed-dry-run.csv"
