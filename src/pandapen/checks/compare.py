"""The seed's D-H model against the real arm's URDF: the same circle on both.

The seed's table is the Panda's geometry but for one number: it rounds the elbow offset
a3 = -a4 from 0.0825 m to 0.088 m (a6 = 0.088 m is right). ``compare_geometries``
traces the same circle on both models and measures what that rounding changes: the
start point, the joint trajectory, the Jacobian, and where the pen goes for the same
joint angles. A third model, the table with a3 = 0.0825 m, checks that the rounding is
the whole difference.

Joint angles are compared in the seed's convention, q_seed = URDF_TO_SEED_SIGNS * q_urdf.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray, of_type
from pandapen.path.circle_spec import CircleSpec
from pandapen.robot.loading import load_model
from pandapen.robot.model import DEFAULT_PEN_LENGTH_M, PenModel
from pandapen.robot.seed_dh import PANDA_OFFSET_M, URDF_TO_SEED_SIGNS
from pandapen.tracking.trace import Trace
from pandapen.tracking.track import trace_circle

__all__ = ["GeometryComparison", "compare_geometries"]


@dataclass(frozen=True)
class GeometryComparison:
    """The same circle traced on the URDF model and on the seed's D-H model.

    Attributes:
        spec: The circle drawn on both.
        urdf: The trace on the real arm's geometry (URDF joint convention).
        seed_dh: The trace on the seed's table (seed joint convention).
        urdf_q_in_seed_convention: ``urdf.q_rad`` mapped to the seed's signs, (N + 1, 7).
        jacobian_start_urdf: The URDF model's 6x6 Jacobian at its start, columns in the
            seed's convention (world axes at the tip; rows vx vy vz wx wy wz).
        jacobian_start_seed_dh: The seed model's 6x6 Jacobian at its start.
        rounding_offset_m: Where the seed's table puts the pen minus where the arm puts
            it, for the URDF trace's joint angles, (N + 1, 3) [m].
        exact_table_offset_m: The same for the table with a3 = 0.0825 m, (N + 1, 3) [m]:
            zero to rounding error if the 0.088 m rounding is the only difference.
    """

    spec: CircleSpec
    urdf: Trace
    seed_dh: Trace
    urdf_q_in_seed_convention: FloatArray
    jacobian_start_urdf: FloatArray
    jacobian_start_seed_dh: FloatArray
    rounding_offset_m: FloatArray
    exact_table_offset_m: FloatArray

    @property
    def start_offset_m(self) -> FloatArray:
        """Seed start point S minus the arm's, (3,) [m]."""
        return self.seed_dh.circle.start_in_world - self.urdf.circle.start_in_world

    @property
    def joint_difference_rad(self) -> FloatArray:
        """Seed trajectory minus the arm's, per sample and joint, seed convention [rad]."""
        return self.seed_dh.q_rad - self.urdf_q_in_seed_convention

    @property
    def max_joint_difference_rad(self) -> FloatArray:
        """Largest |joint difference| over the circle, per joint, (7,) [rad]."""
        return np.asarray(np.abs(self.joint_difference_rad).max(axis=0), dtype=np.float64)

    @property
    def jacobian_start_difference(self) -> FloatArray:
        """Seed start Jacobian minus the arm's, (6, 6) [m/rad; rad/rad]."""
        return self.jacobian_start_seed_dh - self.jacobian_start_urdf

    @property
    def rounding_distance_m(self) -> FloatArray:
        """Distance the rounding moves the pen at each sample, (N + 1,) [m]."""
        return np.asarray(np.linalg.norm(self.rounding_offset_m, axis=1), dtype=np.float64)

    @property
    def max_rounding_sample(self) -> int:
        """Sample index where the rounding moves the pen most."""
        return int(np.argmax(self.rounding_distance_m))

    @property
    def max_exact_table_distance_m(self) -> float:
        """Largest pen distance between the exact table and the URDF [m]."""
        return float(np.linalg.norm(self.exact_table_offset_m, axis=1).max())


def compare_geometries(
    spec: CircleSpec | None = None,
    *,
    pen_length_m: float = DEFAULT_PEN_LENGTH_M,
    closed_loop: bool = True,
) -> GeometryComparison:
    """Trace the same circle on the URDF and on the seed's D-H model, and compare them.

    Each model starts from the seed's q(0) in its own convention and draws the circle
    through its own start point S.

    Args:
        spec: Circle radius, period and steps; defaults to ``CircleSpec()``.
        pen_length_m: Pen length beyond the flange [m], the same on both models.
        closed_loop: Use pose feedback (True) or the seed's pure integration (False).

    Returns:
        The comparison.

    Raises:
        InvalidParameterError: If a parameter is out of range.
        TrackingError: If either model cannot follow the circle.
    """
    spec = CircleSpec() if spec is None else of_type("spec", spec, CircleSpec)
    urdf = load_model(pen_length_m=pen_length_m)
    seed = load_model(pen_length_m=pen_length_m, geometry="seed-dh")
    exact = load_model(pen_length_m=pen_length_m, geometry="seed-dh", dh_offset_m=PANDA_OFFSET_M)
    urdf_trace = trace_circle(urdf, spec, closed_loop=closed_loop)
    seed_trace = trace_circle(seed, spec, closed_loop=closed_loop)

    signs = np.array(URDF_TO_SEED_SIGNS)
    q_mapped = urdf_trace.q_rad * signs
    free = list(urdf.free_indices)
    return GeometryComparison(
        spec=spec,
        urdf=urdf_trace,
        seed_dh=seed_trace,
        urdf_q_in_seed_convention=q_mapped,
        jacobian_start_urdf=urdf_trace.jacobian[0] * signs[free],
        jacobian_start_seed_dh=seed_trace.jacobian[0],
        rounding_offset_m=_tips(seed, q_mapped) - urdf_trace.pen_tip_in_world,
        exact_table_offset_m=_tips(exact, q_mapped) - urdf_trace.pen_tip_in_world,
    )


def _tips(model: PenModel, q_rad: FloatArray) -> FloatArray:
    """Pen-tip positions of ``model`` at each row of ``q_rad`` [m]."""
    return np.array([model.pen_tip_pose(q)[0] for q in q_rad])
