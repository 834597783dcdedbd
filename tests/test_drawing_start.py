"""The seven-joint start search: over the pen's roll and the arm's self-motion, margins first."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pandapen as pp
from pandapen.planning.drawing_start import _Score

LOGO = Path(__file__).resolve().parents[1] / "examples" / "svg" / "logo.svg"


def score(margin: float, speed: float, condition: float, distance: float = 0.0) -> _Score:
    return _Score(margin, "q1", speed, condition, distance)


def test_a_start_beyond_the_halt_band_never_wins_over_one_below_it() -> None:
    halt = 100.0
    below = score(0.05, 0.9, 90.0)  # a thin margin, fast, near the band: still below it
    beyond = score(0.8, 0.1, 120.0)  # wide margins, beyond the band
    outside = score(-0.1, 0.1, 10.0)  # beyond a position limit
    ranked = sorted([beyond, outside, below], key=lambda s: s.key(halt), reverse=True)
    assert ranked == [below, beyond, outside]


def test_among_alike_margins_the_start_nearer_the_rest_pose_wins() -> None:
    near, far = score(0.4, 0.2, 10.0, distance=0.5), score(0.42, 0.2, 10.0, distance=2.5)
    assert near.key(100.0) > far.key(100.0)
    wide, narrow = score(0.5, 0.2, 10.0, distance=2.0), score(0.05, 0.2, 10.0, distance=0.0)
    assert wide.key(100.0) > narrow.key(100.0)  # but a much wider margin wins from afar


@pytest.mark.parametrize(
    ("where", "origin", "normal", "up"),
    [
        ("a whiteboard at x = 0.7 m, centred at z = 0.6 m", (0.7, 0, 0.6), (-1, 0, 0), (0, 0, 1)),
        ("a desk tilted 45 degrees", (0.5, 0, 0.3), (-1, 0, 1), (1, 0, 1)),
        ("a board beside the robot", (0.3, 0.45, 0.45), (0, -1, 0), (0, 0, 1)),
    ],
)
def test_where_people_put_boards_a_0_2_m_logo_draws_by_default(
    where: str, origin: tuple[float, ...], normal: tuple[float, ...], up: tuple[float, ...]
) -> None:
    board = pp.Board(origin, normal, up)
    plan = pp.plan_drawing(pp.svg_drawing(LOGO, width_m=0.2), board)
    assert plan.feasible, f"{where}: {plan.first_failure}"
    assert plan.start is not None
    assert "all seven joints" in plan.start.reason
    assert plan.trace.max_position_error_m < 1e-9
    # The same boards planned the seed's way (joint 3 locked, roll held) for comparison:
    # the seven-joint plan keeps a margin to the position limits.
    q = plan.trace.q_rad
    model = plan.model
    margin = np.minimum(q - model.lower_limits_rad, model.upper_limits_rad - q).min()
    assert margin > 0.05


def test_a_board_no_arm_pose_reaches_is_refused_saying_where_it_stops() -> None:
    # A wall low and close: the pen held level at z = 0.4 m, 0.55 m ahead, is at the edge of
    # the arm's workspace (q5 at its limit).
    board = pp.Board((0.55, 0, 0.5), (-1, 0, 0), (0, 0, 1))
    with pytest.raises(pp.InfeasibleError, match=r"stops at \(u, v\) = \(-?\d+, -\d+\) mm"):
        pp.plan_drawing(pp.svg_drawing(LOGO, width_m=0.2), board)
