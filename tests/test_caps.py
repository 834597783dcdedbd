"""Where the arm must slow down: each piece's speed from its joint path q(s)."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp
from pandapen.path.drawing_path import grid_count, segments
from pandapen.timing.caps import LIMIT_SHARE, SLOWEST_SHARE, piece_speeds


def test_a_joint_that_would_go_too_fast_slows_its_piece_to_its_limit() -> None:
    # One stroke, q1 turning 2 rad per metre of pen path: at 0.05 m/s that is 0.1 rad/s,
    # within 80% of 2.175 rad/s; at 2 m/s it would be 4 rad/s, so the piece slows to
    # 0.8 * 2.175 / 2 = 0.87 m/s. The acceleration is capped the same way.
    model = pp.load_model(locked_joints={})
    board = pp.Board()
    drawing = pp.drawing_from_polylines([[(0.0, 0.0), (0.1, 0.0)]])
    pieces = segments(board, drawing, pp.StrokeTiming())
    step = 1e-3
    along = [0.0]  # the arc length at every grid sample, pieces sharing their ends
    for piece in pieces:
        along += list(along[-1] + piece.grid(step)[1:])
    total = len(along)
    q = np.tile(model.seed_start(), (total, 1))
    q[:, 1] = 0.2  # keep q2 off zero, away from its limit
    q[:, 0] = 2.0 * np.array(along)  # 2 rad per metre of pen path
    condition = np.full(total, 10.0)
    stroke = next(i for i, piece in enumerate(pieces) if piece.pen_down)
    slow = piece_speeds(model, pieces, q, condition, pp.StrokeTiming(pen_speed_m_s=0.05),
                        step, (40.0, 100.0))  # fmt: skip
    assert slow[stroke].speed_m_s == pytest.approx(0.05)
    assert slow[stroke].bound_by == "pen speed"
    fast = piece_speeds(model, pieces, q, condition, pp.StrokeTiming(pen_speed_m_s=2.0),
                        step, (40.0, 100.0))  # fmt: skip
    assert fast[stroke].speed_m_s == pytest.approx(LIMIT_SHARE * 2.175 / 2.0, rel=1e-6)
    assert fast[stroke].bound_by == "joint velocity"
    assert fast[stroke].acceleration_m_s2 == pytest.approx(0.5)  # 0.4 * 15 / 2 = 3 > 0.5


def test_a_joint_path_that_bends_slows_its_piece_for_the_acceleration() -> None:
    # q1 waves along the path, 0.1 sin(s / 2 mm): |q''| up to 25000 rad/m^2 where |q'| is
    # at most 50 rad/m. At speed v its acceleration is 25000 v^2 beside the ramps'; half of
    # 80% of 15 rad/s^2 allows v = sqrt(6 / 25000) = 0.0155 m/s, where the velocity limit
    # would allow 0.8 * 2.175 / 50 = 0.035 m/s (within 3%: second differences on 1 mm).
    model = pp.load_model(locked_joints={})
    pieces = segments(pp.Board(), pp.drawing_from_polylines([[(0.0, 0.0), (0.1, 0.0)]]),
                      pp.StrokeTiming())  # fmt: skip
    along = [0.0]
    for piece in pieces:
        along += list(along[-1] + piece.grid(1e-3)[1:])
    s = np.array(along)
    q = np.tile(model.seed_start(), (len(s), 1))
    q[:, 1] = 0.2
    q[:, 0] = 0.1 * np.sin(s / 2e-3)
    speeds = piece_speeds(model, pieces, q, np.full(len(s), 10.0),
                          pp.StrokeTiming(pen_speed_m_s=1.0), 1e-3, (40.0, 100.0))  # fmt: skip
    stroke = next(i for i, piece in enumerate(pieces) if piece.pen_down)
    assert speeds[stroke].bound_by == "joint acceleration"
    expected = np.sqrt(0.5 * LIMIT_SHARE * 15.0 / 25000.0)
    assert speeds[stroke].speed_m_s == pytest.approx(expected, rel=0.03)


@pytest.mark.parametrize(("condition", "share"), [(40.0, 1.0), (70.0, 0.625), (100.0, 0.25)])
def test_the_conditioning_s_band_slows_a_piece_in_proportion(
    condition: float, share: float
) -> None:
    model = pp.load_model(locked_joints={})
    board = pp.Board()
    drawing = pp.drawing_from_polylines([[(0.0, 0.0), (0.1, 0.0)]])
    pieces = segments(board, drawing, pp.StrokeTiming())
    total = sum(grid_count(piece, 1e-3) for piece in pieces) - len(pieces) + 1
    q = np.tile(model.seed_start(), (total, 1))
    q[:, 1] = 0.2
    speeds = piece_speeds(model, pieces, q, np.full(total, condition), pp.StrokeTiming(),
                          1e-3, (40.0, 100.0))  # fmt: skip
    stroke = next(i for i, piece in enumerate(pieces) if piece.pen_down)
    assert speeds[stroke].speed_m_s == pytest.approx(0.05 * share)
    assert share == 1.0 or speeds[stroke].bound_by == "conditioning"
    assert SLOWEST_SHARE == 0.25
