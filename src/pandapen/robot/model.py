"""The Panda-with-pen model: its Pinocchio models, the pen frame, the joints left free."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pandapen._validation import FloatArray, finite_vector
from pandapen.errors import InvalidParameterError

__all__ = [
    "DEFAULT_PEN_LENGTH_M",
    "GEOMETRIES",
    "JOINT_NAMES",
    "MAX_PEN_LENGTH_M",
    "MAX_PEN_MASS_KG",
    "PEN_FRAME",
    "SEED_START",
    "PenModel",
]

JOINT_NAMES: tuple[str, ...] = ("q1", "q2", "q3", "q4", "q5", "q6", "q7")
"""Names pandapen uses for the Panda's joints ``panda_joint1`` ... ``panda_joint7``."""

URDF_JOINT_NAMES: tuple[str, ...] = tuple(f"panda_joint{i}" for i in range(1, 8))

SEED_START: tuple[float, ...] = (0.0, 0.0, 0.0, -math.pi / 2, 0.0, math.pi, 0.0)
"""The seed's q(0) = [0, 0, 0, pi/2, 0, pi, 0] written in the URDF's joint convention [rad]."""

GEOMETRIES: tuple[str, ...] = ("urdf", "seed-dh")
"""The arm geometries: the real arm's URDF, or the seed's rounded D-H table."""

PEN_FRAME = "pen_tip"
FLANGE_FRAME = "panda_link8"
DEFAULT_PEN_LENGTH_M = 0.1


MAX_PEN_LENGTH_M = 1.0
"""Longest pen accepted [m]: beyond it the arm's reach and the kinematics are meaningless."""
MAX_PEN_MASS_KG = 3.0
"""Heaviest pen accepted [kg]: the Panda's payload."""


