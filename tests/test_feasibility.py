"""The feasibility report against hand-made motions whose violations are known in advance."""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

import numpy as np
import pytest

import pandapen as pp

REFERENCE = Path(__file__).resolve().parents[2] / "shared" / "reference" / "panda-joint-limits.csv"


def ramp(model: pp.PenModel, trace: pp.Trace, joint: int, end_value: float) -> pp.Trace:
    """The seed's start held still, except one joint ramping linearly from 0 to end_value."""
    t = trace.t_s
    q = np.tile(model.seed_start(), (t.size, 1))
    q[:, joint] = end_value * t / t[-1]
    return dataclasses.replace(trace, q_rad=q, qd_rad_s=np.zeros_like(q))


def test_published_limits_agree_with_the_urdf(model: pp.PenModel) -> None:
    limits = pp.published_limits()
    np.testing.assert_allclose(limits.q_min_rad, model.lower_limits_rad, atol=1e-4)
    np.testing.assert_allclose(limits.q_max_rad, model.upper_limits_rad, atol=1e-4)
    np.testing.assert_allclose(limits.qd_max_rad_s, model.velocity_limits_rad_s, atol=1e-3)
    np.testing.assert_allclose(limits.tau_max_Nm, model.effort_limits_Nm)
    np.testing.assert_allclose(limits.qdd_max_rad_s2, [15, 7.5, 10, 12.5, 15, 20, 20])
    np.testing.assert_allclose(limits.jerk_max_rad_s3, [7500, 3750, 5000, 6250, 7500, 10000, 10000])


@pytest.mark.skipif(not REFERENCE.exists(), reason="the shared reference folder is not beside")
def test_shipped_limits_are_the_reference_file() -> None:
    shipped = Path(pp.__file__).parent / "robot" / "data" / "panda_joint_limits.csv"
    assert shipped.read_text() == REFERENCE.read_text()


