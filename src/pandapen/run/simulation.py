"""Watch the physics: a drawing replayed in MuJoCo, the pen pressing on the board.

The scene is ``mujoco_scene``'s: the arm with its pen, the board and the floor. It is
driven at 1 kHz: MuJoCo's position actuators hold each joint on the planned trajectory
(joint feedback, integrated implicitly) while the inverse dynamics of the plan,
rnea(q, q', q'') - J^T F with the pen's planned force, plus the actuators' damping at the
planned speed, is applied as feed-forward joint torque.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.robot.model import PenModel
from pandapen.run.force_controller import offset_along_normal
from pandapen.run.mujoco_scene import SimulationSettings, build_mujoco_model, mujoco_package
from pandapen.run.pen_force import PenForceLaw, PenForceState

__all__ = ["SimulationResult", "simulate"]

PROGRESS_EVERY = 100
"""``simulate`` reports its progress every this many samples."""
REFERENCE_SPEED_SHARE = 0.05
"""The law's reference speed is low-passed by this share a step (5 ms at 0.25 ms steps)."""


@dataclass(frozen=True)
class SimulationResult:
    """What MuJoCo's arm did.

    Attributes:
        t_s: Sample times [s].
        q_rad: Measured joint positions, (N + 1, 7) [rad].
        pen_tip_in_world: The pen tip's position, (N + 1, 3) [m].
        contact_force_N: Normal force between pen and board, its mean over each sample
            period, (N + 1,) [N].
        settings: The settings used.
    """

    t_s: FloatArray
    q_rad: FloatArray
    pen_tip_in_world: FloatArray
    contact_force_N: FloatArray
    settings: SimulationSettings = field(default_factory=SimulationSettings)


