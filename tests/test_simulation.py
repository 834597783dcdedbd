"""The MuJoCo replay: the model matches Pinocchio's, and the force it measures is the push."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from conftest import on_a_terminal
from pandapen_cli.main import cli

mujoco = pytest.importorskip("mujoco", reason="the sim extra (mujoco) is not installed")

from pandapen.run.mujoco_scene import build_mujoco_model  # noqa: E402
from pandapen.run.simulation import simulate  # noqa: E402

BOARD = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))


@pytest.mark.parametrize("robot", ["panda", "fr3"])
def test_masses_and_the_pen_tip_match_the_pinocchio_model(
    rng: np.random.Generator, robot: str
) -> None:
    model = pp.load_model(pen_length_m=0.12, pen_mass_kg=0.05, locked_joints={}, robot=robot)
    sim = build_mujoco_model(model, BOARD)
    data = mujoco.MjData(sim)
    # Body masses: MuJoCo's links (and the pen) against Pinocchio's inertias.
    masses = [sim.body(f"panda_link{i}").mass[0] for i in range(1, 8)]
    pinocchio_masses = [model.full.inertias[j].mass for j in range(1, 8)]
    np.testing.assert_allclose(masses[:6], pinocchio_masses[:6], rtol=1e-9)
    # Link 7 carries the pen in Pinocchio; in MuJoCo the pen is a body of its own.
    np.testing.assert_allclose(masses[6] + sim.body("pen").mass[0], pinocchio_masses[6], rtol=1e-9)
    for _ in range(5):
        q = rng.uniform(model.lower_limits_rad, model.upper_limits_rad)
        data.qpos[:] = q
        mujoco.mj_forward(sim, data)
        position, _ = model.pen_tip_pose(q)
        np.testing.assert_allclose(data.site_xpos[sim.site("pen_tip").id], position, atol=1e-12)
    # The generalized gravity agrees (the pen's mass included).
    data.qpos[:] = q
    data.qvel[:] = 0.0
    mujoco.mj_forward(sim, data)
    import pinocchio as pin

    gravity = pin.computeGeneralizedGravity(model.full, model.full.createData(), q)
    np.testing.assert_allclose(data.qfrc_bias, gravity, atol=1e-9)
    # And the joint-space mass matrix: every link's inertia tensor, not its mass alone.
    mass_matrix = np.zeros((sim.nv, sim.nv))
    mujoco.mj_fullM(sim, data, mass_matrix)
    expected = pin.crba(model.full, model.full.createData(), q)
    expected = np.triu(expected) + np.triu(expected, 1).T
    np.testing.assert_allclose(mass_matrix, expected, atol=1e-9)


def test_a_pen_held_against_the_board_presses_with_the_planned_force() -> None:
    plan = pp.plan_drawing(
        pp.drawing_from_polylines([[(0.0, 0.0), (0.01, 0.0)]]),
        BOARD,
        pp.StrokeTiming(rate_hz=1000.0),
    )
    on_board = int(np.flatnonzero(plan.path.contact >= 1.0)[0])
    q = np.repeat(plan.trace.q_rad[on_board : on_board + 1], 1500, axis=0)
    for push in (5.0, 2.0):
        wrench = np.zeros((len(q), 6))
        wrench[:, :3] = push * BOARD.normal_in_world
        result = simulate(plan.model, q, 1e-3, wrench, BOARD)
        settled = result.contact_force_N[500:]
        np.testing.assert_allclose(settled, push, rtol=2e-3)
    # With no push the pen only touches: no force.
    result = simulate(plan.model, q, 1e-3, np.zeros((len(q), 6)), BOARD)
    assert result.contact_force_N[500:].max() < 1e-3


def test_simulate_a_drawing_presses_about_5_n_and_leaves_the_board_in_travel(
    panda_hi: Path,
) -> None:
    runner = CliRunner()
    result = runner.invoke(cli, ["simulate", str(panda_hi), "--json", "--no-plot"])
    assert result.exit_code == 0, result.stderr
    report = json.loads(result.stdout)
    # The force averaged over each 1 ms sample stays within 2% of the plan's while drawing
    # at constant speed (the instant at each sample rang between 4.3 and 5.8 N).
    assert report["force_median_N"] == pytest.approx(5.0, abs=0.02)
    assert report["force_min_N"] > 4.9
    assert report["force_max_N"] < 5.1
    assert report["drawing_contact_share"] == 1.0
    assert report["travel_free_share"] > 0.95
    assert report["max_tip_deviation_m"] < 2e-3
    table = np.loadtxt(panda_hi / "simulated.csv", delimiter=",", skiprows=1)
    assert table.shape[1] == 12
    # On a terminal it shows what it is doing (and --json above showed none of it).
    _, shown = on_a_terminal(["simulate", str(panda_hi), "--no-plot"])
    assert "simulating" in shown


def test_simulate_refuses_a_folder_without_a_drawing(tmp_path: Path) -> None:
    result = CliRunner().invoke(cli, ["simulate", str(tmp_path)])
    assert result.exit_code == 2
    assert "drawing.json missing" in result.stderr
