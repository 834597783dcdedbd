"""``pandapen draw``'s options and command (the work is ``draw.run_draw``'s)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import click

from pandapen_cli.exit_codes import EXIT_INFEASIBLE
from pandapen_cli.options import (
    board_file_option,
    drawing_condition_options,
)
from pandapen_cli.params import (
    CONFIGURATION,
    DRAWING_START,
    FINITE_FLOAT,
    NONNEGATIVE_FLOAT,
    PAIR,
    POINTS,
    POSITIVE_FLOAT,
    VECTOR3,
    OutputPath,
)

__all__ = ["draw"]

READY_POSE = (0.0, -0.25 * math.pi, 0.0, -0.75 * math.pi, 0.0, 0.5 * math.pi, 0.25 * math.pi)
"""Franka's ready pose [rad] (the library's ``planning.approach.READY_POSE_RAD``)."""


@click.command()
@click.argument("svg", required=False, type=click.Path(dir_okay=False, path_type=Path))
@click.option("--text", help="Write this text in a single-stroke Hershey font instead.")
@click.option("--font", default="futural", show_default=True, help="Hershey font (vpype's).")
@click.option("--width", type=POSITIVE_FLOAT, help="Width of the drawing on the board [m].")
@click.option("--height", type=POSITIVE_FLOAT, help="Height of the drawing on the board [m].")
@click.option(
    "--size", type=click.Choice(["fit", "document"]), default="fit", show_default=True,
    help="An SVG's size on the board: fit, its ink fitted to --width/--height (15 cm wide "
    "by default); document, the file's own size (its width and height in mm, in, px...), "
    "its page centred on the board origin, as a pen plotter draws it.",
)  # fmt: skip
@click.option(
    "--rotate", type=FINITE_FLOAT, default=0.0, show_default=True,
    help="Rotation on the board, counter-clockwise seen from the robot [deg].",
)  # fmt: skip
@board_file_option(
    "The board of a board file (board.json from 'pandapen locate'): its origin, normal, "
    "up and size, and its uncertainty as the --touch-band unless that is given."
)
@click.option(
    "--board-origin", type=VECTOR3,
    help="Board origin X,Y,Z [m, world]; default 0.6735,0,0.7195 (the seed's circle centre).",
)  # fmt: skip
@click.option(
    "--board-normal", type=VECTOR3,
    help="Board normal, from the board towards the robot; default -1,0,0.",
)  # fmt: skip
@click.option("--board-up", type=VECTOR3, help="The drawing's up on the board; default 0,0,1.")
@click.option(
    "--board-points", type=POINTS,
    help="Points touched with the pen on the board [m]: a point, one along board-right from "
    "it, then points above that line (touch its corners: bottom left, bottom right, top "
    "right); more than three are fitted by least squares. The plate spans them and the "
    "drawing is centred on their bounding rectangle.",
)  # fmt: skip
@click.option(
    "--board-size", type=PAIR,
    help="Board width and height around its origin [m]; 0.6,0.4 by default, the touched "
    "points' extent with --board-points. The drawing must fit on it.",
)  # fmt: skip
@click.option(
    "--lift", type=POSITIVE_FLOAT, default=0.01, show_default=True,
    help="Pen-up height above the board between strokes [m].",
)  # fmt: skip
@click.option(
    "--hop", type=click.FloatRange(0.0), default=0.0, show_default=True, metavar="MM",
    help="Hops sized to their jumps [mm]: each hop between two strokes rises the touch band "
    "plus the larger of this and a tenth of the jump, at most --lift (a short jump then "
    "takes about 0.1 s less at the speed factor 1); 0: every hop rises --lift.",
)  # fmt: skip
@click.option(
    "--pen-speed", type=POSITIVE_FLOAT, default=0.05, show_default=True,
    help="Pen speed along the strokes [m/s] (it slows through rounded corners and stops "
    "at those too sharp to round within --corner-tolerance).",
)  # fmt: skip
@click.option(
    "--corner-tolerance", type=NONNEGATIVE_FLOAT, default=0.05, show_default=True,
    help="How far the pen may cut a corner of a stroke [mm] so that it keeps moving "
    "through it (the ink stays this close to the drawing); 0 stops at every corner.",
)  # fmt: skip
@click.option(
    "--travel-speed", type=POSITIVE_FLOAT, default=0.1, show_default=True,
    help="Pen speed of the pen-up moves [m/s].",
)  # fmt: skip
@click.option(
    "--touch-band", type=click.FloatRange(0.0, max_open=False), default=5.0, show_default=True,
    metavar="MM",
    help="Where the board may be, either side of the planned one [mm]: every lowering ends "
    "with a touch-down at --touch-speed over this band above the board, and the first "
    "stroke starts with the pen pressed at rest while the force law searches as far beyond "
    "it; about 1 on a located board, 0 for none. Below --lift.",
)  # fmt: skip
@click.option(
    "--touch-speed", type=click.FloatRange(0.0, 50.0, min_open=True), default=2.5,
    show_default=True, metavar="MM/S",
    help="The touch-down's speed [mm/s], up to 50: the pen meets the board at most this fast "
    "(and the force law searches beyond the planned board at it). At 10 a rigid pen meeting "
    "a board off its plan peaks at 15-35 N in simulate, at 2.5 under 10 N.",
)  # fmt: skip
@click.option(
    "--pen-force", type=NONNEGATIVE_FLOAT, default=5.0, show_default=True,
    help="How hard the pen presses on the board while down [N].",
)  # fmt: skip
@click.option(
    "--rate", type=POSITIVE_FLOAT, default=1000.0, show_default=True,
    help="Samples per second of the trajectory [Hz]: a Franka arm takes 1000.",
)  # fmt: skip
@click.option(
    "--timing", type=click.Choice(["constant", "optimal"]), default="constant",
    show_default=True,
    help="constant: the pen at --pen-speed with smooth ramps. optimal: the fastest time "
    "law within the joint velocity, acceleration, jerk, torque and torque-rate limits "
    "(TOPP-RA, jerk bounded by smoothing) and the pen-speed cap, each hop between strokes "
    "one smooth motion.",
)  # fmt: skip
@click.option(
    "--speed-factor", type=POSITIVE_FLOAT, default=0.5, show_default=True,
    help="Scale of every joint velocity, acceleration and jerk limit for --timing optimal, "
    "0 < k <= 1; below 1 for a first run on a real arm.",
)  # fmt: skip
@click.option(
    "--start", type=DRAWING_START, default="auto", show_default=True,
    help="auto: a search for a start (joint 3 lock, inverse-kinematics branch, pen roll) "
    "from which the drawing stays inside the limits; or seven joint angles q1,...,q7 [rad] "
    "with the pen above the first stroke.",
)  # fmt: skip
@click.option(
    "--from", "from_q", type=CONFIGURATION, default=",".join(f"{v:.17g}" for v in READY_POSE),
    show_default="Franka's ready pose 0,-pi/4,0,-3pi/4,0,pi/2,pi/4",
    help="Where the arm rests before and after [rad]: the approach comes from it (execute "
    "replans it from where the arm is) and the retreat goes back to it.",
)  # fmt: skip
@click.option(
    "--hover", type=POSITIVE_FLOAT, default=0.05, show_default=True,
    help="How far above the first and last strokes the approach and retreat meet the "
    "board's normal [m]; the pen moves straight along it from there.",
)  # fmt: skip
@click.option(
    "--lock-joint3", "lock_joint3", is_flag=False, flag_value="search", default=None,
    metavar="[ANGLE]",
    help="Plan the seed's way: joint 3 locked (at ANGLE [rad], or where the search finds "
    "best) and the pen's roll held, the square 6x6 tracker. By default all seven joints "
    "draw, the pen's roll free.",
)  # fmt: skip
@click.option(
    "--free-joint3", is_flag=True,
    help="With --lock-joint3: track with all seven joints from the locked start (without "
    "it seven joints is the default).",
)  # fmt: skip
@click.option(
    "--fills", type=click.Choice(["hatch", "outline", "none"]), default="hatch",
    show_default=True,
    help="An SVG's filled shapes: hatch fills each visible fill with lines at the pen's "
    "width (and draws its outline), as a browser shows it filled; outline draws their "
    "outlines alone; none leaves them out. Strokes that show are always drawn.",
)  # fmt: skip
@click.option(
    "--svg-text", type=click.Choice(["hershey", "none"]), default="hershey", show_default=True,
    help="An SVG's text elements: hershey draws each where a browser puts it, in a "
    "single-stroke font (not the file's own); none leaves them out.",
)  # fmt: skip
@click.option(
    "--pen-width", type=click.FloatRange(0.05, 50.0), default=0.5, show_default=True,
    metavar="MM", help="The width of the pen's line on the board [mm], 0.05 to 50: the "
    "hatching's spacing.",
)  # fmt: skip
@click.option(
    "--min-length", type=click.FloatRange(0.0, 50.0), metavar="MM",
    help="Leave out the strokes shorter than this once those that touch are merged [mm] "
    "(vpype's filter --min-length): a stroke shorter than the pen's line is wide draws a "
    "dot, not a line, and costs a whole hop. Default: the --pen-width for an SVG, 0.5 for "
    "--text; 0 keeps every stroke.",
)  # fmt: skip
@click.option(
    "--hatch-spacing", type=click.FloatRange(0.05, 50.0), metavar="MM",
    help="Distance between hatch lines [mm], 0.05 to 50 (default: the pen's width; for a "
    "picture, between the lines of one tone, four pen widths).",
)  # fmt: skip
@click.option(
    "--hatch-angle", type=float, default=45.0, show_default=True, metavar="DEG",
    help="The hatch lines' direction on the board, from its right axis counter-clockwise "
    "[deg].",
)  # fmt: skip
@click.option("--crosshatch", is_flag=True, help="Hatch each fill a second time, at right angles.")
@click.option(
    "--no-occlusion", is_flag=True,
    help="Draw every shape whole, also where a later shape paints over it (by default what "
    "a browser would not show is not drawn).",
)  # fmt: skip
@click.option(
    "--solid-dashes", is_flag=True,
    help="Draw a dashed stroke as one solid line (by default as its dashes, as a browser "
    "shows it: each dash a stroke of its own, with a hop to the next).",
)  # fmt: skip
@click.option(
    "--preview", is_flag=True,
    help="Say the drawing, its ink and its time at constant pen speed at once, without "
    "planning it; nothing is written.",
)  # fmt: skip
@click.option(
    "--pause-between-layers", is_flag=True,
    help="Draw an SVG's layers (vpype's: its top-level groups, by their numbers) one after "
    "the other, and pause before each but the first with the pen up above the board, to "
    "change the pen: execute waits there and names the layer and its colour.",
)  # fmt: skip
@click.option(
    "--split-every", type=POSITIVE_FLOAT, metavar="METRES",
    help="Pause for a refill, the pen up, before the stroke that would take the ink drawn "
    "since the last pause past METRES [m] (a longer stroke is drawn whole).",
)  # fmt: skip
@click.option(
    "--pen-length", type=POSITIVE_FLOAT, default=0.1, show_default=True,
    help="Pen length beyond the flange [m].",
)  # fmt: skip
@click.option(
    "--pen-mass", type=NONNEGATIVE_FLOAT, default=0.0, show_default=True,
    help="Pen mass [kg].",
)  # fmt: skip
@click.option(
    "--floor-z", type=FINITE_FLOAT, default=0.0, show_default=True,
    help="Height of the floor the robot stands on [m].",
)  # fmt: skip
@click.option(
    "--robot", type=click.Choice(["panda", "fr3"]), default="panda", show_default=True,
    help="The arm: the Panda, or the Franka Research 3 (its own published limits).",
)  # fmt: skip
@drawing_condition_options
@click.option(
    "--jobs", type=click.IntRange(1), default=None,
    help="Local processes to plan on [default: all cores]: the time-optimal law's pieces, "
    "the samples' poses, the approach and the retreat (draw), the boards (place). The plan "
    "is the same.",
)  # fmt: skip
@click.option(
    "--scheduler", metavar="tcp://HOST:PORT",
    help="Plan on this Dask cluster instead of local processes (distributed; the place "
    "extra).",
)  # fmt: skip
@click.option(
    "--allow-infeasible", is_flag=True,
    help="Write the files even when a limit is broken (the JSON says it is infeasible).",
)  # fmt: skip
@click.option(
    "--out", type=OutputPath(path_type=Path), default=Path("out"), show_default=True,
    help="Folder for the drawing's samples, drawing.json, drawing.png and feasibility.png.",
)  # fmt: skip
@click.option(
    "--table", type=click.Choice(["auto", "parquet", "csv"]), default="auto", show_default=True,
    help="The samples' file: drawing.parquet (compact and exact; auto, where pyarrow is "
    "installed) or drawing.csv.",
)  # fmt: skip
@click.option("--no-plot", is_flag=True, help="Write the tables only, no PNG.")
@click.option(
    "--export", type=click.Choice(["ros2"]),
    help="Also write the trajectory for another stack: ros2, drawing.ros2.yaml, a "
    "trajectory_msgs/JointTrajectory with the robot's joint names.",
)  # fmt: skip
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")
@click.option(
    "--animate", type=OutputPath(path_type=Path, dir_okay=False),
    help="Also write a self-contained HTML page of the arm drawing (the viz extra).",
)  # fmt: skip
@click.option(
    "--snapshot", type=OutputPath(path_type=Path, dir_okay=False),
    help="Also write a PNG of the arm at a few instants with the ink.",
)  # fmt: skip
def draw(**options: Any) -> int:
    """Draw an SVG file or a line of text on a board placed anywhere.

    The drawing's content is centred on the board origin and scaled to --width and/or
    --height (15 cm wide by default); strokes that touch are merged and ordered for short
    pen-up travel. The pen points into the board along its normal, lifts --lift between
    strokes, and presses with --pen-force while down; the start is searched so that the
    whole drawing stays inside the joint limits. Writes drawing.parquet (or drawing.csv),
    drawing.json, drawing.png and feasibility.png; exit 3, with nothing written, when a
    limit is broken (unless --allow-infeasible). Needs the draw extra (vpype): pip
    install 'pandapen[draw]'.
    """
    from pandapen_cli.draw import run_draw
    from pandapen_cli.output import emit

    job, feasible = run_draw(options)
    emit(job, options["as_json"])
    return 0 if feasible else EXIT_INFEASIBLE
