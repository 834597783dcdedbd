"""A traced path: the joint trajectory and how well the pen followed its path."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError
from pandapen.path.circle_spec import Circle
from pandapen.path.pen_path import PenPath
from pandapen.tracking.checks import jacobian_singular_values

__all__ = ["Trace"]


@dataclass(frozen=True)
class Trace:
    """A traced path: the joint trajectory and how well the pen followed the path.

    Arrays have one row per sample, N + 1 in all, from t = 0 to t = T.

    Attributes:
        path: The desired path.
        closed_loop: Whether pose feedback was used (False: the seed's pure integration).
        joint_names: ``q1`` ... ``q7``, the columns of ``q_rad`` and ``qd_rad_s``.
        free_indices: Columns of the joints that moved (the others are locked).
        q_rad: Full arm configuration at each sample, shape (N + 1, 7) [rad].
        qd_rad_s: Joint velocity commanded at each sample, shape (N + 1, 7) [rad/s].
        pen_tip_in_world: Pen-tip position reached, shape (N + 1, 3) [m].
        position_error_m: Distance from the desired position, shape (N + 1,) [m].
        orientation_error_rad: Angle from the start orientation, shape (N + 1,) [rad].
        jacobian: The 6x6 pen-tip Jacobian at each sample, world axes at the tip
            (``LOCAL_WORLD_ALIGNED``; rows vx, vy, vz, wx, wy, wz), (N + 1, 6, 6), or
            6 x 7 for seven joints.
        task_jacobian: The pen's task rows of it when the path leaves the roll free:
            the tip's velocity and its tilt, the angular rows times
            ``redundant.TILT_LENGTH_M`` so that every row is in m/s per rad/s,
            (N + 1, 5, 7); None otherwise. Its condition number is scale-free.
    """

    path: PenPath
    closed_loop: bool
    joint_names: tuple[str, ...]
    free_indices: tuple[int, ...]
    q_rad: FloatArray
    qd_rad_s: FloatArray
    pen_tip_in_world: FloatArray
    position_error_m: FloatArray
    orientation_error_rad: FloatArray
    jacobian: FloatArray
    task_jacobian: FloatArray | None = None

    @cached_property
    def singular_values(self) -> FloatArray:
        """Singular values of the Jacobian at each sample, largest first, (N + 1, 6)."""
        return jacobian_singular_values(self.jacobian)

    @property
    def circle(self) -> Circle:
        """The circle the path draws, for a trace of the seed's circle (``trace_circle``).

        Raises:
            InvalidParameterError: If the path is not a circle (a drawing's).
        """
        if self.path.circle is None:
            raise InvalidParameterError("trace", repr(self.path), "a trace of a circle")
        return self.path.circle

    @property
    def t_s(self) -> FloatArray:
        """Sample times [s]."""
        return self.path.t_s

    @property
    def condition_number(self) -> FloatArray:
        """Condition number of the pen-tip Jacobian at each sample."""
        return self.singular_values[:, 0] / self.singular_values[:, -1]

    @cached_property
    def task_singular_values(self) -> FloatArray:
        """Singular values of the task Jacobian (or of the Jacobian), largest first."""
        if self.task_jacobian is None:
            return self.singular_values
        return jacobian_singular_values(self.task_jacobian)

    @property
    def task_condition_number(self) -> FloatArray:
        """Condition number of the task Jacobian at each sample (of the Jacobian without)."""
        sigma = self.task_singular_values
        return np.asarray(sigma[:, 0] / sigma[:, -1], dtype=np.float64)

    @property
    def max_position_error_m(self) -> float:
        """Largest pen-tip position error along the path [m]."""
        return float(self.position_error_m.max())

    @property
    def max_orientation_error_rad(self) -> float:
        """Largest pen orientation error along the path [rad]."""
        return float(self.orientation_error_rad.max())

    @property
    def final_position_error_m(self) -> float:
        """Position error at t = T: the drift of an open-loop trace [m]."""
        return float(self.position_error_m[-1])

    @property
    def qdd_rad_s2(self) -> FloatArray:
        """Joint accelerations by central differences of the samples [rad/s^2]."""
        if len(self.t_s) < 3:
            return np.zeros_like(self.q_rad)
        dt = self.path.dt_s
        velocity = np.gradient(self.q_rad, dt, axis=0, edge_order=2)
        return np.asarray(np.gradient(velocity, dt, axis=0, edge_order=2), dtype=np.float64)

    def __repr__(self) -> str:
        loop = "closed loop" if self.closed_loop else "open loop"
        return (
            f"Trace({self.path!r}, {loop}, {len(self.free_indices)} joints moving, "
            f"max error {self.max_position_error_m:.2g} m)"
        )
