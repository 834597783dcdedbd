"""The seed's D-H model: plain-numpy D-H products and the seed's Jacobian method."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from conftest import random_configuration
from pandapen.robot.model import GEOMETRIES
from pandapen_cli.main import cli

# The seed's second D-H table, typed in again here: the test's own reference.
ALPHA = [math.pi / 2, -math.pi / 2, -math.pi / 2, math.pi / 2, math.pi / 2, -math.pi / 2, 0.0]
D = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, -0.207]
A = [0.0, 0.0, 0.088, -0.088, 0.0, 0.088, 0.0]
FREE = [0, 1, 3, 4, 5, 6]


def dh(theta: float, d: float, a: float, alpha: float) -> np.ndarray:
    """A_i = Rot z(theta) Trans z(d) Trans x(a) Rot x(alpha), the seed's matrix."""
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0.0, sa, ca, d],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def frames(q: np.ndarray) -> list[np.ndarray]:
    """T_0^0, T_1^0, ..., T_7^0 by the seed's product A_1 A_2 ... A_7."""
    out = [np.eye(4)]
    for i in range(7):
        out.append(out[-1] @ dh(q[i], D[i], A[i], ALPHA[i]))
    return out


@pytest.fixture(scope="module")
def seed_model() -> pp.PenModel:
    return pp.load_model(geometry="seed-dh")


def test_forward_kinematics_equals_the_product_of_the_a_matrices(
    rng: np.random.Generator,
) -> None:
    free_arm = pp.load_model(geometry="seed-dh", locked_joints={})
    for _ in range(10):
        q = rng.uniform(-math.pi, math.pi, 7)
        position, rotation = free_arm.pen_tip_pose(q)
        tip = frames(q)[-1]
        np.testing.assert_allclose(position, tip[:3, 3], atol=1e-12)
        np.testing.assert_allclose(rotation, tip[:3, :3], atol=1e-12)


def test_seed_jacobian_method_equals_pinocchio_frame_jacobian(
    seed_model: pp.PenModel, rng: np.random.Generator
) -> None:
    h = 1e-6
    for _ in range(5):
        q = rng.uniform(-math.pi, math.pi, 7)
        q[2] = 0.0  # joint 3 fixed
        seed = np.empty((6, 6))
        for column, i in enumerate(FREE):
            step = np.zeros(7)
            step[i] = h
            seed[:3, column] = (frames(q + step)[-1][:3, 3] - frames(q - step)[-1][:3, 3]) / (2 * h)
            seed[3:, column] = frames(q)[i][:3, 2]  # joint i turns about z_{i-1}
        np.testing.assert_allclose(seed_model.pen_tip_jacobian(q), seed, atol=1e-8)


def test_seed_dh_reproduces_the_homework_start_and_circle(seed_model: pp.PenModel) -> None:
    position, rotation = seed_model.pen_tip_pose(seed_model.seed_start())
    np.testing.assert_allclose(position, [0.679, 0.0, 0.825], atol=1e-12)
    np.testing.assert_allclose(-rotation[:, 2], [1.0, 0.0, 0.0], atol=1e-12)  # pen along +x
    np.testing.assert_allclose(seed_model.seed_start(), [0, 0, 0, math.pi / 2, 0, math.pi, 0])
    trace = pp.trace_circle(seed_model)
    np.testing.assert_allclose(trace.circle.center_in_world, [0.679, 0.0, 0.725], atol=1e-12)
    assert trace.max_position_error_m < 1e-6
    for k in (0, 300, 700, 1000):
        np.testing.assert_allclose(
            frames(trace.q_rad[k])[-1][:3, 3], trace.path.position_in_world[k], atol=1e-6
        )


def test_urdf_angles_map_to_the_seed_convention_by_signs(
    model: pp.PenModel, seed_model: pp.PenModel, rng: np.random.Generator
) -> None:
    signs = np.array([1, -1, 1, -1, 1, 1, -1])
    np.testing.assert_allclose(signs * model.seed_start(), seed_model.seed_start())
    # The table with the Panda's 0.0825 m elbow offset is the URDF's geometry exactly.
    exact = pp.load_model(geometry="seed-dh", dh_offset_m=0.0825)
    for _ in range(5):
        q = random_configuration(model, rng)
        urdf_tip, urdf_rotation = model.pen_tip_pose(q)
        exact_tip, exact_rotation = exact.pen_tip_pose(signs * q)
        np.testing.assert_allclose(exact_tip, urdf_tip, atol=1e-12)
        # D-H frame 7 has the pen along -z (d7 < 0), the URDF's pen frame along +z.
        np.testing.assert_allclose(exact_rotation, urdf_rotation @ np.diag([1, -1, -1]), atol=1e-12)
        # The seed's 0.088 m moves the pen by at most 2 x 5.5 mm (two offsets).
        seed_tip, _ = seed_model.pen_tip_pose(signs * q)
        assert np.linalg.norm(seed_tip - urdf_tip) <= 2 * 0.0055 + 1e-12


def test_seed_dh_limits_are_the_urdf_limits_in_the_seed_convention(
    model: pp.PenModel, seed_model: pp.PenModel
) -> None:
    np.testing.assert_allclose(seed_model.lower_limits_rad[3], 0.0698)
    np.testing.assert_allclose(seed_model.upper_limits_rad[3], 3.0718)
    np.testing.assert_allclose(seed_model.effort_limits_Nm, model.effort_limits_Nm)


def test_torques_on_the_massless_seed_model_are_refused(seed_model: pp.PenModel) -> None:
    with pytest.raises(pp.InvalidParameterError, match="no masses"):
        pp.torque_profile(seed_model, pp.trace_circle(seed_model, pp.CircleSpec(steps=50)))


def test_cli_model_option_selects_the_seed_geometry(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        cli, ["trace", "--model", "seed-dh", "--json", "--no-plot", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0
    report = json.loads(result.stdout)
    assert report["model"] == "seed-dh"
    np.testing.assert_allclose(report["start"], [0.679, 0.0, 0.825], atol=1e-12)
    refused = CliRunner().invoke(cli, ["torques", "--model", "seed-dh", "--out", str(tmp_path)])
    assert refused.exit_code == 2
    assert "no masses" in refused.stderr


def test_cli_model_choices_are_the_library_geometries() -> None:
    # The CLI spells the choices out so that --help need not import the library.
    trace_command = cli.commands["trace"]
    option = next(p for p in trace_command.params if p.name == "geometry")
    assert tuple(option.type.choices) == GEOMETRIES  # type: ignore[attr-defined]
