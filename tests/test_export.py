"""Atomic writes and the CSV tables."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pandapen as pp
from pandapen.io.export import atomic_path, torque_table, trace_table, write_csv
from pandapen.io.outputs import prepare_output_dir


def test_trace_csv_has_a_header_and_round_trips(tmp_path: Path, seed_trace: pp.Trace) -> None:
    path = write_csv(tmp_path / "trace.csv", *trace_table(seed_trace))
    header = path.read_text().splitlines()[0].split(",")
    assert header[:8] == ["t", "q1", "q2", "q3", "q4", "q5", "q6", "q7"]
    for name in ("x", "y", "z", "x_des", "y_des", "z_des"):
        assert name in header
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert data.shape == (1001, len(header))
    np.testing.assert_allclose(data[:, 1:8], seed_trace.q_rad, rtol=1e-11, atol=1e-12)
    np.testing.assert_allclose(
        data[:, header.index("z_des")], seed_trace.path.position_in_world[:, 2], rtol=1e-11
    )


def test_torque_csv_holds_tau3_and_both_parts(
    tmp_path: Path, seed_profile: pp.TorqueProfile
) -> None:
    path = write_csv(tmp_path / "torques.csv", *torque_table(seed_profile))
    header = path.read_text().splitlines()[0].split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    for j in range(1, 8):
        total = data[:, header.index(f"tau{j}")]
        parts = data[:, header.index(f"tau_gravity{j}")] + data[:, header.index(f"tau_contact{j}")]
        np.testing.assert_allclose(total, parts, atol=1e-9)
    np.testing.assert_allclose(data[:, header.index("tau3")], seed_profile.tau_Nm[:, 2], atol=1e-11)


def test_failed_write_leaves_neither_the_file_nor_a_temporary(tmp_path: Path) -> None:
    target = tmp_path / "result.csv"
    target.write_text("old content")

    def interrupted_write() -> None:
        with atomic_path(target) as temporary:
            temporary.write_text("half")
            raise RuntimeError("interrupted")

    with pytest.raises(RuntimeError):
        interrupted_write()
    assert target.read_text() == "old content"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result.csv"]


def test_output_folder_that_is_a_file_is_refused(tmp_path: Path) -> None:
    blocker = tmp_path / "out"
    blocker.write_text("")
    with pytest.raises(pp.OutputError, match="not a folder"):
        prepare_output_dir(blocker)
    with pytest.raises(pp.OutputError):
        prepare_output_dir(blocker / "sub")
