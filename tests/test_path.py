"""The circle on the board and its time laws (constant speed, rest-to-rest quintic)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pandapen as pp
from pandapen.path.circle import time_law

START = np.array([0.6735, 0.0, 0.8195])


def center(path: pp.PenPath) -> np.ndarray:
    """The centre of the circle a path draws (a circle's path says which circle)."""
    assert path.circle is not None
    return path.circle.center_in_world


def test_circle_starts_at_its_top_and_has_n_plus_one_samples() -> None:
    path = pp.circle_path(START, pp.CircleSpec(radius_m=0.1, period_s=5.0, steps=1000))
    assert path.t_s.shape == (1001,)
    assert path.t_s[0] == 0.0
    assert path.t_s[-1] == pytest.approx(5.0, abs=1e-12)
    np.testing.assert_allclose(center(path), START - [0.0, 0.0, 0.1])
    np.testing.assert_allclose(path.position_in_world[0], START, atol=1e-15)
    np.testing.assert_allclose(path.position_in_world[-1], START, atol=1e-15)


def test_every_sample_lies_on_the_circle_in_the_board_plane() -> None:
    path = pp.circle_path(START, pp.CircleSpec(radius_m=0.2, period_s=3.0, steps=77))
    offset = path.position_in_world - center(path)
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


def test_smooth_time_law_starts_and_ends_at_rest_and_draws_the_whole_circle() -> None:
    t = np.linspace(0.0, 5.0, 2001)
    s, rate, acceleration = time_law(t, 5.0, "smooth")
    assert (s[0], s[-1]) == (0.0, 1.0)
    np.testing.assert_allclose(
        [rate[0], rate[-1], acceleration[0], acceleration[-1]], 0.0, atol=1e-15
    )
    # Derivatives against central differences of s.
    dt = t[1] - t[0]
    np.testing.assert_allclose(np.gradient(s, dt)[1:-1], rate[1:-1], atol=1e-6)
    np.testing.assert_allclose(np.gradient(rate, dt)[1:-1], acceleration[1:-1], atol=1e-6)
    # Peak speed 15/8 of the constant law's 1/T, at mid-period; jerk finite (60/T^3 at the ends).
    assert rate.max() == pytest.approx(15 / 8 / 5.0, rel=1e-12)
    jerk = np.gradient(acceleration, dt)
    assert np.abs(jerk).max() == pytest.approx(60 / 5.0**3, rel=1e-2)


def test_smooth_path_is_the_same_circle_with_zero_end_velocity() -> None:
    constant = pp.circle_path(START, pp.CircleSpec(0.1, 5.0, 500))
    smooth = pp.circle_path(START, pp.CircleSpec(0.1, 5.0, 500, "smooth"))
    np.testing.assert_allclose(
        smooth.position_in_world[[0, -1]], constant.position_in_world[[0, -1]], atol=1e-12
    )
    radius = np.linalg.norm(smooth.position_in_world - center(smooth), axis=1)
    np.testing.assert_allclose(radius, 0.1, atol=1e-12)
    np.testing.assert_allclose(smooth.velocity_in_world[[0, -1]], 0.0, atol=1e-15)
    np.testing.assert_allclose(smooth.acceleration_in_world[[0, -1]], 0.0, atol=1e-15)
    # The constant law's acceleration is centripetal: r w^2 towards the centre.
    inward = center(constant) - constant.position_in_world
    np.testing.assert_allclose(
        constant.acceleration_in_world, inward * (2 * np.pi / 5.0) ** 2, atol=1e-12
    )


def test_acceleration_is_the_time_derivative_of_velocity() -> None:
    path = pp.circle_path(START, pp.CircleSpec(0.1, 5.0, 4000, "smooth"))
    dt = path.dt_s
    numeric = np.gradient(path.velocity_in_world, dt, axis=0)
    # Central differences err by dt^2 / 6 * (third derivative), about 2e-6 here.
    np.testing.assert_allclose(numeric[1:-1], path.acceleration_in_world[1:-1], atol=1e-5)


def test_unknown_timing_is_refused() -> None:
    with pytest.raises(pp.InvalidParameterError, match="constant or smooth"):
        pp.CircleSpec(timing="jerky")
