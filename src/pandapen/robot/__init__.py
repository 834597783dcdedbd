"""The arm and its numbers: the Panda (or FR3) with its pen as a Pinocchio model.

``load_model`` (``loading``) reads the URDF, locks joints and sets the pen; ``PenModel``
(``model``) is the result. The FR3's inertias (``fr3``), the seed's D-H table
(``seed_dh``), Franka's published limits (``limits``, from the tables in ``data/``) and
the FR3's position-dependent velocity envelope (``velocity_limits``) live here. The
lowest part: it uses only the package's ``errors`` and ``_validation``.
"""

from pandapen.robot.limits import ROBOTS, PublishedLimits, published_limits
from pandapen.robot.loading import load_model
from pandapen.robot.model import (
    DEFAULT_PEN_LENGTH_M,
    GEOMETRIES,
    JOINT_NAMES,
    PEN_FRAME,
    SEED_START,
    PenModel,
)
from pandapen.robot.seed_dh import URDF_TO_SEED_SIGNS
from pandapen.robot.velocity_limits import (
    VelocityEnvelope,
    joint_velocity_limits,
    robot_velocity_bounds,
    velocity_bounds,
    velocity_envelope,
    velocity_fraction,
)

__all__ = [
    "DEFAULT_PEN_LENGTH_M",
    "GEOMETRIES",
    "JOINT_NAMES",
    "PEN_FRAME",
    "ROBOTS",
    "SEED_START",
    "URDF_TO_SEED_SIGNS",
    "PenModel",
    "PublishedLimits",
    "VelocityEnvelope",
    "joint_velocity_limits",
    "load_model",
    "published_limits",
    "robot_velocity_bounds",
    "velocity_bounds",
    "velocity_envelope",
    "velocity_fraction",
]