def test_ramp_past_a_position_limit_is_named_with_the_first_time(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    # q1 ramps 0 -> 3.0 rad in 5 s: it passes 2.8973 at t = 5 * 2.8973 / 3 = 4.8288 s,
    # so the first sample outside is t = 4.830 s (dt = 5 ms).
    report = pp.check_feasibility(model, ramp(model, seed_trace, 0, 3.0))
    position = [v for v in report.violations if v.quantity == "position"]
    assert [v.joint for v in position] == ["q1"]
    assert position[0].first_time_s == pytest.approx(4.830, abs=1e-9)
    assert position[0].worst_value == pytest.approx(3.0)
    usage = report.joints[0]
    assert usage.q_max_rad == pytest.approx(3.0)
    # Speed 0.6 rad/s throughout, inside 2.175 rad/s: no velocity violation.
    assert usage.qd_peak_rad_s == pytest.approx(0.6, rel=1e-9)
    assert "velocity" not in {v.quantity for v in report.violations}
    # From rest to 0.6 rad/s in one 5 ms step: 120 rad/s^2 > 15 at t = 0, and 120 / dt jerk.
    acceleration = next(v for v in report.violations if v.quantity == "acceleration")
    assert (acceleration.joint, acceleration.first_time_s) == ("q1", 0.0)
    assert usage.qdd_peak_rad_s2 == pytest.approx(120.0, rel=1e-9)
    assert usage.jerk_peak_rad_s3 == pytest.approx(120.0 / 0.005, rel=1e-9)
    assert not report.feasible
    assert report.first_failure is not None
    assert report.first_failure.startswith("q1 acceleration")


def test_slow_ramp_inside_every_limit_is_feasible_but_for_the_conditioning(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    report = pp.check_feasibility(model, ramp(model, seed_trace, 0, 0.05))
    assert report.violations == ()
    # The seed's pose has condition number 38.6 > 30: a servo controller would halt.
    assert report.conditioning.first_halt_time_s == 0.0
    assert not report.feasible
    relaxed = pp.check_feasibility(
        model, ramp(model, seed_trace, 0, 0.05), slowdown_condition=40.0, halt_condition=50.0
    )
    assert relaxed.feasible
    assert relaxed.first_failure is None


def test_seed_task_fails_q5_and_q7_position_at_2_275_s(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    report = pp.check_feasibility(model, seed_trace)
    position = {v.joint: v.first_time_s for v in report.violations if v.quantity == "position"}
    assert position == pytest.approx({"q5": 2.275, "q7": 2.275}, abs=1e-9)
    assert report.conditioning.condition_max == pytest.approx(38.55, abs=0.01)
    np.testing.assert_allclose(
        report.conditioning.condition_number, seed_trace.condition_number, rtol=1e-12
    )


def test_the_smallest_singular_value_is_also_given_where_the_condition_number_peaks(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    # A slice of the seed's circle where the two extremes fall at different samples.
    condition = seed_trace.task_condition_number[400:700]
    sigma = seed_trace.task_singular_values[400:700, -1]
    k = int(np.argmax(condition))
    assert k != int(np.argmin(sigma))
    c = dataclasses.replace(
        pp.check_feasibility(model, seed_trace).conditioning,
        condition_number=condition,
        smallest_singular_value=sigma,
    )
    least = np.linalg.svd(seed_trace.jacobian[400 + k], compute_uv=False)[-1]
    assert c.sigma_at_condition_max == pytest.approx(least, rel=1e-9)
    assert c.sigma_at_condition_max > float(sigma.min())


def test_conditioning_thresholds_are_validated(model: pp.PenModel, seed_trace: pp.Trace) -> None:
    with pytest.raises(pp.InvalidParameterError, match="slowdown_condition"):
        pp.check_feasibility(model, seed_trace, slowdown_condition=40.0, halt_condition=30.0)


def test_joint_motion_differences_by_hand(model: pp.PenModel, seed_trace: pp.Trace) -> None:
    motion = pp.joint_motion(model, ramp(model, seed_trace, 0, 1.0))
    # At rest after T: the last velocity is zero, and the stop is a deceleration spike.
    assert motion.qd_rad_s[-1, 0] == 0.0
    np.testing.assert_allclose(motion.qd_rad_s[:-1, 0], 0.2, rtol=1e-9)
    assert motion.qdd_rad_s2[-1, 0] == pytest.approx(-0.2 / 0.005)
    np.testing.assert_allclose(motion.qdd_rad_s2[1:-1, 0], 0.0, atol=1e-9)


def test_shipped_table_has_a_row_per_joint() -> None:
    shipped = Path(pp.__file__).parent / "robot" / "data" / "panda_joint_limits.csv"
    rows = list(csv.DictReader(shipped.read_text().splitlines()))
    assert [row["joint"] for row in rows] == [f"panda_joint{i}" for i in range(1, 8)]


def test_torque_rate_is_the_rate_of_the_full_dynamics_torque(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    import pinocchio as pin

    # q2 ramps 0 -> 0.5 rad in 5 s: gravity's torque changes, the inertial part is tiny.
    slow = ramp(model, seed_trace, 1, 0.5)
    report = pp.check_feasibility(model, slow, pp.Wrench([0.0, 0.0, 0.0]))
    data = model.full.createData()
    gravity = np.array([pin.computeGeneralizedGravity(model.full, data, q) for q in slow.q_rad])
    rate = np.abs(np.gradient(gravity, slow.path.dt_s, axis=0)).max(axis=0)
    peaks = np.array([u.tau_rate_peak_Nm_s for u in report.joints])
    np.testing.assert_allclose(peaks[1], rate[1], rtol=0.05)
    assert np.all(peaks < 1000.0)
    assert "effort rate" not in {v.quantity for v in report.violations}
    # The same ramp 1000 times faster breaks the 1000 Nm/s torque-rate limit of joint 2.
    fast = dataclasses.replace(
        slow, path=dataclasses.replace(slow.path, t_s=slow.path.t_s / 1000.0)
    )
    broken = pp.check_feasibility(model, fast, pp.Wrench([0.0, 0.0, 0.0]))
    assert "q2" in {v.joint for v in broken.violations if v.quantity == "effort rate"}


def test_joint_usage_by_name_and_short_reprs(model: pp.PenModel, seed_trace: pp.Trace) -> None:
    report = pp.check_feasibility(model, seed_trace, collisions=False)
    assert report.joint("q5") is report.joints[4]
    with pytest.raises(pp.InvalidParameterError, match="q1, q2"):
        report.joint("q9")
    assert len(repr(model)) < 120
    assert len(repr(seed_trace)) < 200
