"""Quasi-static torques against a second computation and the potential energy."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import pandapen as pp
from conftest import random_configuration
from pandapen_urdf import urdf_path
from urdf_reference import link_poses, parse

GRAVITY = 9.81


def potential_energy(q: np.ndarray) -> float:
    """Sum of m_i g z_ci from the URDF's masses and centres, links posed in plain numpy."""
    joints, inertials = parse(urdf_path())
    poses = link_poses(joints, {f"panda_joint{i + 1}": v for i, v in enumerate(q)})
    energy = 0.0
    for link, inertial in inertials.items():
        centre = poses[link] @ np.append(inertial.xyz, 1.0)
        energy += inertial.mass * GRAVITY * centre[2]
    return energy


def test_gravity_is_the_gradient_of_the_potential_energy(
    model: pp.PenModel, rng: np.random.Generator
) -> None:
    h = 1e-6
    no_force = pp.Wrench([0.0, 0.0, 0.0])
    for _ in range(4):
        q = random_configuration(model, rng)
        _, gravity, contact = pp.quasi_static_torques(model, q, no_force)
        numeric = np.array(
            [
                (potential_energy(q + h * e) - potential_energy(q - h * e)) / (2 * h)
                for e in np.eye(7)
            ]
        )
        np.testing.assert_allclose(gravity, numeric, atol=1e-6)
        np.testing.assert_array_equal(contact, 0.0)


def test_torques_match_inverse_dynamics_with_the_board_wrench_applied(
    model: pp.PenModel, rng: np.random.Generator
) -> None:
    full = model.full
    data = full.createData()
    wrench = pp.Wrench([-5.0, 1.0, 2.0], [0.1, -0.2, 0.3])
    joint = full.frames[model.full_pen_frame_id].parentJoint
    for _ in range(4):
        q = random_configuration(model, rng)
        tau, _, _ = pp.quasi_static_torques(model, q, wrench)
        pin.framesForwardKinematics(full, data, q)
        tip_world_aligned = pin.SE3(np.eye(3), data.oMf[model.full_pen_frame_id].translation)
        on_tip = pin.Force(wrench.force_in_world_N, wrench.moment_in_world_Nm)
        fext = pin.StdVec_Force()
        for _ in range(full.njoints):
            fext.append(pin.Force.Zero())
        fext[joint] = (data.oMi[joint].inverse() * tip_world_aligned).act(on_tip)
        zero = np.zeros(full.nv)
        expected = pin.rnea(full, data, q, zero, zero, fext)
        np.testing.assert_allclose(tau, expected, atol=1e-10)


def test_seed_force_at_the_start_pose_by_hand(model: pp.PenModel) -> None:
    # At q(0) the horizontal axes of joints 2, 4 and 6 lie 0.4865 m below, 0.1705 m
    # below and 0.088 m above the tip (0.8195 - 0.333, 0.8195 - 0.649, 0.9075 - 0.8195);
    # joint 2's axis is +y, joints 4 and 6 are -y. With F = -5 N along x, each carries
    # -(z_i x (p - o_i)) . F = 5 N times its signed lever arm; the others carry nothing.
    _, _, contact = pp.quasi_static_torques(model, model.seed_start(), pp.Wrench([-5, 0, 0]))
    expected = [0, 5 * 0.4865, 0, 5 * -0.1705, 0, 5 * -0.088, 0]
    np.testing.assert_allclose(contact, expected, atol=1e-12)


def test_locked_joint_carries_load_and_free_joints_match_the_reduced_model(
    model: pp.PenModel, seed_profile: pp.TorqueProfile
) -> None:
    reduced = model.reduced
    data = reduced.createData()
    f = seed_profile.wrench.vector
    for k in (0, 400, 800):
        q = model.free(seed_profile.q_rad[k])
        g = pin.computeGeneralizedGravity(reduced, data, q)
        j = pin.computeFrameJacobian(reduced, data, q, model.pen_frame_id, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(
            seed_profile.tau_Nm[k, list(model.free_indices)], g - j.T @ f, atol=1e-10
        )
    assert np.abs(seed_profile.tau_Nm[:, 2]).max() > 0.01  # tau3: the lock holds a load


def test_profile_parts_add_up(seed_profile: pp.TorqueProfile) -> None:
    np.testing.assert_allclose(
        seed_profile.tau_Nm, seed_profile.gravity_Nm + seed_profile.contact_Nm, atol=1e-12
    )
    assert seed_profile.tau_Nm.shape == (1001, 7)


@pytest.mark.parametrize("force", [[1.0, 2.0], [np.nan, 0.0, 0.0], [1.0, 2.0, 3.0, 4.0]])
def test_bad_wrench_is_refused(force: list[float]) -> None:
    with pytest.raises(pp.InvalidParameterError, match="force"):
        pp.Wrench(force)
