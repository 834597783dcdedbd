"""Limit checks: hand-made trajectories whose violations are known in advance."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import pandapen as pp


def with_motion(trace: pp.Trace, q: np.ndarray, qd: np.ndarray) -> pp.Trace:
    return dataclasses.replace(trace, q_rad=q, qd_rad_s=qd)


def test_joint_pushed_just_past_a_limit_is_named_with_the_right_time(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    t = seed_trace.t_s
    q = np.tile(model.seed_start(), (t.size, 1))
    upper = model.upper_limits_rad[0]
    q[:, 0] = np.where(t >= 1.5, upper + 1e-3, 0.0)  # q1 steps past its limit at t = 1.5 s
    report = pp.check_motion_limits(model, with_motion(seed_trace, q, np.zeros_like(q)))
    assert report.joints() == ("q1",)
    (violation,) = report.violations
    assert violation.quantity == "position"
    assert violation.first_time_s == pytest.approx(1.5, abs=1e-12)
    assert violation.worst_value == pytest.approx(upper + 1e-3)
    assert "q1 position leaves [-2.8973, 2.8973] rad at t = 1.500 s" in violation.describe()


def test_value_exactly_at_the_limit_is_allowed(model: pp.PenModel, seed_trace: pp.Trace) -> None:
    q = np.tile(model.seed_start(), (seed_trace.t_s.size, 1))
    q[:, 1] = model.lower_limits_rad[1]
    qd = np.zeros_like(q)
    qd[:, 4] = -model.velocity_limits_rad_s[4]
    assert pp.check_motion_limits(model, with_motion(seed_trace, q, qd)).ok


def test_velocity_violation_reports_the_worst_rate(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    q = np.tile(model.seed_start(), (seed_trace.t_s.size, 1))
    qd = np.zeros_like(q)
    qd[500:600, 6] = -3.0  # q7's limit is 2.61 rad/s
    report = pp.check_motion_limits(model, with_motion(seed_trace, q, qd))
    (violation,) = report.violations
    assert (violation.joint, violation.quantity, violation.unit) == ("q7", "velocity", "rad/s")
    assert violation.first_time_s == pytest.approx(seed_trace.t_s[500])
    assert violation.worst_value == -3.0


def test_seed_circle_breaks_exactly_the_q5_and_q7_position_limits(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    report = pp.check_motion_limits(model, seed_trace)
    assert report.joints("position") == ("q5", "q7")
    assert report.joints("velocity") == ()
    # q5 grows from 0 to 2 pi: it crosses 2.8973 rad a little before half way round.
    q5 = next(v for v in report.violations if v.joint == "q5")
    first = int(np.argmax(seed_trace.q_rad[:, 4] > 2.8973))
    assert q5.first_time_s == seed_trace.t_s[first]


def test_effort_limits_against_the_urdf(model: pp.PenModel, seed_profile: pp.TorqueProfile) -> None:
    assert pp.check_effort_limits(model, seed_profile).ok
    heavy = pp.torque_profile(model, pp.trace_circle(model), pp.Wrench([0.0, 0.0, -200.0]))
    report = pp.check_effort_limits(model, heavy)
    assert not report.ok
    for violation in report.violations:
        limit = model.effort_limits_Nm[pp.JOINT_NAMES.index(violation.joint)]
        assert abs(violation.worst_value) > limit


def test_the_fr3_carries_its_published_limits_and_the_pandas_kinematics() -> None:
    fr3, panda = pp.load_model(robot="fr3", locked_joints={}), pp.load_model(locked_joints={})
    limits = pp.published_limits("fr3")
    np.testing.assert_allclose(fr3.lower_limits_rad, limits.q_min_rad)
    np.testing.assert_allclose(
        fr3.upper_limits_rad, [2.7437, 1.7837, 2.9007, -0.1518, 2.8065, 4.5169, 3.0159]
    )
    np.testing.assert_allclose(fr3.velocity_limits_rad_s, limits.qd_max_rad_s)
    q = panda.seed_start() + 0.1
    np.testing.assert_allclose(fr3.pen_tip_pose(q)[0], panda.pen_tip_pose(q)[0], atol=1e-15)
    with pytest.raises(pp.InvalidParameterError, match="panda or fr3"):
        pp.published_limits("ur5")


def test_the_fr3_gravity_is_that_of_franky_sims_fr3_urdf(rng: np.random.Generator) -> None:
    franky_sim = pytest.importorskip("franky_sim", reason="the robot extra (franky-sim)")
    import pinocchio as pin

    urdf = Path(franky_sim.__file__).parent / "assets" / "fr3_clean.urdf"
    reference = pin.buildModelFromUrdf(str(urdf))
    ours = pp.load_model(robot="fr3", locked_joints={})
    for _ in range(5):
        q = rng.uniform(ours.lower_limits_rad, ours.upper_limits_rad)
        expected = pin.computeGeneralizedGravity(reference, reference.createData(), q)
        got = pin.computeGeneralizedGravity(ours.full, ours.full.createData(), q)
        np.testing.assert_allclose(got, expected, atol=1e-9)
