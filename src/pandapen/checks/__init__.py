"""What a real arm would object to along a trace: every limit, the torques, collisions.

``motion`` is the trace as executed from rest to rest; ``limits`` checks positions,
velocities and efforts; ``statics`` gives tau = g - J^T F and ``dynamics`` the inertial
part it leaves out; ``collisions`` the floor, the arm itself and the board;
``feasibility`` all of it as one report (``pandapen check``); ``compare`` the seed's D-H
geometry against the URDF. Uses ``robot``, ``drawing``, ``path`` and ``tracking``.
"""

from pandapen.checks.collisions import (
    DEFAULT_FLOOR_Z_M,
    Clearance,
    CollisionReport,
    check_collisions,
)
from pandapen.checks.compare import GeometryComparison, compare_geometries
from pandapen.checks.dynamics import dynamic_torques, trajectory_rates
from pandapen.checks.feasibility import FeasibilityReport, JointUsage, check_feasibility
from pandapen.checks.limits import (
    LimitReport,
    LimitViolation,
    check_effort_limits,
    check_motion_limits,
)
from pandapen.checks.motion import JointMotion, joint_motion
from pandapen.checks.statics import TorqueProfile, Wrench, quasi_static_torques, torque_profile

__all__ = [
    "DEFAULT_FLOOR_Z_M",
    "Clearance",
    "CollisionReport",
    "FeasibilityReport",
    "GeometryComparison",
    "JointMotion",
    "JointUsage",
    "LimitReport",
    "LimitViolation",
    "TorqueProfile",
    "Wrench",
    "check_collisions",
    "check_effort_limits",
    "check_feasibility",
    "check_motion_limits",
    "compare_geometries",
    "dynamic_torques",
    "joint_motion",
    "quasi_static_torques",
    "torque_profile",
    "trajectory_rates",
]
