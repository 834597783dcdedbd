"""Probe points and the board fitted through the points felt, against closed forms."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp
from pandapen.run.pen_force import misplaced_board
from pandapen.touch import FLATNESS_M, fit_board, probe_points

GUESS = pp.Board((0.55, 0.0, 0.3), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))


@pytest.mark.parametrize("count", [3, 4, 5, 7, 9])
def test_probe_points_spread_over_the_area_within_it(count: int) -> None:
    points = probe_points(GUESS, (0.2, 0.1), count)
    assert points.shape == (count, 2)
    assert np.all(np.abs(points[:, 0]) <= 0.1 + 1e-12)
    assert np.all(np.abs(points[:, 1]) <= 0.05 + 1e-12)
    # Not on a line: they span the area both ways.
    assert np.ptp(points[:, 0]) > 0.1
    assert np.ptp(points[:, 1]) > 0.05


def test_probe_points_of_an_area_larger_than_the_board_stay_on_the_board() -> None:
    small = pp.Board(size_m=(0.1, 0.1))
    assert np.all(np.abs(probe_points(small, (1.0, 1.0), 5)) <= 0.05)


@pytest.mark.parametrize(("offset_mm", "tilt_deg"), [(4.0, 2.0), (-7.0, 0.0), (0.0, -3.0)])
def test_points_on_a_moved_and_tilted_board_give_its_offset_and_tilt(
    offset_mm: float, tilt_deg: float
) -> None:
    true = misplaced_board(GUESS, offset_mm * 1e-3, tilt_deg)
    along = probe_points(GUESS, (0.15, 0.1), 5)
    points = true.to_world(along * 0.9 + 0.003)  # anywhere on the real board
    record = fit_board(points, GUESS)
    # misplaced_board turns about the right axis through the moved origin, which is on
    # the guess's normal through its origin: the offset there is the one asked.
    assert record.offset_m is not None
    assert record.tilt_deg is not None
    np.testing.assert_allclose(record.offset_m, offset_mm * 1e-3, atol=1e-12)
    np.testing.assert_allclose(record.tilt_deg, abs(tilt_deg), atol=1e-9)
    np.testing.assert_allclose(record.board.normal_in_world, true.normal_in_world, atol=1e-12)
    np.testing.assert_allclose(record.residuals_m, 0.0, atol=1e-12)
    assert record.source == "located"
    assert record.uncertainty_m == pytest.approx(1e-3)


def test_residuals_are_each_points_distance_from_the_plane() -> None:
    rng = np.random.default_rng(7)
    along = rng.uniform(-0.05, 0.05, (9, 2))
    heights = rng.normal(0.0, 2e-4, 9)
    record = fit_board(GUESS.to_world(along, heights), GUESS)
    # A second implementation: the plane's normal as the scatter matrix's eigenvector of
    # the smallest eigenvalue, each residual the centred point along it.
    points = GUESS.to_world(along, heights)
    centred = points - points.mean(axis=0)
    _, vectors = np.linalg.eigh(centred.T @ centred)
    distance = centred @ vectors[:, 0]
    np.testing.assert_allclose(np.abs(record.residuals_m), np.abs(distance), atol=1e-12)
    np.testing.assert_allclose(
        np.abs(record.board.normal_in_world @ vectors[:, 0]), 1.0, atol=1e-12
    )


def test_points_off_one_plane_are_refused_naming_the_worst() -> None:
    along = probe_points(GUESS, (0.15, 0.1), 5)
    heights = np.zeros(5)
    heights[4] = 3.0 * FLATNESS_M  # the centre pressed in: a warped board
    with pytest.raises(pp.ProbeError, match=r"point 5 is .* mm from the plane") as caught:
        fit_board(GUESS.to_world(along, heights), GUESS)
    assert caught.value.what == "flatness"


def test_points_on_a_line_or_too_few_are_refused() -> None:
    line = GUESS.to_world(np.column_stack([np.linspace(-0.05, 0.05, 5), np.zeros(5)]))
    with pytest.raises(pp.ProbeError, match="on a line"):
        fit_board(line, GUESS)
    with pytest.raises(pp.ProbeError, match="3 points"):
        fit_board(line[:2], GUESS)
