"""Watch the physics: a drawing replayed in MuJoCo, the pen pressing on the board.

The MuJoCo model is built from pandapen's own URDF (the hand removed; the visual DAE
meshes dropped, the STL collision meshes kept as the links' shapes), with the pen as a
capsule on the flange carrying its mass (a uniform rod, as in the Pinocchio model), the
board as a fixed box whose surface is the drawing's board, and the floor. It is driven at
1 kHz: MuJoCo's position actuators hold each joint on the planned trajectory (joint
feedback, integrated implicitly) while the inverse dynamics of the plan, rnea(q, q', q'')
- J^T F with the pen's planned force, plus the actuators' damping at the planned speed,
is applied as feed-forward joint torque.

The deliberate choices that decide the measured force (``SimulationSettings``): the
pen-board contact is frictionless (``condim`` 1: the plan has no friction model) and stiff
(``solref`` 2 ms, critically damped: a softer contact lets the pen sink in, and the joint
feedback then takes up part of the push); only the pen and the board touch (the links'
collisions are pandapen's own checks); the feedback gains are those of MuJoCo Menagerie's
Panda, the damping a tenth of the stiffness.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.errors import MissingDependencyError
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.run.pen_force import PenForceLaw, PenForceState, offset_along_normal

__all__ = [
    "SimulationResult",
    "SimulationSettings",
    "build_mujoco_model",
    "simulate",
]

PEN_RADIUS_M = 0.005
PROGRESS_EVERY = 100
"""``simulate`` reports its progress every this many samples."""
BOARD_THICKNESS_M = 0.02
REFERENCE_SPEED_SHARE = 0.05
"""The law's reference speed is low-passed by this share a step (5 ms at 0.25 ms steps)."""


@dataclass(frozen=True)
class SimulationSettings:
    """How the replay is run.

    Attributes:
        kp_Nm_rad: Joint feedback stiffness of each position actuator [Nm/rad].
        kv_ratio: Joint feedback damping as a share of the stiffness [s].
        contact_time_constant_s: The pen-board contact's ``solref`` time constant [s].
        contact_damping_ratio: Its damping ratio.
        friction: Whether the pen-board contact has friction (``condim`` 3, mu = 0.1).
        normal_feedback: Whether the joint feedback also acts along the board's normal
            while the pen is on the board. False (default): its target follows the pen's
            measured height, so that it holds the pen's place on the board and the push
            is the feed-forward's alone (position control along the board, force control
            across it); True: plain joint feedback on the plan, which resists every
            micrometre the pen sinks into the contact and takes up part of the push.
        timestep_s: MuJoCo's step [s]; the plan's samples are held for their period.
        pen_spring_N_m: A compliant pen: its holder's spring along the pen's axis [N/m]
            (None: a rigid pen); the pen slides back into it when pressed.
        pen_travel_m: How far the compliant pen can slide back [m].
    """

    kp_Nm_rad: tuple[float, ...] = (4500.0, 4500.0, 3500.0, 3500.0, 2000.0, 2000.0, 2000.0)
    kv_ratio: float = 0.1
    contact_time_constant_s: float = 0.002
    contact_damping_ratio: float = 1.0
    friction: bool = False
    normal_feedback: bool = False
    timestep_s: float = 2.5e-4
    pen_spring_N_m: float | None = None
    pen_travel_m: float = 0.01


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


def _mujoco() -> Any:
    try:
        import mujoco
    except ImportError:
        raise MissingDependencyError("mujoco", "sim", "the MuJoCo replay") from None
    return mujoco


def _set_fr3_inertials(spec: Any) -> None:
    """Give the MuJoCo links the FR3's masses and inertias (those pandapen models it with)."""
    from pandapen.robot.fr3 import fr3_reference_model

    fr3 = fr3_reference_model()
    for joint in range(1, 8):
        inertia = fr3.inertias[joint]  # in the joint's frame: the link's, as in the URDF
        body = spec.body(f"panda_link{joint}")
        tensor = np.asarray(inertia.inertia)
        body.mass = float(inertia.mass)
        body.ipos = np.asarray(inertia.lever, dtype=np.float64)
        body.fullinertia = [
            tensor[0, 0],
            tensor[1, 1],
            tensor[2, 2],
            tensor[0, 1],
            tensor[0, 2],
            tensor[1, 2],
        ]
        body.explicitinertial = True


