"""The MuJoCo scene a drawing is replayed in: the arm with its pen, the board, the floor.

The MuJoCo model is built from pandapen's own URDF (the hand removed; the visual DAE
meshes dropped, the STL collision meshes kept as the links' shapes), with the pen as a
capsule on the flange carrying its mass (a uniform rod, as in the Pinocchio model), the
board as a fixed box whose surface is the drawing's board, and the floor; position
actuators hold each joint.

The deliberate choices that decide the measured force (``SimulationSettings``): the
pen-board contact is frictionless (``condim`` 1: the plan has no friction model) and stiff
(``solref`` 2 ms, critically damped: a softer contact lets the pen sink in, and the joint
feedback then takes up part of the push); only the pen and the board touch (the links'
collisions are pandapen's own checks); the feedback gains are those of MuJoCo Menagerie's
Panda, the damping a tenth of the stiffness.
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from dataclasses import dataclass
from typing import Any

import numpy as np

from pandapen.drawing.board import Board
from pandapen.errors import MissingDependencyError
from pandapen.robot.model import JOINT_NAMES, PenModel

__all__ = ["SimulationSettings", "build_mujoco_model", "mujoco_package"]

PEN_RADIUS_M = 0.005
"""The pen's capsule radius [m]."""
BOARD_THICKNESS_M = 0.02
"""The board box's thickness behind its surface [m]."""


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


def mujoco_package() -> Any:
    """MuJoCo's Python package, or a MissingDependencyError naming the extra."""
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
    mujoco = mujoco_package()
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
