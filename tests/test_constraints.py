"""TOPP-RA's constraints computed on the grid at once, against toppra's own per-point ones."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import pandapen as pp
from pandapen.timing.constraints import (
    BEND_SHARE,
    TURN_SHARE,
    bend_caps,
    path_dynamics,
    toppra_package,
    torque_constraint,
    turning_constraint,
    velocity_constraint,
)


def _path(model: pp.PenModel) -> tuple[np.ndarray, np.ndarray, Any]:
    """A smooth joint path q(s) through the arm's range, with s as its last coordinate."""
    toppra = toppra_package()
    s = np.linspace(0.0, 0.05, 41)
    middle = 0.5 * (model.lower_limits_rad + model.upper_limits_rad)
    bend = np.sin(np.outer(s * 60.0, np.arange(1, 8)) + np.arange(7))
    q = middle + 0.4 * bend
    return s, q, toppra.SplineInterpolator(s, np.column_stack([q, s]))


@pytest.mark.parametrize("robot", ["panda", "fr3"])
@pytest.mark.parametrize("pressed", [False, True])
def test_the_torque_coefficients_are_toppra_s_from_inverse_dynamics(
    robot: str, pressed: bool
) -> None:
    import pinocchio as pin

    model = pp.load_model(locked_joints={}, robot=robot)
    s, q, path = _path(model)
    wrench = np.array([3.0, -2.0, 5.0, 0.1, 0.0, -0.2]) if pressed else np.zeros(6)
    full, data, frame = model.full, model.full.createData(), model.full_pen_frame_id

    def inverse_dynamics(qs: np.ndarray, qds: np.ndarray, qdds: np.ndarray) -> np.ndarray:
        tau = pin.rnea(full, data, qs[:7], qds[:7], qdds[:7])
        jac = pin.computeFrameJacobian(full, data, qs[:7], frame, pin.LOCAL_WORLD_ALIGNED)
        return np.concatenate([tau - jac.T @ wrench, [0.0]])

    effort = np.asarray(model.effort_limits_Nm)
    limits = np.column_stack([np.r_[-effort, -1e9], np.r_[effort, 1e9]])
    theirs = toppra_package().constraint.JointTorqueConstraint(
        inverse_dynamics, limits, np.zeros(8)
    )
    a, b, c, _, _, _, _ = theirs.compute_constraint_params(path, s)
    dynamics = path_dynamics(model, q, path(s, 1)[:, :7], path(s, 2)[:, :7], wrench)
    ours = torque_constraint(dynamics, effort).compute_constraint_params(path, s)
    for mine, toppra_s in zip(ours[:3], (a, b, c), strict=True):
        np.testing.assert_allclose(mine, toppra_s[:, :7], rtol=1e-10, atol=1e-9)
    np.testing.assert_array_equal(ours[3] @ np.ones(7), np.r_[np.ones(7), -np.ones(7)])
    np.testing.assert_array_equal(ours[4], np.r_[effort, effort])


@pytest.mark.parametrize("robot", ["panda", "fr3"])
def test_the_velocity_bounds_are_toppra_s_varying_joint_velocity_constraint(robot: str) -> None:
    from pandapen.robot.velocity_limits import velocity_bounds

    model = pp.load_model(locked_joints={}, robot=robot)
    s, q, path = _path(model)
    velocity = 0.5 * np.asarray(model.velocity_limits_rad_s)
    caps = np.linspace(0.05, 0.4, len(s))
    lower, upper = velocity_bounds(model, q, velocity)
    bounds = np.stack(
        [np.hstack([lower, -caps[:, None]]), np.hstack([upper, caps[:, None]])], axis=-1
    )
    theirs = toppra_package().constraint.JointVelocityConstraintVarying(
        lambda at: bounds[int(np.argmin(np.abs(s - at)))]
    )
    expected = theirs.compute_constraint_params(path, s)[6]
    found = velocity_constraint(model, q, path(s, 1)[:, :7], velocity, caps)
    xbound = found.compute_constraint_params(path, s)[6]
    # toppra's compiled bounds differ from the exact quotients by up to 1e-7 relative.
    np.testing.assert_allclose(xbound, expected, rtol=1e-6, atol=1e-12)
    assert np.any(xbound[:, 1] < caps**2 * (1 - 1e-6))  # some joint binds, not only the cap


def test_a_constraint_is_refused_on_another_grid() -> None:
    model = pp.load_model(locked_joints={})
    s, q, path = _path(model)
    found = velocity_constraint(model, q, path(s, 1)[:, :7], np.ones(7), np.ones(len(s)))
    with pytest.raises(ValueError, match="gridpoints"):
        found.compute_constraint_params(path, s[:-1])


def _mass_matrix(model: pp.PenModel, q: np.ndarray) -> np.ndarray:
    import pinocchio as pin

    upper = pin.crba(model.full, model.full.createData(), q)
    return np.asarray(np.triu(upper) + np.triu(upper, 1).T)


def test_the_bend_caps_hold_each_sides_torque_rate_to_its_share() -> None:
    model = pp.load_model(locked_joints={})
    s, q, path = _path(model)
    q_ss = path(s, 2)[:, :7]
    dynamics = path_dynamics(model, q, path(s, 1)[:, :7], q_ss, np.zeros(6))
    jerk, rate = np.full(7, 1e12), np.full(7, 1000.0)  # the torque rate alone binds
    caps = bend_caps(model, q, s, q_ss, dynamics, jerk, 10.0, rate)
    # The spline's own third derivative on each interval (constant there), its signs kept
    # (toppra's path is scipy's not-a-knot cubic spline).
    from scipy.interpolate import CubicSpline

    third = CubicSpline(s, q, bc_type="not-a-knot")(0.5 * (s[1:] + s[:-1]), 3)
    for k in range(len(s)):
        mass = _mass_matrix(model, q[k])
        for side in {max(k - 1, 0), min(k, len(s) - 2)}:
            torque_rate = np.abs(mass @ third[side]) * caps[k] ** 3
            assert torque_rate.max() <= BEND_SHARE * 1000.0 * (1 + 1e-9)
    assert caps.min() < 10.0  # the bends bind somewhere


def test_the_turning_bound_holds_a_bends_change_of_acceleration_to_its_share() -> None:
    model = pp.load_model(locked_joints={})
    s, q, path = _path(model)
    q_ss = path(s, 2)[:, :7]
    dynamics = path_dynamics(model, q, path(s, 1)[:, :7], q_ss, np.zeros(6))
    caps = np.linspace(0.05, 0.3, len(s))
    jerk, rate = np.full(7, 5000.0), np.full(7, 1000.0)
    found = turning_constraint(model, q, q_ss, dynamics, caps, jerk, rate)
    ubound = found.compute_constraint_params(path, s)[5]
    np.testing.assert_array_equal(ubound[:, 0], -ubound[:, 1])
    most = ubound[:, 1]
    for k in range(len(s)):
        # At the cap's speed and the bound's acceleration, 3 q_ss v a and 3 M q_ss v a.
        joints = 3.0 * np.abs(q_ss[k]) * caps[k] * most[k]
        torques = 3.0 * np.abs(_mass_matrix(model, q[k]) @ q_ss[k]) * caps[k] * most[k]
        share = max((joints / jerk).max(), (torques / rate).max())
        np.testing.assert_allclose(share, TURN_SHARE, rtol=1e-9)  # the tighter one binds
