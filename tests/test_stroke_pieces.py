"""A stroke's pieces: the corners' roundings against their closed form, stops, tolerances."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pandapen.path.stroke_pieces import (
    BLEND_MIN_RADIUS_M,
    DEFAULT_CORNER_TOLERANCE_M,
    PATH_TOLERANCE_M,
    rounded_corner,
    stroke_pieces,
)


@pytest.mark.parametrize("turn_deg", [20.0, 30.0, 45.0, 60.0, 90.0])
def test_a_rounding_passes_as_near_its_vertex_as_the_closed_form_says(turn_deg: float) -> None:
    turn = math.radians(turn_deg)
    heading_in, heading_out = np.array([1.0, 0.0]), np.array([math.cos(turn), math.sin(turn)])
    arc = rounded_corner(np.zeros(2), heading_in, heading_out, 0.01, 0.01, 2.5e-5)
    if arc is None:  # too tight to round within the tolerance: a stop
        return
    # A dense evaluation of the same quintic: its nearest point to the vertex.
    np.testing.assert_allclose(np.linalg.norm(arc, axis=1).min(), 2.5e-5, rtol=2e-3)
    # It leaves and meets the chords tangentially: its ends lie on them.
    np.testing.assert_allclose(arc[0, 1], 0.0, atol=1e-15)
    np.testing.assert_allclose(arc[-1] @ np.array([-heading_out[1], heading_out[0]]), 0.0,
                               atol=1e-15)  # fmt: skip


def test_a_cusp_is_a_stop_and_no_tolerance_rounds_nothing() -> None:
    back = rounded_corner(
        np.zeros(2), np.array([1.0, 0.0]), np.array([-1.0, 1e-3]), 0.01, 0.01, 2.5e-5
    )
    assert back is None
    assert (
        rounded_corner(np.zeros(2), np.array([1.0, 0.0]), np.array([0.0, 1.0]), 0.01, 0.01, 0.0)
        is None
    )


def test_the_tolerance_leaves_room_for_the_spline_s_own_stray() -> None:
    assert DEFAULT_CORNER_TOLERANCE_M > PATH_TOLERANCE_M
    assert BLEND_MIN_RADIUS_M > 0.0


def test_a_stroke_is_cut_at_a_cusp_and_kept_whole_through_a_gentle_turn() -> None:
    gentle = np.array([[0.0, 0.0], [0.01, 0.0], [0.02, 0.002]])
    assert len(stroke_pieces(gentle, 5.0, DEFAULT_CORNER_TOLERANCE_M)) == 1
    cusp = np.array([[0.0, 0.0], [0.01, 0.0], [0.0, 1e-5]])
    pieces = stroke_pieces(cusp, 5.0, DEFAULT_CORNER_TOLERANCE_M)
    assert len(pieces) == 2
    np.testing.assert_allclose(pieces[0][-1], pieces[1][0], atol=0.0)  # cut at the vertex
    np.testing.assert_allclose(pieces[0][-1], [0.01, 0.0], atol=0.0)
