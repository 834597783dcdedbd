"""The seed's own D-H model of the Panda, built as a Pinocchio model.

Standard D-H: A_i = Rot z(theta_i) Trans z(d_i) Trans x(a_i) Rot x(alpha_i), theta_i = q_i.
Joint i turns about z_{i-1}; in Pinocchio each joint is a revolute-z joint placed at the
constant part Trans z(d) Trans x(a) Rot x(alpha) of the previous link's A, and the pen tip
is the constant part of A_7. The table rounds the Panda's 0.0825 m elbow offset (a3 = -a4)
to 0.088 m; a6 = 0.088 m is the Panda's own.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = [
    "PANDA_OFFSET_M",
    "SEED_DH_ALPHA_RAD",
    "SEED_DH_JOINT_NAMES",
    "SEED_DH_OFFSET_M",
    "SEED_DH_START",
    "URDF_TO_SEED_SIGNS",
    "build_seed_dh_model",
    "seed_dh_a",
    "seed_dh_d",
]

SEED_DH_ALPHA_RAD = (
    math.pi / 2,
    -math.pi / 2,
    -math.pi / 2,
    math.pi / 2,
    math.pi / 2,
    -math.pi / 2,
    0.0,
)
_D1, _D3, _D5, _FLANGE = 0.333, 0.316, 0.384, 0.107

SEED_DH_OFFSET_M = 0.088
"""The table's a3 = -a4 [m]: the elbow offset, the Panda's 0.0825 m rounded up."""

PANDA_OFFSET_M = 0.0825
"""The Panda's elbow offset [m]: joint 4's axis from joints 3 and 5 (URDF, Franka's D-H)."""

_WRIST_OFFSET_M = 0.088
"""a6 [m]: joint 7's axis from joint 6's, 0.088 m on the real arm too."""


def seed_dh_a(offset_m: float = SEED_DH_OFFSET_M) -> tuple[float, ...]:
    """The table's a column [m]: a = [0, 0, a3, -a3, 0, a6, 0], a6 = 0.088 m.

    The seed writes a6 = a3; on the Panda a6 is 0.088 m and a3 is 0.0825 m, so only a3
    and a4 carry the rounding.
    """
    return (0.0, 0.0, offset_m, -offset_m, 0.0, _WRIST_OFFSET_M, 0.0)


def seed_dh_d(pen_length_m: float = 0.1) -> tuple[float, ...]:
    """The table's d column [m]: d7 = -(0.107 + pen length), the tip below frame 7's origin."""
    return (_D1, 0.0, _D3, 0.0, _D5, 0.0, -(_FLANGE + pen_length_m))


SEED_DH_START = (0.0, 0.0, 0.0, math.pi / 2, 0.0, math.pi, 0.0)
"""The seed's q(0) in its own D-H convention [rad]."""

SEED_DH_JOINT_NAMES = tuple(f"dh_joint{i}" for i in range(1, 8))
"""Pinocchio joint names of the D-H model, for q1 ... q7."""

URDF_TO_SEED_SIGNS = (1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0)
"""q_seed = sign * q_urdf: joints 2, 4 and 7 turn the other way in the seed's table."""


def _constant(pin: Any, i: int, a: tuple[float, ...], d: tuple[float, ...]) -> Any:
    """Trans z(d_i) Trans x(a_i) Rot x(alpha_i) as a Pinocchio SE3."""
    c, s = math.cos(SEED_DH_ALPHA_RAD[i]), math.sin(SEED_DH_ALPHA_RAD[i])
    rotation = np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
    return pin.SE3(rotation, np.array([a[i], 0.0, d[i]]))


def build_seed_dh_model(
    pin: Any, urdf_model: Any, pen_length_m: float, offset_m: float = SEED_DH_OFFSET_M
) -> Any:
    """Build the seven-joint D-H model, with the URDF's limits mapped to its convention.

    Args:
        pin: The pinocchio module.
        urdf_model: The URDF model whose joint limits are carried over.
        pen_length_m: Pen length [m]; d7 = 0.107 m + pen length.
        offset_m: The table's a3 [m]: the seed's rounded 0.088 by default; 0.0825 gives
            the Panda's true geometry.

    Returns:
        A Pinocchio model with joints ``dh_joint1 ... dh_joint7``, massless links and a
        ``pen_tip`` frame.
    """
    a, d = seed_dh_a(offset_m), seed_dh_d(pen_length_m)
    model = pin.Model()
    model.name = "panda_seed_dh"
    parent, frame = 0, 0
    for i in range(7):
        placement = pin.SE3.Identity() if i == 0 else _constant(pin, i - 1, a, d)
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, SEED_DH_JOINT_NAMES[i])
        frame = model.addJointFrame(parent, frame)
        model.appendBodyToJoint(parent, pin.Inertia.Zero(), pin.SE3.Identity())
    tip = pin.Frame("pen_tip", parent, frame, _constant(pin, 6, a, d), pin.FrameType.OP_FRAME)
    model.addFrame(tip)
    signs = np.array(URDF_TO_SEED_SIGNS)
    lower = signs * np.array(urdf_model.lowerPositionLimit)
    upper = signs * np.array(urdf_model.upperPositionLimit)
    model.lowerPositionLimit = np.minimum(lower, upper)
    model.upperPositionLimit = np.maximum(lower, upper)
    # Velocity and effort limits are sign-symmetric: copy them (Pinocchio 4 also keeps
    # lower/upper pairs, which it checks for consistency).
    for name in (
        "velocityLimit",
        "effortLimit",
        "lowerVelocityLimit",
        "upperVelocityLimit",
        "lowerEffortLimit",
        "upperEffortLimit",
    ):
        if hasattr(model, name):
            setattr(model, name, np.array(getattr(urdf_model, name)))
    return model
