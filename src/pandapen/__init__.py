"""pandapen: kinematics and statics of a Franka Emika Panda drawing with a pen.

Plan a drawing (an SVG file, Hershey text, polylines) on a board placed anywhere::

    board = pandapen.Board((0.5, 0.1, 0.45), normal_in_world=(-1, 0, 1), up_in_world=(1, 0, 1))
    plan = pandapen.plan_drawing(pandapen.text_drawing("pandapen", height_m=0.04), board)
    plan.trace, plan.torques, plan.feasibility

or load the Panda-with-pen model, trace the seed's circle on a vertical board by
resolved-rate control, and compute the quasi-static joint torques while the board pushes
on the pen::

    import pandapen

    model = pandapen.load_model()                      # joint 3 locked at 0, 0.1 m pen
    trace = pandapen.trace_circle(model, pandapen.CircleSpec(radius_m=0.1, period_s=5.0))
    torques = pandapen.torque_profile(model, trace, pandapen.Wrench([-5.0, 0.0, 0.0]))

Importing pandapen does not import Pinocchio or matplotlib; they load on first use.
"""

from pandapen.animation import animate_trace, require_viewer
from pandapen.board import Board, BoardFit, board_from_points
from pandapen.collisions import Clearance, CollisionReport, check_collisions
from pandapen.compare import GeometryComparison, compare_geometries
from pandapen.drawing import Drawing, drawing_from_polylines, fit_drawing
from pandapen.drawing_path import TIME_LAWS, SegmentLaw, StrokeTiming, drawing_path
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
from pandapen.export import (
    drawing_table,
    prepare_output_dir,
    torque_table,
    trace_table,
    write_csv,
)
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
from pandapen.outputs import OutputSet
from pandapen.path import TIMINGS, CirclePath, CircleSpec, PenPath, circle_path, time_law
from pandapen.plan import Plan, plan_circle, plan_drawing
from pandapen.plots import (
    plot_comparison,
    plot_drawing,
    plot_feasibility,
    plot_snapshot,
    plot_torques,
    plot_trace,
)
from pandapen.redundant import trace_circle_redundant, trace_path_redundant
from pandapen.seed_dh import PANDA_OFFSET_M, SEED_DH_OFFSET_M, URDF_TO_SEED_SIGNS
from pandapen.sources import (
    circle_drawing,
    font_names,
    order_strokes,
    svg_drawing,
    text_drawing,
)
from pandapen.start import given_start, pen_pose_target, solve_start
from pandapen.start_search import StartChoice, find_path_start, find_start
from pandapen.statics import TorqueProfile, Wrench, quasi_static_torques, torque_profile
from pandapen.tracking import Trace, trace_circle, trace_path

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
    "TIME_LAWS",
    "TIMINGS",
    "URDF_TO_SEED_SIGNS",
    "Board",
    "BoardFit",
    "CirclePath",
    "CircleSpec",
    "Clearance",
    "CollisionReport",
    "Conditioning",
    "Drawing",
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
    "OutputSet",
    "PandapenError",
    "PenModel",
    "PenPath",
    "Plan",
    "PublishedLimits",
    "SegmentLaw",
    "SingularityError",
    "StartChoice",
    "StrokeTiming",
    "TorqueProfile",
    "Trace",
    "TrackingError",
    "Wrench",
    "__version__",
    "animate_trace",
    "board_from_points",
    "check_collisions",
    "check_effort_limits",
    "check_feasibility",
    "check_motion_limits",
    "circle_drawing",
    "circle_path",
    "compare_geometries",
    "condition_band",
    "drawing_from_polylines",
    "drawing_path",
    "drawing_table",
    "dynamic_torques",
    "find_path_start",
    "find_start",
    "fit_drawing",
    "font_names",
    "given_start",
    "joint_motion",
    "load_model",
    "motion_limit_violations",
    "order_strokes",
    "pen_pose_target",
    "plan_circle",
    "plan_drawing",
    "plot_comparison",
    "plot_drawing",
    "plot_feasibility",
    "plot_snapshot",
    "plot_torques",
    "plot_trace",
    "prepare_output_dir",
    "published_limits",
    "quasi_static_torques",
    "require_viewer",
    "solve_start",
    "svg_drawing",
    "text_drawing",
    "time_law",
    "torque_profile",
    "torque_table",
    "trace_circle",
    "trace_circle_redundant",
    "trace_path",
    "trace_path_redundant",
    "trace_table",
    "trajectory_rates",
    "write_csv",
]
