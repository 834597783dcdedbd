"""``locate --guide``: the points the pen is moved onto by hand make the board."""

from __future__ import annotations

import json
import math
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.planning.approach import READY_POSE_RAD
from pandapen.run.pen_force import misplaced_board
from pandapen.touch import probe_points
from pandapen.tracking.start import solve_starts
from pandapen_cli.main import cli


class HandGuidedArm:
    """An arm the user moves onto each point: its joints, one pose per Enter."""

    def __init__(self, poses: list[np.ndarray]) -> None:
        self.poses, self.seen = poses, 0

    @property
    def state(self) -> Any:
        q = self.poses[min(self.seen, len(self.poses) - 1)]
        self.seen += 1
        return SimpleNamespace(q=q)


def test_guided_points_on_a_tilted_board_give_its_offset_and_tilt(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    model = pp.load_model(0.1, 0.0, {}, robot="fr3")
    guess = pp.Board()
    true = misplaced_board(guess, -0.006, 1.5)
    poses = []
    for uv in probe_points(guess, (0.15, 0.1), 5):
        tip = true.to_world(uv[None, :])[0]
        (q,) = solve_starts(model, [np.asarray(READY_POSE_RAD)], tip, [true.pen_rotation()])
        assert q is not None
        poses.append(q)
    arm = HandGuidedArm(poses)
    monkeypatch.setattr("pandapen.run.connect", lambda *args, **kwargs: arm)
    result = CliRunner().invoke(
        cli, ["locate", "--host", "127.0.0.250", "--robot", "fr3", "--guide", "--out",
              str(tmp_path), "--json"],
        input="\n" * 5,
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    report = json.loads(result.stdout)
    assert report["source"] == "guided"
    assert report["offset_m"] == pytest.approx(-0.006, abs=1e-9)
    assert report["tilt_deg"] == pytest.approx(1.5, abs=1e-6)
    assert arm.seen == 5  # one reading per point, nothing moved
    angle = math.degrees(
        math.acos(min(1.0, float(np.asarray(report["normal"]) @ true.normal_in_world)))
    )
    assert angle < 1e-6
    assert (tmp_path / "board.json").is_file()
