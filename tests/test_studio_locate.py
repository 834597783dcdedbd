"""The studio's Locate: the board found by touch through the studio's robot connection.

franky-sim with a board in its scene (``franky_server.py``) on 127.0.0.4, the board
5 mm further than the one typed and tilted 1.5 deg: ``RobotRun.locate`` finds it within
the same bounds as ``pandapen locate``. Runs in CI; skipped outside it without franky-sim.
"""

from __future__ import annotations

import gc
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

import pandapen as pp
from franky_server import serving_for_tests
from pandapen.run.pen_force import misplaced_board
from pandapen.studio import RobotRun

HOST = "127.0.0.4"
GUESS = pp.Board()
TRUE = misplaced_board(GUESS, -0.005, 1.5)
"""5 mm further from the robot than typed, tilted 1.5 deg."""


@pytest.fixture(scope="module")
def board_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    yield from serving_for_tests(tmp_path_factory, "studio-scene", HOST, TRUE)


def test_locate_through_the_studios_robot_finds_the_board(board_server: Path) -> None:
    gc.collect()
    run = RobotRun()
    model = pp.load_model(robot="fr3", locked_joints={})
    location = run.locate(HOST, model, GUESS, (0.1, 0.05), ignore_realtime_kernel=True)
    record = location.record
    assert record.offset_m == pytest.approx(-0.005, abs=3e-4)
    assert record.tilt_deg == pytest.approx(1.5, abs=0.2)
    heights = (record.points_in_world - TRUE.origin_in_world) @ TRUE.normal_in_world
    np.testing.assert_allclose(heights, 0.0, atol=3e-4)
    assert location.max_force_N < 10.0
    status = run.status()
    assert status.state == "located"
    assert record.offset_m is not None
    assert f"{record.offset_m * 1e3:+.2f} mm along its normal" in status.message
    # The connection is the run's: a run could follow on it, and a second probe is refused
    # while one is on (here none is: it is done).
    assert not run.busy
    run.close()