def build_mujoco_model(
    model: PenModel,
    board: Board,
    floor_z_m: float = 0.0,
    settings: SimulationSettings | None = None,
) -> Any:
    """The MuJoCo model of the arm with its pen, the board and the floor.

    Args:
        model: The Pinocchio model whose pen length and mass are used (``urdf``), and its
            robot's link inertias (the FR3's for ``robot="fr3"``).
        board: The board, as a fixed box behind its surface.
        floor_z_m: Height of the floor plane [m].
        settings: Gains and contact parameters.

    Returns:
        The compiled ``mujoco.MjModel``; its site ``pen_tip`` is the pen's tip, its geoms
        ``pen`` and ``board`` the two that touch.
    """
    mujoco = _mujoco()
    from pandapen_urdf import mesh_package_dir, urdf_path

    settings = SimulationSettings() if settings is None else settings
    root = ElementTree.parse(urdf_path()).getroot()
    for link in root.findall("link"):
        for visual in link.findall("visual"):
            link.remove(visual)
        for mesh in link.iter("mesh"):
            relative = mesh.get("filename", "").replace("package://", "")
            mesh.set("filename", str(mesh_package_dir() / relative))
    for element in list(root):
        if element.get("name") in ("pen_tip", "pen_joint"):
            root.remove(element)
    extension = ElementTree.SubElement(root, "mujoco")
    ElementTree.SubElement(
        extension,
        "compiler",
        {"discardvisual": "false", "strippath": "false", "fusestatic": "false"},
    )
    spec = mujoco.MjSpec.from_string(ElementTree.tostring(root, encoding="unicode"))
    spec.option.timestep = settings.timestep_s
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    for joint in spec.joints:
        # The URDF's effort limits would clamp the feedback's damping along with the rest
        # of the actuator's force, not the feed-forward: the plan keeps its torques within
        # them (pandapen checks that), the feedback corrections are small.
        joint.actfrclimited = mujoco.mjtLimited.mjLIMITED_FALSE
    if model.robot == "fr3":
        _set_fr3_inertials(spec)
    for geom in spec.geoms:  # the links' shapes: seen, not touching (pandapen checks those)
        geom.contype, geom.conaffinity = 0, 0
    flange = spec.body("panda_link8")
    length = model.pen_length_m
    half = 0.5 * (length - PEN_RADIUS_M)
    contact = {
        "condim": 3 if settings.friction else 1,
        "friction": [0.1, 0.005, 0.0001] if settings.friction else [0.0, 0.0, 0.0],
        "solref": [settings.contact_time_constant_s, settings.contact_damping_ratio],
    }
    pen = flange.add_body(name="pen")
    if settings.pen_spring_N_m is not None:
        # A spring-loaded holder: the pen slides back along its axis, against the spring.
        pen.add_joint(
            name="pen_slide", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0.0, 0.0, 1.0],
            stiffness=settings.pen_spring_N_m, damping=0.05 * settings.pen_spring_N_m**0.5,
            range=[-settings.pen_travel_m, 0.0], limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        )  # fmt: skip
    if model.pen_mass_kg > 0.0 or settings.pen_spring_N_m is not None:
        mass = max(model.pen_mass_kg, 0.01)
        pen.mass = mass
        pen.ipos = [0.0, 0.0, 0.5 * length]
        pen.inertia = [mass * length**2 / 12.0, mass * length**2 / 12.0, 1e-9]
        pen.explicitinertial = True
    pen.add_geom(
        name="pen",
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        size=[PEN_RADIUS_M, half, 0.0],
        pos=[0.0, 0.0, half],
        density=0.0,
        contype=1,
        conaffinity=1,
        **contact,
    )
    pen.add_site(name="pen_tip", pos=[0.0, 0.0, length])
    # Where the arm's joints put the tip (the holder's, a compliant pen's slide left out):
    # what a robot measures, and what the force law steers.
    flange.add_site(name="pen_held_tip", pos=[0.0, 0.0, length])
    width, height = board.size_m
    rotation = board.rotation_in_world
    quaternion = np.zeros(4)
    mujoco.mju_mat2Quat(quaternion, rotation.flatten())
    spec.worldbody.add_geom(
        name="board",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.5 * width, 0.5 * height, 0.5 * BOARD_THICKNESS_M],
        pos=board.origin_in_world - 0.5 * BOARD_THICKNESS_M * board.normal_in_world,
        quat=quaternion,
        contype=1,
        conaffinity=1,
        **contact,
    )
    spec.worldbody.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[2.0, 2.0, 0.1],
        pos=[0.0, 0.0, floor_z_m],
        contype=0,
        conaffinity=0,
    )
    for name, kp in zip(JOINT_NAMES, settings.kp_Nm_rad, strict=True):
        actuator = spec.add_actuator(name=name, target=f"panda_joint{name[1:]}")
        actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
        actuator.gainprm[0] = kp
        actuator.biasprm[:3] = [0.0, -kp, -settings.kv_ratio * kp]
        actuator.biastype = mujoco.mjtBias.mjBIAS_AFFINE
    return spec.compile()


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

    mujoco = _mujoco()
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
