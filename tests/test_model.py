"""The Panda-with-pen model: joints, start pose, pen frame and its Jacobian."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

import pandapen as pp
from conftest import random_configuration


def test_joint3_is_locked_leaving_six_named_joints(
    model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    assert model.free_joint_names == ("q1", "q2", "q4", "q5", "q6", "q7")
    # The arm's seven name the columns of every array, the model's as a trace's.
    assert model.joint_names == seed_trace.joint_names == pp.JOINT_NAMES
    assert model.reduced.nq == 6
    assert model.full.nq == 7
    assert model.locked_joints == (("q3", 0.0),)


def test_seed_start_puts_the_pen_tip_at_s_pointing_along_plus_x(model: pp.PenModel) -> None:
    position, rotation = model.pen_tip_pose(model.seed_start())
    np.testing.assert_allclose(position, [0.6735, 0.0, 0.8195], atol=1e-12)
    np.testing.assert_allclose(rotation[:, 2], [1.0, 0.0, 0.0], atol=1e-12)


def test_seed_start_is_the_seed_pose_in_urdf_convention(model: pp.PenModel) -> None:
    np.testing.assert_allclose(model.seed_start(), [0, 0, 0, -math.pi / 2, 0, math.pi, 0])


def test_pen_length_moves_the_tip_along_the_pen_axis(model: pp.PenModel) -> None:
    longer = pp.load_model(pen_length_m=0.25)
    q = model.seed_start()
    base, rotation = model.pen_tip_pose(q)
    tip, _ = longer.pen_tip_pose(q)
    np.testing.assert_allclose(tip - base, 0.15 * rotation[:, 2], atol=1e-12)


def test_pen_mass_adds_a_rod_centred_half_way_along_the_pen() -> None:
    light = pp.load_model(pen_mass_kg=0.0)
    heavy = pp.load_model(pen_mass_kg=0.2, pen_length_m=0.1)
    mass = [sum(i.mass for i in m.full.inertias) for m in (light, heavy)]
    assert mass[1] - mass[0] == pytest.approx(0.2, abs=1e-12)
    # Gravity torque difference = that of a 0.2 kg point at the pen's middle.
    q = light.seed_start()
    dg = pin.computeGeneralizedGravity(heavy.full, heavy.full.createData(), q) - (
        pin.computeGeneralizedGravity(light.full, light.full.createData(), q)
    )
    half = pp.load_model(pen_length_m=0.05)
    jac = half.full.createData()
    j_mid = pin.computeFrameJacobian(
        half.full, jac, q, half.full_pen_frame_id, pin.LOCAL_WORLD_ALIGNED
    )
    expected = -j_mid[:3].T @ (0.2 * np.array([0.0, 0.0, -9.81]))
    np.testing.assert_allclose(dg, expected, atol=1e-10)


def test_jacobian_matches_finite_differences_of_the_pen_tip_pose(
    model: pp.PenModel, rng: np.random.Generator
) -> None:
    h = 1e-6
    for _ in range(5):
        q = random_configuration(model, rng)
        jacobian = model.pen_tip_jacobian(q)
        assert jacobian.shape == (6, 6)
        numeric = np.empty((6, 6))
        for column, index in enumerate(model.free_indices):
            dq = np.zeros(7)
            dq[index] = h
            p_plus, r_plus = model.pen_tip_pose(q + dq)
            p_minus, r_minus = model.pen_tip_pose(q - dq)
            numeric[:3, column] = (p_plus - p_minus) / (2 * h)
            numeric[3:, column] = pin.log3(r_plus @ r_minus.T) / (2 * h)
        np.testing.assert_allclose(jacobian, numeric, atol=1e-8)


def test_jacobian_at_the_seed_start_is_square_and_invertible(model: pp.PenModel) -> None:
    jacobian = model.pen_tip_jacobian(model.seed_start())
    assert np.linalg.cond(jacobian) == pytest.approx(38.55, abs=0.01)


def test_joint3_can_be_locked_at_another_value() -> None:
    locked = pp.load_model(locked_joints={"q3": -2.0})
    assert locked.seed_start()[2] == -2.0
    assert locked.free_joint_names == ("q1", "q2", "q4", "q5", "q6", "q7")


@pytest.mark.parametrize(
    ("locks", "message"),
    [
        ({"q8": 0.0}, "locked joint"),
        ({"q3": 3.5}, "q3 lock value"),
        ({"q3": math.nan}, "q3 lock value"),
    ],
)
def test_bad_locked_joint_is_refused(locks: dict[str, float], message: str) -> None:
    with pytest.raises(pp.InvalidParameterError, match=message):
        pp.load_model(locked_joints=locks)


@pytest.mark.parametrize(("length", "mass"), [(0.0, 0.0), (-0.1, 0.0), (0.1, -1.0), (math.inf, 0)])
def test_bad_pen_is_refused(length: float, mass: float) -> None:
    with pytest.raises(pp.InvalidParameterError):
        pp.load_model(pen_length_m=length, pen_mass_kg=mass)


def test_configuration_with_a_moved_locked_joint_is_refused(model: pp.PenModel) -> None:
    q = model.seed_start()
    q[2] = 0.3
    with pytest.raises(pp.InvalidParameterError, match="locked"):
        model.pen_tip_pose(q)


def test_a_trace_of_another_model_is_refused(model: pp.PenModel, seed_trace: pp.Trace) -> None:
    model.check_trace(seed_trace)  # its own
    elsewhere = pp.load_model(locked_joints={"q3": 0.5})
    with pytest.raises(pp.InvalidParameterError, match="q3 away from its lock"):
        pp.torque_profile(elsewhere, seed_trace)
    free = pp.load_model(locked_joints={})
    with pytest.raises(pp.InvalidParameterError, match="free joints q1, q2, q4"):
        pp.joint_motion(free, seed_trace)
    with pytest.raises(pp.InvalidParameterError, match="a trace of this model"):
        pp.check_collisions(elsewhere, seed_trace)
