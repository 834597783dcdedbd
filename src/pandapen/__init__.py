"""pandapen: kinematics and statics of a Franka Emika Panda drawing with a pen.

Load the Panda-with-pen model, trace a circle on a vertical board by resolved-rate
control, and compute the quasi-static joint torques while the board pushes on the pen::

    import pandapen

    model = pandapen.load_model()                      # joint 3 locked at 0, 0.1 m pen
    trace = pandapen.trace_circle(model, pandapen.CircleSpec(radius_m=0.1, period_s=5.0))
    torques = pandapen.torque_profile(model, trace, pandapen.Wrench([-5.0, 0.0, 0.0]))

Importing pandapen does not import Pinocchio or matplotlib; they load on first use.
"""

from pandapen.animation import animate_trace, require_viewer
from pandapen.compare import GeometryComparison, compare_geometries
from pandapen.dynamics import dynamic_torques, trajectory_rates
from pandapen.errors import (
    InfeasibleError,
    InvalidParameterError,
    MissingDependencyError,
    OutputError,
    PandapenError,
    SingularityError,
    TrackingError,
)
from pandapen.export import prepare_output_dir, torque_table, trace_table, write_csv
from pandapen.feasibility import (
    DEFAULT_HALT_CONDITION,
    DEFAULT_SLOWDOWN_CONDITION,
    Conditioning,
    FeasibilityReport,
    JointUsage,
    check_feasibility,
    condition_band,
    motion_limit_violations,
)
from pandapen.limits import LimitReport, LimitViolation, check_effort_limits, check_motion_limits
from pandapen.model import GEOMETRIES, JOINT_NAMES, PEN_FRAME, SEED_START, PenModel, load_model
from pandapen.motion import JointMotion, PublishedLimits, joint_motion, published_limits
from pandapen.path import TIMINGS, CirclePath, CircleSpec, circle_path, time_law
from pandapen.plots import (
    plot_comparison,
    plot_feasibility,
    plot_snapshot,
    plot_torques,
    plot_trace,
)
from pandapen.redundant import trace_circle_redundant
from pandapen.seed_dh import PANDA_OFFSET_M, SEED_DH_OFFSET_M, URDF_TO_SEED_SIGNS
from pandapen.start import StartChoice, find_start, given_start, pen_pose_target, solve_start
from pandapen.statics import TorqueProfile, Wrench, quasi_static_torques, torque_profile
from pandapen.tracking import Trace, trace_circle

__version__ = "0.1.0"

__all__ = [
    "DEFAULT_HALT_CONDITION",
    "DEFAULT_SLOWDOWN_CONDITION",
    "GEOMETRIES",
    "JOINT_NAMES",
    "PANDA_OFFSET_M",
    "PEN_FRAME",
    "SEED_DH_OFFSET_M",
    "SEED_START",
    "TIMINGS",
    "URDF_TO_SEED_SIGNS",
    "CirclePath",
    "CircleSpec",
    "Conditioning",
    "FeasibilityReport",
    "GeometryComparison",
    "InfeasibleError",
    "InvalidParameterError",
    "JointMotion",
    "JointUsage",
    "LimitReport",
    "LimitViolation",
    "MissingDependencyError",
    "OutputError",
    "PandapenError",
    "PenModel",
    "PublishedLimits",
    "SingularityError",
    "StartChoice",
    "TorqueProfile",
    "Trace",
    "TrackingError",
    "Wrench",
    "__version__",
    "animate_trace",
    "check_effort_limits",
    "check_feasibility",
    "check_motion_limits",
    "circle_path",
    "compare_geometries",
    "condition_band",
    "dynamic_torques",
    "find_start",
    "given_start",
    "joint_motion",
    "load_model",
    "motion_limit_violations",
    "pen_pose_target",
    "plot_comparison",
    "plot_feasibility",
    "plot_snapshot",
    "plot_torques",
    "plot_trace",
    "prepare_output_dir",
    "published_limits",
    "quasi_static_torques",
    "require_viewer",
    "solve_start",
    "time_law",
    "torque_profile",
    "torque_table",
    "trace_circle",
    "trace_circle_redundant",
    "trace_table",
    "trajectory_rates",
    "write_csv",
]
