"""The circle on the board and its constant-speed time law."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pandapen as pp

START = np.array([0.6735, 0.0, 0.8195])


def test_circle_starts_at_its_top_and_has_n_plus_one_samples() -> None:
    path = pp.circle_path(START, pp.CircleSpec(radius_m=0.1, period_s=5.0, steps=1000))
    assert path.t_s.shape == (1001,)
    assert path.t_s[0] == 0.0
    assert path.t_s[-1] == pytest.approx(5.0, abs=1e-12)
    np.testing.assert_allclose(path.center_in_world, START - [0.0, 0.0, 0.1])
    np.testing.assert_allclose(path.position_in_world[0], START, atol=1e-15)
    np.testing.assert_allclose(path.position_in_world[-1], START, atol=1e-15)


def test_every_sample_lies_on_the_circle_in_the_board_plane() -> None:
    path = pp.circle_path(START, pp.CircleSpec(radius_m=0.2, period_s=3.0, steps=77))
    offset = path.position_in_world - path.center_in_world
    np.testing.assert_allclose(offset[:, 0], 0.0, atol=1e-15)
    np.testing.assert_allclose(np.linalg.norm(offset, axis=1), 0.2, atol=1e-15)


def test_velocity_is_the_time_derivative_of_position() -> None:
    spec = pp.CircleSpec(radius_m=0.1, period_s=5.0, steps=20000)
    path = pp.circle_path(START, spec)
    numeric = np.gradient(path.position_in_world, path.t_s, axis=0)
    np.testing.assert_allclose(numeric[1:-1], path.velocity_in_world[1:-1], atol=1e-8)
    speed = np.linalg.norm(path.velocity_in_world, axis=1)
    np.testing.assert_allclose(speed, 2 * math.pi * 0.1 / 5.0, rtol=1e-12)


def test_first_move_is_towards_minus_y_counter_clockwise_seen_from_plus_x() -> None:
    path = pp.circle_path(START, pp.CircleSpec())
    assert path.velocity_in_world[0, 1] < 0.0
    assert path.velocity_in_world[0, 2] == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"radius_m": 0.0},
        {"radius_m": -0.1},
        {"radius_m": math.nan},
        {"period_s": math.inf},
        {"period_s": 0.0},
        {"steps": 0},
        {"steps": 2.5},
    ],
)
def test_bad_circle_spec_is_refused(kwargs: dict[str, float]) -> None:
    with pytest.raises(pp.InvalidParameterError):
        pp.CircleSpec(**kwargs)  # type: ignore[arg-type]
