"""Resolved-rate tracking: the traced samples against the circle, drift, singularities."""

from __future__ import annotations

import math

import numpy as np
import pytest

import pandapen as pp
from pandapen.tracking.checks import ANCHOR_STRIDE, condition_bounds


def test_closed_loop_holds_every_sample_on_the_circle(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    # Independent check: forward kinematics of each traced configuration.
    for k in range(0, 1001, 50):
        position, rotation = model.pen_tip_pose(seed_trace.q_rad[k])
        np.testing.assert_allclose(position, seed_trace.path.position_in_world[k], atol=1e-6)
        np.testing.assert_allclose(rotation[:, 2], [1.0, 0.0, 0.0], atol=1e-6)
    assert seed_trace.max_position_error_m < 1e-6
    assert seed_trace.max_orientation_error_rad < 1e-6


def test_reported_errors_agree_with_forward_kinematics(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    start_rotation = model.pen_tip_pose(seed_trace.q_rad[0])[1]
    for k in (1, 333, 1000):
        position, rotation = model.pen_tip_pose(seed_trace.q_rad[k])
        distance = np.linalg.norm(position - seed_trace.path.position_in_world[k])
        angle = math.acos(np.clip((np.trace(start_rotation.T @ rotation) - 1) / 2, -1, 1))
        assert seed_trace.position_error_m[k] == pytest.approx(distance, abs=1e-12)
        assert seed_trace.orientation_error_rad[k] == pytest.approx(angle, abs=1e-7)


def test_open_loop_drifts_and_closed_loop_does_not(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    open_loop = pp.trace_circle(model, pp.CircleSpec(), closed_loop=False)
    assert open_loop.max_position_error_m > 1e-5
    assert open_loop.max_position_error_m > 1000 * seed_trace.max_position_error_m
    # The seed's Euler integration: drift shrinks about linearly with the step.
    finer = pp.trace_circle(model, pp.CircleSpec(steps=4000), closed_loop=False)
    ratio = open_loop.max_position_error_m / finer.max_position_error_m
    assert 3.0 < ratio < 5.0


def test_joint_rates_integrate_to_the_traced_configurations(seed_trace: pp.Trace) -> None:
    dt = seed_trace.path.dt_s
    np.testing.assert_allclose(
        seed_trace.q_rad[:-1] + seed_trace.qd_rad_s[:-1] * dt, seed_trace.q_rad[1:], atol=1e-12
    )


def test_joint_rates_move_the_pen_along_the_circle(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    # The rates are secants over one step: tangent to the circle to O(dt).
    speed = 2 * math.pi * 0.1 / 5.0
    for k in (0, 250, 1000):
        jacobian = model.pen_tip_jacobian(seed_trace.q_rad[k])
        twist = jacobian @ seed_trace.qd_rad_s[k, list(model.free_indices)]
        velocity = seed_trace.path.velocity_in_world[k]
        np.testing.assert_allclose(twist[:3], velocity, atol=speed * 0.01)
        np.testing.assert_allclose(twist[3:], 0.0, atol=1e-3)


def test_seed_circle_turns_joints_5_and_7_a_full_revolution(seed_trace: pp.Trace) -> None:
    q = seed_trace.q_rad
    assert q[-1, 4] - q[0, 4] == pytest.approx(2 * math.pi, abs=1e-6)
    assert q[-1, 6] - q[0, 6] == pytest.approx(-2 * math.pi, abs=1e-6)
    np.testing.assert_array_equal(q[:, 2], 0.0)  # joint 3 stays locked


def test_period_scales_time_but_not_the_geometry(model: pp.PenModel, seed_trace: pp.Trace) -> None:
    slow = pp.trace_circle(model, pp.CircleSpec(period_s=200.0))
    np.testing.assert_allclose(slow.q_rad, seed_trace.q_rad, atol=1e-9)
    np.testing.assert_allclose(slow.qd_rad_s, seed_trace.qd_rad_s / 40.0, atol=1e-9)


@pytest.mark.parametrize("radius", [0.6, 5.0])
def test_circle_out_of_reach_stops_with_the_time_it_fails(
    model: pp.PenModel, radius: float
) -> None:
    with pytest.raises(pp.TrackingError) as info:
        pp.trace_circle(model, pp.CircleSpec(radius_m=radius))
    assert 0.0 < info.value.time_s < 5.0
    assert f"t = {info.value.time_s:.3f} s" in str(info.value)


def test_condition_number_bound_raises_a_singularity_error(model: pp.PenModel) -> None:
    with pytest.raises(pp.SingularityError) as info:
        pp.trace_circle(model, pp.CircleSpec(), max_condition_number=30.0)
    assert info.value.time_s == 0.0
    assert info.value.condition_number == pytest.approx(38.55, abs=0.01)


def test_one_tracker_takes_one_locked_joint_or_none_and_refuses_two() -> None:
    two = pp.load_model(locked_joints={"q3": 0.0, "q1": 0.0})
    with pytest.raises(pp.InvalidParameterError, match="one locked joint, or none"):
        pp.trace_circle(two)
    # With none locked the same call tracks with all seven joints: from the seed's pose
    # joints 1 and 3 are aligned and q7 reaches its bound, which it says (README).
    free = pp.load_model(locked_joints={})
    with pytest.raises(pp.TrackingError, match="cannot be met within the joint limits"):
        pp.trace_circle(free)
    with pytest.raises(pp.InvalidParameterError, match="open loop needs a square Jacobian"):
        pp.trace_circle(free, closed_loop=False)


def test_start_can_be_given_and_is_checked(model: pp.PenModel) -> None:
    q = model.seed_start()
    q[0] = 0.2
    trace = pp.trace_circle(model, pp.CircleSpec(steps=200), q_start=q)
    np.testing.assert_allclose(trace.circle.start_in_world, model.pen_tip_pose(q)[0])
    with pytest.raises(pp.InvalidParameterError):
        pp.trace_circle(model, q_start=[0.0] * 6)


def test_stored_jacobians_and_singular_values_match_the_model(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    for k in (0, 400, 1000):
        jacobian = model.pen_tip_jacobian(seed_trace.q_rad[k])
        np.testing.assert_allclose(seed_trace.jacobian[k], jacobian, atol=1e-12)
        np.testing.assert_allclose(
            seed_trace.singular_values[k], np.linalg.svd(jacobian, compute_uv=False), rtol=1e-9
        )


def test_a_bound_just_above_the_peak_condition_number_is_accepted(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    # The cheap screen (anchors and Weyl's bound) exceeds the peak: the exact check decides.
    peak = float(seed_trace.condition_number.max())
    assert condition_bounds(seed_trace.jacobian).max() > peak * (1.0 + 1e-6)
    trace = pp.trace_circle(model, pp.CircleSpec(), max_condition_number=peak * 1.0001)
    assert trace.condition_number.max() == pytest.approx(peak, rel=1e-9)
    with pytest.raises(pp.SingularityError):
        pp.trace_circle(model, pp.CircleSpec(), max_condition_number=peak * 0.9999)


def test_condition_bounds_hold_and_are_exact_at_the_anchors(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    exact = np.array([np.linalg.cond(j) for j in seed_trace.jacobian])
    bounds = condition_bounds(seed_trace.jacobian)
    assert np.all(bounds >= exact * (1.0 - 1e-9))
    np.testing.assert_allclose(bounds[::ANCHOR_STRIDE], exact[::ANCHOR_STRIDE], rtol=1e-9)
    # At 21000 steps the Jacobian barely changes between anchors: within 10% everywhere.
    fine = pp.trace_circle(model, pp.CircleSpec(0.1, 5.0, 21000))
    fine_exact = fine.condition_number
    fine_bounds = condition_bounds(fine.jacobian)
    assert np.all(fine_bounds >= fine_exact * (1.0 - 1e-9))
    assert np.all(fine_bounds <= fine_exact * 1.1)


def test_condition_bounds_flag_a_non_finite_jacobian(seed_trace: pp.Trace) -> None:
    jacobian = seed_trace.jacobian.copy()
    jacobian[ANCHOR_STRIDE + 3, 2, 2] = np.nan
    bounds = condition_bounds(jacobian)
    assert np.isnan(bounds[ANCHOR_STRIDE + 3])
    assert not np.isnan(np.delete(bounds, ANCHOR_STRIDE + 3)).any()
