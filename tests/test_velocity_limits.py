"""The FR3's position-dependent velocity limits: the formula, the checks and the timing."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import pandapen as pp
from pandapen.robot.velocity_limits import TOLERANCE_RAD_S, velocity_bounds, velocity_envelope
from pandapen.timing.optimal import scaled_limits, toppra_law


def libfranka_upper(q: list[float]) -> list[float]:
    """``computeUpperLimitsJointVelocity`` of libfranka's rate_limiting.h, as written there."""
    rows = [
        (2.62, 0.30, 12.0, 2.75010),
        (2.62, 0.20, 5.17, 1.79180),
        (2.62, 0.20, 7.00, 2.90650),
        (2.62, 0.30, 8.00, -0.1458),
        (5.26, 0.35, 34.0, 2.81010),
        (4.18, 0.35, 11.0, 4.52050),
        (5.26, 0.35, 34.0, 3.01960),
    ]
    return [
        min(top, max(0.0, -offset + math.sqrt(max(0.0, k * (bound - qi))))) - 1e-3
        for (top, offset, k, bound), qi in zip(rows, q, strict=True)
    ]


def libfranka_lower(q: list[float]) -> list[float]:
    """``computeLowerLimitsJointVelocity`` of libfranka's rate_limiting.h, as written there."""
    rows = [
        (2.62, 0.30, 12.0, 2.750100),
        (2.62, 0.20, 5.17, 1.791800),
        (2.62, 0.20, 7.00, 2.906500),
        (2.62, 0.30, 8.00, 3.048100),
        (5.26, 0.35, 34.0, 2.810100),
        (4.18, 0.35, 11.0, -0.54092),
        (5.26, 0.35, 34.0, 3.019600),
    ]
    return [
        max(-top, min(0.0, offset - math.sqrt(max(0.0, k * (bound + qi))))) + 1e-3
        for (top, offset, k, bound), qi in zip(rows, q, strict=True)
    ]


@pytest.fixture(scope="module")
def fr3() -> pp.PenModel:
    return pp.load_model(robot="fr3")


def test_the_envelope_is_libfranka_s_inside_the_position_limits(fr3: pp.PenModel) -> None:
    generator = np.random.default_rng(3)
    q = generator.uniform(fr3.lower_limits_rad, fr3.upper_limits_rad, size=(2000, 7))
    envelope = velocity_envelope("fr3")
    assert envelope is not None
    lower, upper = envelope.bounds(q)
    expected_upper = np.array([libfranka_upper(list(row)) for row in q])
    expected_lower = np.array([libfranka_lower(list(row)) for row in q])
    # libfranka's tolerance may take a limit past zero at the very edge; pandapen's
    # stops at zero (standing still is always allowed): equal wherever that is not so.
    np.testing.assert_allclose(upper, np.maximum(expected_upper, 0.0), atol=1e-12)
    np.testing.assert_allclose(lower, np.minimum(expected_lower, 0.0), atol=1e-12)
    # Away from the limits, the constant ones; at the position limits, almost nothing.
    middle = 0.5 * (fr3.lower_limits_rad + fr3.upper_limits_rad)
    low, high = envelope.bounds(middle[None, :])
    np.testing.assert_allclose(high[0], fr3.velocity_limits_rad_s - TOLERANCE_RAD_S, atol=1e-12)
    np.testing.assert_allclose(low[0], -fr3.velocity_limits_rad_s + TOLERANCE_RAD_S, atol=1e-12)
    assert np.all(envelope.bounds(fr3.upper_limits_rad[None, :])[1] < 0.05)
    assert velocity_envelope("panda") is None


def test_an_fr3_near_its_limit_is_too_fast_where_a_panda_is_not(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    # Joint 1 from 2.60 to 2.70 rad in 5 s is 0.02 rad/s, far below 2.62 rad/s; from 2.70
    # to 2.74 rad within 0.1 s it is 0.4 rad/s, above the FR3's limit there (~0.3 rad/s).
    t = seed_trace.t_s
    q1 = np.interp(t, [0.0, 4.9, 5.0], [2.60, 2.70, 2.74])
    fr3 = pp.load_model(robot="fr3")
    for arm in (model, fr3):
        q = np.tile(arm.seed_start(), (t.size, 1))
        q[:, 0] = q1
        trace = dataclasses.replace(seed_trace, q_rad=q)
        found = [v for v in pp.check_feasibility(arm, trace).violations if v.quantity == "velocity"]
        if arm.robot == "panda":
            assert found == []
            continue
        assert [v.joint for v in found] == ["q1"]
        assert found[0].position_dependent
        assert 4.9 <= found[0].first_time_s <= 5.0
        _, upper = velocity_bounds(fr3, q)
        k = int(np.searchsorted(t, found[0].first_time_s))
        assert found[0].upper == pytest.approx(upper[k, 0])
        assert upper[k, 0] < 0.4
        assert "its limits at that position" in found[0].describe()


def test_toppra_keeps_an_fr3_stroke_within_the_envelope(fr3: pp.PenModel) -> None:
    # A stroke that takes joint 1 to 2.70 rad, 0.044 rad from its limit: the time law
    # slows it down there, within the envelope at every sample.
    s = np.linspace(0.0, 0.05, 51)
    q = np.tile(fr3.seed_start(), (s.size, 1))
    q[:, 0] = 2.40 + 6.0 * s
    law, _ = toppra_law(
        fr3, s, "the test stroke", q, scaled_limits(fr3, 1.0), np.zeros(6), 1.0, 1000.0
    )
    q1 = np.interp(law.s_m, s, q[:, 0])
    qd1 = 6.0 * law.rate_m_s
    _, upper = velocity_bounds(fr3, np.column_stack([q1, np.tile(q[0, 1:], (len(q1), 1))]))
    assert qd1.max() > 1.0  # fast where it may be
    assert np.all(qd1 <= upper[:, 0] + 0.02)