@dataclass(frozen=True, eq=False)
class PenModel:
    """The Panda with a pen on its flange, as two Pinocchio models.

    ``full`` has all seven joints (it gives the torque that a locked joint must hold);
    ``reduced`` has the locked joints removed (its pen-tip Jacobian is square when one
    joint is locked). Configurations passed to and returned by pandapen are always full
    seven-vectors ``q1 ... q7`` [rad], the locked entries at their locked values.

    Attributes:
        geometry: ``"urdf"`` (the real arm) or ``"seed-dh"`` (the seed's D-H table, whose
            joint angles follow the seed's convention).
        start: The seed's start pose q(0) in this geometry's convention [rad].
        has_inertia: Whether the links carry masses (the seed's D-H table gives none).
        full: Pinocchio model with the seven arm joints.
        reduced: Pinocchio model without the locked joints.
        pen_length_m: Pen length beyond the flange [m].
        pen_mass_kg: Pen mass [kg], a uniform rod from the flange to the tip.
        locked_joints: ``(name, value [rad])`` pairs of the locked joints.
        free_joint_names: Names of the free joints, in the reduced model's order (the
            arm's seven, ``q1`` ... ``q7``, are ``joint_names``).
        free_indices: Index in the full seven-vector of each free joint.
        pen_frame_id: Id of the ``pen_tip`` frame in ``reduced``.
        full_pen_frame_id: Id of the ``pen_tip`` frame in ``full``.
        robot: ``"panda"`` or ``"fr3"``: whose published limits the model carries.
    """

    geometry: str
    start: tuple[float, ...]
    has_inertia: bool
    full: Any
    reduced: Any
    pen_length_m: float
    pen_mass_kg: float
    locked_joints: tuple[tuple[str, float], ...]
    free_joint_names: tuple[str, ...]
    free_indices: tuple[int, ...]
    pen_frame_id: int
    full_pen_frame_id: int
    robot: str = "panda"

    def __repr__(self) -> str:
        locks = ", ".join(f"{name} = {value:+.3f} rad" for name, value in self.locked_joints)
        return (
            f"PenModel({self.robot}, {self.geometry} geometry, pen {self.pen_length_m:g} m / "
            f"{self.pen_mass_kg:g} kg, locked: {locks or 'none'})"
        )

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The arm's seven joints, ``q1`` ... ``q7``: the columns of a trace's arrays."""
        return JOINT_NAMES

    def check_trace(self, trace: Any) -> None:
        """Raise unless ``trace`` was made with this model's free and locked joints.

        Raises:
            InvalidParameterError: If its joints move where this model locks them, or
                the other way round (a trace of another model).
        """
        q = np.asarray(getattr(trace, "q_rad", None), dtype=np.float64)
        free = tuple(getattr(trace, "free_indices", ()))
        expected = f"a trace of this model (free joints {', '.join(self.free_joint_names)})"
        if q.ndim != 2 or q.shape[1] != len(JOINT_NAMES) or free != self.free_indices:
            moving = ", ".join(JOINT_NAMES[i] for i in free if 0 <= i < len(JOINT_NAMES))
            raise InvalidParameterError("trace", f"free joints {moving or 'none'}", expected)
        for name, value in self.locked_joints:
            column = q[:, JOINT_NAMES.index(name)]
            if not np.all(np.abs(column - value) <= 1e-12):
                raise InvalidParameterError(
                    "trace", f"{name} away from its lock at {value:+.4f} rad", expected
                )

    @property
    def lower_limits_rad(self) -> FloatArray:
        """Lower position limits of the seven joints [rad]."""
        return np.array(self.full.lowerPositionLimit, dtype=np.float64)

    @property
    def upper_limits_rad(self) -> FloatArray:
        """Upper position limits of the seven joints [rad]."""
        return np.array(self.full.upperPositionLimit, dtype=np.float64)

    @property
    def velocity_limits_rad_s(self) -> FloatArray:
        """Velocity limits of the seven joints [rad/s]."""
        return np.array(self.full.velocityLimit, dtype=np.float64)

    @property
    def effort_limits_Nm(self) -> FloatArray:
        """Effort limits of the seven joints [Nm]."""
        return np.array(self.full.effortLimit, dtype=np.float64)

    def seed_start(self) -> FloatArray:
        """The seed's start pose as a full configuration, locked joints at their values [rad]."""
        q = np.array(self.start, dtype=np.float64)
        for name, value in self.locked_joints:
            q[JOINT_NAMES.index(name)] = value
        return q

    def check_configuration(self, q: Sequence[float] | FloatArray, name: str = "q") -> FloatArray:
        """Validate a full configuration and return it as an array.

        Raises:
            InvalidParameterError: If ``q`` is not seven finite numbers or a locked joint is
                not at its locked value.
        """
        array = finite_vector(name, q, len(JOINT_NAMES))
        for joint, value in self.locked_joints:
            index = JOINT_NAMES.index(joint)
            if abs(array[index] - value) > 1e-12:
                raise InvalidParameterError(
                    f"{name}[{joint}]", float(array[index]), f"{value} (the joint is locked)"
                )
        return array

    def free(self, q: FloatArray) -> FloatArray:
        """Return the free-joint part of full configurations ``(..., 7)`` [rad]."""
        return q[..., list(self.free_indices)]

    def pen_tip_pose(self, q: Sequence[float] | FloatArray) -> tuple[FloatArray, FloatArray]:
        """Forward kinematics of the pen tip.

        Args:
            q: Full configuration [rad].

        Returns:
            The pen tip's position in the world [m] and its rotation matrix (columns: the
            tip frame's axes in world coordinates).
        """
        import pinocchio as pin

        array = self.check_configuration(q)
        data = self.full.createData()
        pin.framesForwardKinematics(self.full, data, array)
        placement = data.oMf[self.full_pen_frame_id]
        return placement.translation.copy(), placement.rotation.copy()

    def pen_tip_positions(self, q_rad: FloatArray) -> FloatArray:
        """The pen tip's position at each row of full configurations, locks not checked.

        For motions off the task (a move to the drawing's start turns a locked joint too).

        Args:
            q_rad: Full configurations, (K, 7) [rad].

        Returns:
            (K, 3) [m].
        """
        import pinocchio as pin

        data = self.full.createData()
        frame = self.full_pen_frame_id
        tips = np.empty((len(q_rad), 3))
        for k, q in enumerate(np.asarray(q_rad, dtype=np.float64)):
            pin.forwardKinematics(self.full, data, q)
            tips[k] = pin.updateFramePlacement(self.full, data, frame).translation
        return tips

    def pen_tip_jacobian(self, q: Sequence[float] | FloatArray) -> FloatArray:
        """The pen tip's frame Jacobian over the free joints, in world axes at the tip.

        Pinocchio's ``LOCAL_WORLD_ALIGNED`` Jacobian: rows (vx, vy, vz, wx, wy, wz) are the
        pen tip's linear velocity [m/s] and angular velocity [rad/s] in world axes, per
        unit rate of each free joint. (``WORLD`` would give the velocity of the point at
        the world origin, not the tip's.)

        Args:
            q: Full configuration [rad].

        Returns:
            The Jacobian, shape (6, number of free joints); 6x6 with one joint locked.
        """
        import pinocchio as pin

        array = self.check_configuration(q)
        data = self.reduced.createData()
        return np.array(
            pin.computeFrameJacobian(
                self.reduced, data, self.free(array), self.pen_frame_id, pin.LOCAL_WORLD_ALIGNED
            )
        )