def simulate(
    model: PenModel,
    q_rad: FloatArray,
    dt_s: float,
    wrench_in_world: FloatArray,
    board: Board,
    *,
    floor_z_m: float = 0.0,
    settings: SimulationSettings | None = None,
    real_board: Board | None = None,
    law: PenForceLaw | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> SimulationResult:
    """Replay a planned joint trajectory in MuJoCo and measure the pen's force.

    Args:
        model: The Pinocchio model the plan was made with (``urdf``, 7 joints in q).
        q_rad: Planned full configurations at each sample, (N + 1, 7) [rad].
        dt_s: Sample period of the plan [s] (a multiple of the MuJoCo step).
        wrench_in_world: The board's planned wrench on the pen at each sample, (N + 1, 6).
        board: The board.
        floor_z_m: Height of the floor [m].
        settings: Gains and contact parameters.
        real_board: Where the board really is (the plan's ``board`` by default): a board
            moved or tilted from the planned one.
        law: Run the pen-force law (``pen_force``) rather than the plan's schedule: touch
            down where the board is, push the planned force wherever it is, lift from it.
        progress: Called now and then with the samples simulated and their number.

    Returns:
        The measured motion and force, one row per plan sample.
    """
    import pinocchio as pin

    mujoco = mujoco_package()
    settings = SimulationSettings() if settings is None else settings
    sim = build_mujoco_model(
        model, board if real_board is None else real_board, floor_z_m, settings
    )
    data = mujoco.MjData(sim)
    steps = max(round(dt_s / settings.timestep_s), 1)
    q = np.asarray(q_rad, dtype=np.float64)
    velocity = np.gradient(q, dt_s, axis=0) if len(q) > 2 else np.zeros_like(q)
    acceleration = np.gradient(velocity, dt_s, axis=0) if len(q) > 2 else np.zeros_like(q)
    velocity[[0, -1]] = 0.0
    full, pin_data, frame = model.full, model.full.createData(), model.full_pen_frame_id
    # The actuators' damping acts on the measured speed: the feed-forward adds it back at
    # the planned speed, so that the feedback only acts on the tracking error.
    damping = settings.kv_ratio * np.asarray(settings.kp_Nm_rad)
    feed_forward = np.empty_like(q)
    free_motion = np.empty_like(q)
    push = np.empty_like(q)  # -J^T n: the torques of a unit push into the board
    normal_speed = np.empty(len(q))  # the plan's tip speed along the normal [m/s]
    for k in range(len(q)):
        # Gravity is compensated at the measured joints, as a Franka arm's controller does
        # (``gravity``, each step): the plan's feed-forward is its motion's alone. At the
        # planned joints it would push the pen by newtons wherever it draws off the planned
        # board (a low desk's 5 mm is 15 N).
        jac = pin.computeFrameJacobian(full, pin_data, q[k], frame, pin.LOCAL_WORLD_ALIGNED)
        tau = pin.rnea(full, pin_data, q[k], velocity[k], acceleration[k])
        tau = tau - pin.computeGeneralizedGravity(full, pin_data, q[k])
        feed_forward[k] = tau - jac.T @ wrench_in_world[k] + damping * velocity[k]
        free_motion[k] = tau + damping * velocity[k]
        push[k] = -jac[:3].T @ board.normal_in_world
        normal_speed[k] = float(board.normal_in_world @ (jac[:3] @ velocity[k]))
    planned_tip = np.array([model.pen_tip_pose(row)[0] for row in q])
    pressed = np.abs(wrench_in_world[:, :3]).sum(axis=1) > 0.0
    normal, right, up = board.normal_in_world, board.right_in_world, board.up_in_world
    arm = slice(0, 7)  # a compliant pen's slide is the eighth
    data.qpos[arm] = q[0]
    data.ctrl[:] = q[0]
    mujoco.mj_forward(sim, data)
    pen, plate = sim.geom("pen").id, sim.geom("board").id
    tip_site = sim.site("pen_tip").id
    held_site = sim.site("pen_held_tip").id
    measured, tips, forces = np.empty_like(q), np.empty((len(q), 3)), np.empty(len(q))
    force = np.zeros(6)
    position_jacobian = np.zeros((3, sim.nv))

    def gravity() -> FloatArray:
        """The gravity torques at the measured joints [Nm]."""
        return np.asarray(pin.computeGeneralizedGravity(full, pin_data, data.qpos[arm]))

    def along_normal() -> tuple[FloatArray, FloatArray]:
        """The held tip's position Jacobian (3, 7) and the joints per metre along the normal."""
        mujoco.mj_jacSite(sim, data, position_jacobian, None, held_site)
        tip_jacobian = np.array(position_jacobian[:, arm])
        return tip_jacobian, np.linalg.pinv(tip_jacobian) @ normal

    def moved_along(k: int, offset_m: float) -> FloatArray:
        """Joints near the plan's at sample k with the pen ``offset_m`` along the normal."""
        direction = along_normal()[1]
        return np.asarray(offset_along_normal(model, pin_data, q[k], normal, offset_m, direction))

    def pen_on_board() -> float:
        total = 0.0
        for i in range(data.ncon):
            touching = {data.contact[i].geom1, data.contact[i].geom2}
            if touching == {pen, plate}:
                mujoco.mj_contactForce(sim, data, i, force)
                total += force[0]
        return total

    share = np.abs(wrench_in_world[:, :3] @ normal)
    planned_force = float(share.max()) if share.size else 0.0
    share = share / planned_force if planned_force > 0.0 else share
    height_planned = (planned_tip - board.origin_in_world) @ normal
    state = None if law is None else PenForceState(law)
    last = 0.0
    joint_offset = np.zeros(7)
    reference_speed = np.zeros(7)
    touched = was_free = False
    for k in range(len(q)):
        if progress is not None and k % PROGRESS_EVERY == 0:
            progress(k, len(q))
        pushed = 0.0
        for _ in range(steps):
            target = q[k]
            if state is not None:
                tip = data.site_xpos[held_site]
                relative = tip - board.origin_in_world
                height = float(normal @ relative)
                along = (float(right @ relative), float(up @ relative))
                landing = (
                    last > state.law.touch_N
                    and not touched
                    and not state.in_contact
                    and share[k] <= 0.0
                )
                force_N, free = state.step(
                    float(share[k]), planned_force, height, float(height_planned[k]), last,
                    settings.timestep_s, along,
                )  # fmt: skip
                # Free: the target at the pen's height; else the plan moved as the law says.
                offset = float(normal @ (tip - planned_tip[k])) if free else state.offset_m
                if offset != 0.0:
                    target = moved_along(k, offset)
                # In the air the damping's compensation is at the reference's speed, not the
                # plan's: a pen held off the board while the plan goes on is not pushed on.
                moved_offset = (target - q[k]) - joint_offset
                joint_offset = target - q[k]
                # In contact too, at the reference's speed (low-passed: the pen's height
                # jitters by micrometres each step): where the pen draws off the planned
                # board its joints move otherwise than the plan's, and the damping's
                # compensation at the plan's speed alone would push it by newtons.
                reference_speed += REFERENCE_SPEED_SHARE * (
                    moved_offset / settings.timestep_s - reference_speed
                )
                if landing or free != was_free:
                    # The low-passed speed along the normal is stale when the pen meets the
                    # board (the law stops the reference there: the compensation of the
                    # plan's and its own speed into the board would go on pushing the pen
                    # in for milliseconds, most of a landing's peak) and when the law
                    # changes what the target is (the pen's height, the plan moved).
                    tip_jacobian, direction = along_normal()
                    speed = float(normal @ (tip_jacobian @ reference_speed))
                    into = normal_speed[k] + speed
                    if free != was_free:
                        reference_speed -= speed * direction
                    elif into < 0.0:
                        reference_speed -= into * direction
                was_free = free
                touched = last > state.law.touch_N
                data.qfrc_applied[arm] = (
                    free_motion[k] + damping * reference_speed + force_N * push[k] + gravity()
                )
                data.ctrl[:] = target
                mujoco.mj_step(sim, data)
                last = pen_on_board()
                pushed += last
                continue
            if pressed[k] and not settings.normal_feedback:
                # Move the target along the normal to where the pen is: no normal feedback.
                target = moved_along(
                    k, float(normal @ (data.site_xpos[held_site] - planned_tip[k]))
                )
            data.qfrc_applied[arm] = feed_forward[k] + gravity()
            data.ctrl[:] = target
            mujoco.mj_step(sim, data)
            pushed += pen_on_board()
        measured[k] = data.qpos[arm]
        tips[k] = data.site_xpos[tip_site]
        # The mean over the sample period (the impulse over dt), not one instant's: the
        # stiff contact rings at a few steps' period, which one instant per sample aliases.
        forces[k] = pushed / steps
    if progress is not None:
        progress(len(q), len(q))
    return SimulationResult(
        t_s=np.arange(len(q), dtype=np.float64) * dt_s,
        q_rad=measured,
        pen_tip_in_world=tips,
        contact_force_N=forces,
        settings=settings,
    )
