"""A hop between two strokes: up the normal, across, down, corners rounded, sized to its jump."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp
from pandapen.path.hops import HOP_CORNER_SHARE, HOP_SHORTEST, hop_curves, hop_height_m

BOARD = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))  # tilted 45 deg


@pytest.mark.parametrize(
    ("jump_mm", "band_mm", "hop_mm", "height_mm"),
    [
        (5.0, 0.0, 2.0, 2.0),  # a short jump: the least clearance
        (50.0, 0.0, 2.0, 5.0),  # a long one: a tenth of it
        (50.0, 3.0, 2.0, 8.0),  # over the band where the board may be
        (200.0, 0.0, 2.0, 10.0),  # never above the lift
        (5.0, 0.0, 0.0, 10.0),  # 0: the lift, whatever the jump
    ],
)
def test_a_hop_sized_to_its_jump_rises_the_band_and_its_clearance(
    jump_mm: float, band_mm: float, hop_mm: float, height_mm: float
) -> None:
    height = hop_height_m(jump_mm * 1e-3, 0.01, band_mm * 1e-3, hop_mm * 1e-3)
    np.testing.assert_allclose(height, height_mm * 1e-3, rtol=1e-12)


def test_a_hop_leaves_and_lands_along_the_normal_and_never_rises_above_its_height() -> None:
    start, end = np.array([0.01, 0.02]), np.array([0.05, -0.01])
    (curve,) = hop_curves(BOARD, start, end, 0.01, 0.001)
    uv, height = BOARD.to_board(curve)
    np.testing.assert_allclose(curve[0], BOARD.to_world(start[None, :], np.zeros(1))[0], atol=1e-12)
    np.testing.assert_allclose(uv[-1], end, atol=1e-12)
    np.testing.assert_allclose(height[-1], 0.001, atol=1e-12)
    assert height.max() <= 0.01 + 1e-12
    assert height.min() >= -1e-12
    # Below the roundings the pen moves along the normal alone, at either end.
    reach = HOP_CORNER_SHARE * min(0.01 - 0.001, float(np.linalg.norm(end - start)))
    low = height < 0.01 - reach - 1e-9
    at_start = low & (np.linalg.norm(uv - start, axis=1) < 0.5 * np.linalg.norm(end - start))
    np.testing.assert_allclose(uv[at_start], np.broadcast_to(start, uv[at_start].shape), atol=1e-12)
    np.testing.assert_allclose(
        uv[low & ~at_start], np.broadcast_to(end, uv[low & ~at_start].shape), atol=1e-12
    )


def test_a_jump_shorter_than_its_share_of_the_lift_goes_up_across_and_down() -> None:
    start = np.array([0.0, 0.0])
    short = hop_curves(BOARD, start, np.array([0.5 * HOP_SHORTEST * 0.01, 0.0]), 0.01)
    assert len(short) == 3
    assert len(hop_curves(BOARD, start, start, 0.01)) == 2  # no jump: up and down
