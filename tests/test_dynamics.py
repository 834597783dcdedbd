"""The inertial torques the quasi-static model leaves out, against energy and a second path."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import pandapen as pp
from pandapen.checks.dynamics import trajectory_rates


@pytest.fixture(scope="module")
def smooth_trace(model: pp.PenModel) -> pp.Trace:
    return pp.trace_circle(model, pp.CircleSpec(0.1, 5.0, 2000, "smooth"))


def test_trajectory_rates_are_the_jacobian_solution_of_the_path_velocity(
    model: pp.PenModel, smooth_trace: pp.Trace
) -> None:
    qd, _ = trajectory_rates(model, smooth_trace)
    free = list(model.free_indices)
    for k in (1, 500, 1000, 1700):
        twist = np.concatenate([smooth_trace.path.velocity_in_world[k], np.zeros(3)])
        expected = np.linalg.solve(model.pen_tip_jacobian(smooth_trace.q_rad[k]), twist)
        np.testing.assert_allclose(qd[k, free], expected, atol=1e-4)
    assert np.all(qd[:, 2] == 0.0)  # q3 locked


def test_inertial_power_is_the_rate_of_kinetic_energy(
    model: pp.PenModel, smooth_trace: pp.Trace
) -> None:
    # q'^T (M q'' + C q') = d/dt (q'^T M q' / 2), because M' - 2C is skew-symmetric.
    profile = pp.torque_profile(model, smooth_trace)
    qd, _ = trajectory_rates(model, smooth_trace)
    full, data = model.full, model.full.createData()
    kinetic = np.array(
        [0.5 * v @ pin.crba(full, data, q) @ v for q, v in zip(smooth_trace.q_rad, qd, strict=True)]
    )
    rate = np.gradient(kinetic, smooth_trace.path.dt_s)
    power = np.einsum("kj,kj->k", qd, profile.dynamic_Nm)
    scale = np.abs(power).max()
    assert scale > 1e-3
    np.testing.assert_allclose(power[5:-5], rate[5:-5], atol=1e-3 * scale)


def test_inertial_torques_are_m_qdd_plus_nonlinear_minus_gravity(
    model: pp.PenModel, smooth_trace: pp.Trace
) -> None:
    profile = pp.torque_profile(model, smooth_trace)
    qd, qdd = trajectory_rates(model, smooth_trace)
    full, data = model.full, model.full.createData()
    for k in (0, 700, 1999):
        q = smooth_trace.q_rad[k]
        mass = pin.crba(full, data, q)
        mass = np.triu(mass) + np.triu(mass, 1).T
        coriolis = pin.nonLinearEffects(full, data, q, qd[k]) - pin.computeGeneralizedGravity(
            full, data, q
        )
        np.testing.assert_allclose(profile.dynamic_Nm[k], mass @ qdd[k] + coriolis, atol=1e-10)


def test_quasi_static_holds_far_better_at_200_s_than_at_5_s(model: pp.PenModel) -> None:
    fast = pp.torque_profile(model, pp.trace_circle(model, pp.CircleSpec(period_s=5.0)))
    slow = pp.torque_profile(model, pp.trace_circle(model, pp.CircleSpec(period_s=200.0)))
    # Inertial torques scale with 1/T^2: (200 / 5)^2 = 1600.
    ratio = fast.max_dynamic_torque_Nm / slow.max_dynamic_torque_Nm
    assert ratio == pytest.approx(1600.0, rel=0.02)
    assert fast.max_dynamic_torque_Nm < 0.05 * np.abs(fast.tau_Nm).max()
    np.testing.assert_allclose(fast.full_dynamics_Nm, fast.tau_Nm + fast.dynamic_Nm)
