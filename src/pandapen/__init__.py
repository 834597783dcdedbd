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

The top level holds what a library user needs; the rest lives in its module:
``pandapen.export`` (CSV tables, ``write_csv``), ``pandapen.outputs`` (``OutputSet``, a
run's files written together), ``pandapen.start`` (``solve_start``, one pen pose's
inverse kinematics), ``pandapen.path`` (``time_law``, ``TIMINGS``), ``pandapen.sources``
(``order_strokes``, ``font_names``), ``pandapen.conditioning`` (``condition_band``),
``pandapen.dynamics`` (``trajectory_rates``), ``pandapen.seed_dh`` (the seed's D-H
table), ``pandapen.execution`` and ``pandapen.simulation`` (the robot and MuJoCo).
"""

from pandapen.animation import animate_trace
from pandapen.board import Board, BoardFit, board_from_points
from pandapen.circle_plan import plan_circle
from pandapen.collisions import Clearance, CollisionReport, check_collisions
from pandapen.compare import GeometryComparison, compare_geometries
from pandapen.conditioning import Conditioning
from pandapen.drawing import Drawing, drawing_from_polylines, fit_drawing
from pandapen.drawing_path import StrokeTiming, drawing_path
from pandapen.dynamics import dynamic_torques
from pandapen.errors import (
    InfeasibleError,
    InvalidParameterError,
    MissingDependencyError,
    OutputError,
    PandapenError,
    SingularityError,
    TrackingError,
)
from pandapen.feasibility import FeasibilityReport, JointUsage, check_feasibility
from pandapen.limits import LimitReport, LimitViolation, check_effort_limits, check_motion_limits
from pandapen.model import JOINT_NAMES, SEED_START, PenModel, load_model
from pandapen.motion import JointMotion, PublishedLimits, joint_motion, published_limits
from pandapen.path import CirclePath, CircleSpec, PenPath, circle_path
from pandapen.plan import Plan, plan_drawing
from pandapen.plots import (
    plot_comparison,
    plot_drawing,
    plot_feasibility,
    plot_snapshot,
    plot_torques,
    plot_trace,
)
from pandapen.redundant import trace_circle_redundant, trace_path_redundant
from pandapen.sources import circle_drawing, svg_drawing, text_drawing
from pandapen.start_search import StartChoice, find_path_start, find_start
from pandapen.statics import TorqueProfile, Wrench, quasi_static_torques, torque_profile
from pandapen.trace import Trace
from pandapen.tracking import trace_circle, trace_path

__version__ = "0.1.0"

__all__ = [
    "JOINT_NAMES",
    "SEED_START",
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
    "PandapenError",
    "PenModel",
    "PenPath",
    "Plan",
    "PublishedLimits",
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
    "drawing_from_polylines",
    "drawing_path",
    "dynamic_torques",
    "find_path_start",
    "find_start",
    "fit_drawing",
    "joint_motion",
    "load_model",
    "plan_circle",
    "plan_drawing",
    "plot_comparison",
    "plot_drawing",
    "plot_feasibility",
    "plot_snapshot",
    "plot_torques",
    "plot_trace",
    "published_limits",
    "quasi_static_torques",
    "svg_drawing",
    "text_drawing",
    "torque_profile",
    "trace_circle",
    "trace_circle_redundant",
    "trace_path",
    "trace_path_redundant",
]
