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

The top level holds what a library user needs. The library is eleven parts, one
subpackage each, in a one-way order (a part uses only those below it): ``robot`` and
``drawing`` (the arm; the board and the strokes), ``path`` (the pen path every task
becomes), ``tracking`` (the tracker, the start's inverse kinematics, the Trace),
``checks`` (limits, torques, collisions, feasibility), ``timing`` (time-optimal laws),
``planning`` (the start search, the Plan), ``io`` (files), ``run`` (the robot through
franky, the MuJoCo replay), ``touch`` (the board found by touch) and ``viz`` (figures,
the animation), and ``studio`` (the web page, ``pandapen.studio.Studio``). Each exports its own
public names, the helpers of the command line among them (``pandapen.io.OutputSet``,
``pandapen.tracking.solve_start``, ``pandapen.drawing.font_names``).
"""

from pandapen.checks import (
    Clearance,
    CollisionReport,
    FeasibilityReport,
    GeometryComparison,
    JointMotion,
    JointUsage,
    LimitReport,
    LimitViolation,
    TorqueProfile,
    Wrench,
    check_collisions,
    check_effort_limits,
    check_feasibility,
    check_motion_limits,
    compare_geometries,
    dynamic_torques,
    joint_motion,
    quasi_static_torques,
    torque_profile,
)
from pandapen.drawing import (
    PICTURE_SUFFIXES,
    Board,
    BoardFit,
    Drawing,
    Layer,
    Pause,
    board_from_points,
    circle_drawing,
    drawing_from_polylines,
    fit_drawing,
    picture_drawing,
    svg_drawing,
    text_drawing,
    with_pauses,
)
from pandapen.errors import (
    BoundHeldError,
    ConnectionFailedError,
    InfeasibleError,
    InvalidParameterError,
    MissingDependencyError,
    OutputError,
    PandapenError,
    ProbeError,
    ReaderError,
    SingularityError,
    TrackingError,
)
from pandapen.path import (
    Circle,
    CirclePath,
    CircleSpec,
    DurationEstimate,
    PenPath,
    StrokeTiming,
    circle_path,
    drawing_path,
    estimate_duration,
)
from pandapen.planning import (
    PLAN_STAGES,
    BoardChange,
    PlacementRegion,
    PlacementRow,
    PlacementTable,
    Plan,
    StartChoice,
    board_at,
    find_path_start,
    find_start,
    nearest_board,
    place,
    plan,
    plan_circle,
    plan_drawing,
)
from pandapen.robot import (
    JOINT_NAMES,
    SEED_START,
    PenModel,
    PublishedLimits,
    load_model,
    published_limits,
)
from pandapen.tracking import (
    Conditioning,
    Trace,
    trace_circle,
    trace_circle_redundant,
    trace_path,
    trace_path_redundant,
    track,
)
from pandapen.viz import (
    animate_trace,
    plot_comparison,
    plot_drawing,
    plot_feasibility,
    plot_placement,
    plot_snapshot,
    plot_torques,
    plot_trace,
)

__version__ = "0.1.0"

__all__ = [
    "JOINT_NAMES",
    "PICTURE_SUFFIXES",
    "PLAN_STAGES",
    "SEED_START",
    "Board",
    "BoardChange",
    "BoardFit",
    "BoundHeldError",
    "Circle",
    "CirclePath",
    "CircleSpec",
    "Clearance",
    "CollisionReport",
    "Conditioning",
    "ConnectionFailedError",
    "Drawing",
    "DurationEstimate",
    "FeasibilityReport",
    "GeometryComparison",
    "InfeasibleError",
    "InvalidParameterError",
    "JointMotion",
    "JointUsage",
    "Layer",
    "LimitReport",
    "LimitViolation",
    "MissingDependencyError",
    "OutputError",
    "PandapenError",
    "Pause",
    "PenModel",
    "PenPath",
    "PlacementRegion",
    "PlacementRow",
    "PlacementTable",
    "Plan",
    "ProbeError",
    "PublishedLimits",
    "ReaderError",
    "SingularityError",
    "StartChoice",
    "StrokeTiming",
    "TorqueProfile",
    "Trace",
    "TrackingError",
    "Wrench",
    "__version__",
    "animate_trace",
    "board_at",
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
    "estimate_duration",
    "find_path_start",
    "find_start",
    "fit_drawing",
    "joint_motion",
    "load_model",
    "nearest_board",
    "picture_drawing",
    "place",
    "plan",
    "plan_circle",
    "plan_drawing",
    "plot_comparison",
    "plot_drawing",
    "plot_feasibility",
    "plot_placement",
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
    "track",
    "with_pauses",
]
