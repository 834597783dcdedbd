"""``pandapen`` commands: parse options, call the library, report, map errors to exit codes.

Exit codes: 0 success; 1 the task failed (tracking, output); 2 bad input; 3 the motion
is infeasible on a real Panda (``check``, or no feasible ``--start auto``); 4 a robot or a
Dask scheduler could not be reached (``execute``, ``place --scheduler``).
The library is imported inside the commands so that ``pandapen --help`` stays fast.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import click

from pandapen_cli.options import (
    IGNORE_REALTIME_KERNEL,
    board_file_option,
    circle_options,
    condition_options,
    drawing_condition_options,
    wrench_options,
)
from pandapen_cli.params import (
    CONFIGURATION,
    DRAWING_START,
    FINITE_FLOAT,
    NONNEGATIVE_FLOAT,
    PAIR,
    POINTS,
    POSITIVE_FLOAT,
    RANGE,
    VECTOR3,
    OutputPath,
    given,
    refuse_together,
)

__all__ = ["cli", "main"]

READY_POSE = (0.0, -0.25 * math.pi, 0.0, -0.75 * math.pi, 0.0, 0.5 * math.pi, 0.25 * math.pi)
"""Franka's ready pose [rad] (the library's ``planning.approach.READY_POSE_RAD``)."""

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INFEASIBLE = 3
EXIT_NO_ROBOT = 4


class _Group(click.Group):
    """A group that reports every error in one line on stderr, without a traceback."""

    def main(
        self,
        args: Sequence[str] | None = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        **extra: Any,
    ) -> Any:
        """Run the command line; exit with pandapen's exit codes (a bare call shows help)."""
        if args is None:
            args = sys.argv[1:]
        if not args:
            click.echo(self.get_help(click.Context(self, info_name=prog_name or "pandapen")))
            sys.exit(0)
        try:
            result = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click.UsageError as exc:
            where = exc.ctx.command_path if exc.ctx else "pandapen"
            _fail(f"{where}: {exc.format_message()} (see '{where} --help')", EXIT_BAD_INPUT)
        except click.ClickException as exc:
            _fail(f"pandapen: {exc.format_message()}", exc.exit_code)
        except click.Abort:
            _fail("pandapen: interrupted; no output of this run was left behind", EXIT_FAILED)
        except _Terminated:
            _fail("pandapen: terminated (SIGTERM); no output of this run was left behind", 143)
        except Exception as exc:
            from pandapen.errors import (
                ConnectionFailedError,
                InfeasibleError,
                InvalidParameterError,
                PandapenError,
                ProbeError,
            )

            if not isinstance(exc, PandapenError):
                raise
            code = EXIT_FAILED
            if isinstance(exc, InvalidParameterError):
                code = EXIT_BAD_INPUT
                exc = _named_as_an_option(exc, self.commands.get(args[0]))
            elif isinstance(exc, InfeasibleError | ProbeError):
                code = EXIT_INFEASIBLE
            elif isinstance(exc, ConnectionFailedError):
                code = EXIT_NO_ROBOT
            _fail(f"pandapen: {exc}", code)
        if standalone_mode:
            sys.exit(result if isinstance(result, int) else 0)
        return result


UNIT_SUFFIXES = ("_m_s2", "_m_s", "_rad_s", "_hz", "_rad", "_deg", "_mm", "_kg", "_m", "_s", "_N")
"""How the library's parameter names end, with their unit, where the options' do not."""


def _named_as_an_option(error: Any, command: click.Command | None) -> Any:
    """The library's parameter error named as the command's option it came from.

    ``invalid speed_factor 2.0`` from ``draw --speed-factor 2`` reads ``invalid
    --speed-factor 2.0``; a name no option has is left as it is.
    """
    from pandapen.errors import InvalidParameterError

    if command is None or error.name.startswith("-"):
        return error
    name = error.name
    stems = [name, *(name[: -len(s)] for s in UNIT_SUFFIXES if name.endswith(s))]
    for param in command.params:
        if isinstance(param, click.Option) and param.name in stems:
            option = max(param.opts, key=len)
            return InvalidParameterError(option, error.value, error.valid)
    return error


class _Terminated(BaseException):
    """SIGTERM, raised where the program is so that every cleanup runs (as for Ctrl-C)."""

    def __str__(self) -> str:
        return "terminated (SIGTERM)"


def _terminate(signum: int, frame: object) -> None:
    raise _Terminated


MAX_MESSAGE = 600
"""Longest error line printed: a huge argument is cut, not echoed whole."""


def _fail(message: str, code: int) -> None:
    line = " ".join(message.split())
    if len(line) > MAX_MESSAGE:
        line = line[: MAX_MESSAGE - 20] + " ... (cut)"
    click.echo(f"error: {line}", err=True)
    sys.exit(code)


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="pandapen")
def cli() -> None:
    """Kinematics, statics and motion of a Franka arm (Panda or FR3) drawing with a pen.

    draw: an SVG file or a line of text on a board placed anywhere, with the checked
    moves to and from it; check DRAWING_DIR, simulate, execute: that drawing checked
    again, replayed in MuJoCo, run on the arm. trace, torques, check, compare: the
    seed's circle, with joint 3 locked at 0 from the seed's pose
    q(0) = [0, 0, 0, pi/2, 0, pi, 0] (D-H convention; [0, 0, 0, -pi/2, 0, pi, 0] in the
    URDF's), in the vertical board plane x = S_x through the start point S, the circle's
    top. World frame: the robot's base, z up, x towards the seed's board. Units: m, s,
    rad, N, Nm.
    """


@cli.command()
@circle_options(default_period_s=5.0)
@click.option(
    "--animate",
    type=OutputPath(path_type=Path, dir_okay=False),
    help="Also write a self-contained HTML page that plays the arm drawing (needs the viz "
    "extra: pip install 'pandapen[viz]').",
)
@click.option(
    "--snapshot",
    type=OutputPath(path_type=Path, dir_okay=False),
    help="Also write a PNG of the arm at a few instants with the ink trail.",
)
def trace(**options: Any) -> None:
    """Trace the circle by resolved rate; write trace.csv, trace.png, feasibility.png.

    Joint velocities come from the inverse of the square 6x6 pen-tip Jacobian in world
    axes at the tip (all seven joints with --free-joint3). Joint position and velocity
    limits are checked along the path: a violation is a warning on stderr and a field in
    the JSON, not an error. The JSON also carries the full feasibility report of
    'pandapen check'.
    """
    from pandapen_cli.output import emit
    from pandapen_cli.trace import run_trace

    emit(run_trace(options), options["as_json"])


@cli.command()
@circle_options(default_period_s=200.0)
@wrench_options
def torques(**options: Any) -> None:
    """Quasi-static joint torques tau = g(q) - J^T F along the circle; write torques.*.

    F is the wrench the board applies to the pen, at the tip, in world axes: pressing
    the pen on the board (+x) makes the board push back with F = (-5, 0, 0) N. tau is
    what the motors apply; it balances gravity g(q) and the contact wrench (from
    M q'' + C q' + g = tau + J^T F with q' = q'' = 0). The default period is the seed's
    200 s, slow enough for the quasi-static assumption.
    """
    from pandapen_cli.output import emit
    from pandapen_cli.torques import run_torques

    emit(run_torques(options), options["as_json"])


CIRCLE_ONLY = (
    "radius", "period", "steps", "timing", "speed_factor", "start", "free_joint3",
    "open_loop", "geometry", "pen_length", "pen_mass", "force", "moment",
)  # fmt: skip
"""``check``'s options that describe the circle, not a drawing folder."""


@cli.command()
@click.argument(
    "drawing_dir", required=False, type=click.Path(path_type=Path, file_okay=False, exists=True)
)
@circle_options(default_period_s=5.0, out=None)
@wrench_options
@condition_options
@board_file_option(
    "With DRAWING_DIR: where the board is (board.json from 'pandapen locate'); a "
    "drawing planned on another board (further than its uncertainty, or turned) does not hold."
)
def check(**options: Any) -> int:
    """Could a real Panda draw this circle, or DRAWING_DIR's drawing? Exit 3 if not.

    For the circle: a per-joint table of the position range used and the peak speed,
    acceleration, jerk and torque (full dynamics, with the board's wrench) against the
    Panda's limits (URDF; Franka's published acceleration and jerk limits), the
    Jacobian's smallest singular value and condition number against a slow-down and a
    halt band, and the first time each limit is broken. The motion starts and ends at
    rest. With DRAWING_DIR (a folder written by draw): the drawing and its approach and
    retreat checked against the arm's limits at 1 kHz as execute checks them before it
    connects (--robot names the arm; the drawing's by default), and the planner's
    verdict. Exit 0 when everything holds, 3 when it does not.
    """
    from pandapen.tracking import condition_band
    from pandapen_cli.check import run_check, run_check_folder
    from pandapen_cli.circle import build_trace
    from pandapen_cli.output import emit

    if options["drawing_dir"] is not None:
        circle = [p.name for p in check.params if p.name in CIRCLE_ONLY and given(p.name)]
        if circle:
            option = "--" + circle[0].replace("_", "-")
            raise click.UsageError(f"{option} is the circle's: DRAWING_DIR is checked as drawn")
        robot = options["robot"] if given("robot") else None
        job = run_check_folder(options["drawing_dir"], robot, options["board_file"])
        emit(job, options["as_json"])
        return 0 if job.payload["feasible"] else EXIT_INFEASIBLE

    if options["board_file"] is not None:
        raise click.UsageError("--board is a drawing folder's: give DRAWING_DIR")
    # Bad thresholds are refused before the (possibly long) start search, not after it.
    condition_band(options["slowdown_condition"], options["halt_condition"])
    model, trace, note = build_trace(options)
    job = run_check(model, trace, options)
    if note:
        job.summary.insert(1, f"  start: {note}")
        job.payload["start_choice"] = note
    emit(job, options["as_json"])
    return 0 if job.payload["feasible"] else EXIT_INFEASIBLE


@cli.command()
@circle_options(default_period_s=5.0, geometry=False, pen_mass=False, start=False)
def compare(**options: Any) -> None:
    """Draw the same circle on the seed's D-H table and on the real arm's URDF.

    The seed's table rounds the Panda's elbow offset a3 = -a4 from 0.0825 m to 0.088 m.
    The table shows both start points and centres, the joint trajectories (in the seed's
    joint convention), the Jacobian at the start, and how far the rounding moves the pen
    for the same joint angles; writes compare.png.
    """
    from pandapen_cli.compare import run_compare
    from pandapen_cli.output import emit

    emit(run_compare(options), options["as_json"])


@cli.command()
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
    "--allow-infeasible", is_flag=True,
    help="Write the files even when a limit is broken (the JSON says it is infeasible).",
)  # fmt: skip
@click.option(
    "--out", type=OutputPath(path_type=Path), default=Path("out"), show_default=True,
    help="Folder for drawing.csv, drawing.png and feasibility.png.",
)  # fmt: skip
@click.option("--no-plot", is_flag=True, help="Write drawing.csv only, no PNG.")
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
    whole drawing stays inside the joint limits. Writes drawing.csv, drawing.png and
    feasibility.png; exit 3, with nothing written, when a limit is broken (unless
    --allow-infeasible). Needs the draw extra (vpype): pip install 'pandapen[draw]'.
    """
    from pandapen_cli.draw import run_draw
    from pandapen_cli.output import emit

    job, feasible = run_draw(options)
    emit(job, options["as_json"])
    return 0 if feasible else EXIT_INFEASIBLE


PLACE_SHARES = (
    "board_file", "svg", "text", "font", "width", "height", "size", "rotate", "fills", "pen_width",
    "min_length", "hatch_spacing", "hatch_angle", "crosshatch", "no_occlusion",
    "pause_between_layers", "split_every", "board_size", "lift", "hop", "touch_band", "touch_speed",
    "pen_speed", "corner_tolerance", "travel_speed", "pen_force", "rate", "timing",
    "speed_factor", "pen_length", "pen_mass", "floor_z", "robot", "from_q", "hover",
    "slowdown_condition", "halt_condition",
)  # fmt: skip
"""The options ``place`` takes from ``draw``: the drawing, its timing, the pen and arm."""


@cli.command()
@click.option(
    "--kind", type=click.Choice(["vertical", "table", "free"]), default="vertical",
    show_default=True,
    help="vertical: boards facing the robot's base, their up vertical; table: flat, facing "
    "up; free: tilted anywhere between (--tilt 0:90 by default).",
)  # fmt: skip
@click.option("--x", "x", type=RANGE, default="0.4:0.8", show_default=True,
              help="Range of the board origin's x [m].")  # fmt: skip
@click.option("--y", "y", type=RANGE, default="0", show_default=True,
              help="Range of the board origin's y [m].")  # fmt: skip
@click.option("--z", "z", type=RANGE, default="0.1:0.8", show_default=True,
              help="Range of the board origin's z [m].")  # fmt: skip
@click.option("--step", type=POSITIVE_FLOAT, default=0.05, show_default=True,
              help="Grid step of the origins [m].")  # fmt: skip
@click.option(
    "--tilt", type=RANGE,
    help="Range of tilts [deg] about the board's right axis, 0 vertical, 90 flat (the "
    "kind's by default: 0, 90, or 0:90).",
)  # fmt: skip
@click.option("--tilt-step", type=POSITIVE_FLOAT, default=15.0, show_default=True,
              help="Grid step of the tilts [deg].")  # fmt: skip
@click.option(
    "--full", type=click.IntRange(0), default=6, show_default=True,
    help="How many of the best screened boards to plan fully, as draw does.",
)  # fmt: skip
@click.option(
    "--jobs", type=click.IntRange(1), default=None,
    help="Local processes [default: all cores].",
)  # fmt: skip
@click.option(
    "--scheduler", metavar="tcp://HOST:PORT",
    help="Run the candidates on this Dask cluster (distributed; the place extra) instead.",
)  # fmt: skip
@click.option(
    "--out", type=OutputPath(path_type=Path), default=Path("out"), show_default=True,
    help="Folder for place.csv and place.png.",
)  # fmt: skip
@click.option("--no-plot", is_flag=True, help="Write place.csv only, no PNG.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")
def place(**options: Any) -> None:
    """Map where a drawing can go: a region of boards screened, the best planned fully.

    Takes draw's drawing, timing and arm options. Every board of the region (origins on a
    grid, tilts) is screened cheaply (the pen reaches the drawing's corners within the
    position limits, one coarse trace follows it); the --full most promising are planned
    as draw plans them. Prints the best placement as draw's --board-* options; writes
    place.csv (one row a board) and place.png (the map). With --board FILE (a located
    board) the region is that board: the drawing's places on it, on the grid of --step.
    """
    from pandapen_cli.output import emit
    from pandapen_cli.place import run_place

    if options["board_file"] is not None:
        region = [n for n in ("kind", "x", "y", "z", "tilt", "tilt_step", "board_size") if given(n)]
        if region:
            option = "--" + region[0].replace("_", "-")
            raise click.UsageError(
                f"--board with {option}: the file's board is the region (--step sets the "
                "grid of places on it)"
            )
    if given("tilt") and options["kind"] != "free":
        kind = options["kind"]
        angle = "0 deg, upright" if kind == "vertical" else "90 deg, flat"
        raise click.UsageError(f"--tilt with --kind {kind}: its tilt is {angle}; --kind free tilts")

    emit(run_place(options), options["as_json"])


@cli.command()
@click.argument("out_dir", type=click.Path(path_type=Path, file_okay=False, exists=True))
@click.option("--friction", is_flag=True, help="Give the pen-board contact friction (mu 0.1).")
@click.option(
    "--normal-feedback", is_flag=True,
    help="Let the joint feedback also act along the board's normal while the pen is down.",
)  # fmt: skip
@board_file_option(
    "The real board is the one of this board file (board.json from 'pandapen locate'), "
    "not the planned one: the replay's board."
)
@click.option(
    "--board-offset", type=FINITE_FLOAT, default=0.0, show_default=True, metavar="MM",
    help="The real board this far from the planned one along its normal, towards the "
    "robot [mm] (a board measured wrong).",
)  # fmt: skip
@click.option(
    "--board-tilt-error", type=FINITE_FLOAT, default=0.0, show_default=True, metavar="DEG",
    help="The real board tilted this much about its right axis [deg].",
)  # fmt: skip
@click.option(
    "--pen-spring", type=POSITIVE_FLOAT, metavar="N_PER_M",
    help="A compliant pen: a spring-loaded holder of this stiffness along the pen [N/m].",
)  # fmt: skip
@click.option(
    "--pen-travel", type=POSITIVE_FLOAT, default=10.0, show_default=True, metavar="MM",
    help="How far the compliant pen can slide back into its holder [mm].",
)  # fmt: skip
@click.option(
    "--force-law", "force_law", is_flag=True,
    help="Run the pen-force law (touch down where the board is, push the planned force, "
    "lift from it); the default on a misplaced board, and the summary gives the other too.",
)  # fmt: skip
@click.option(
    "--plan-force", "plan_force", is_flag=True,
    help="Run the plan's force schedule instead of the law (the default where the board is "
    "where it was planned).",
)  # fmt: skip
@click.option("--no-plot", is_flag=True, help="Write simulated.csv only, no simulated.png.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")
def simulate(**options: Any) -> None:
    """Replay OUT_DIR's drawing in MuJoCo and measure the pen's force on the board.

    OUT_DIR holds drawing.csv and drawing.json from 'pandapen draw' (at its 1 kHz default).
    The arm (pandapen's URDF, collision meshes), the pen (a capsule with its mass), the
    board and the floor are built in MuJoCo; position actuators track the planned joints
    while the plan's inverse dynamics with the pen's force is the feed-forward torque.
    Writes simulated.csv (t, q1..q7, x, y, z, contact_force_N) and simulated.png. Needs
    the sim extra: pip install 'pandapen[sim]'.
    """
    from pandapen_cli.output import emit
    from pandapen_cli.simulate import run_simulate

    refuse_together("force_law", "plan_force", "the law or the plan's force, one of them")
    refuse_together("board_file", "board_offset", "the real board from the file, or moved")
    refuse_together("board_file", "board_tilt_error", "the real board from the file, or tilted")
    if given("pen_travel") and options["pen_spring"] is None:
        raise click.UsageError("--pen-travel is the compliant pen's: give --pen-spring too")
    choice = True if options.pop("force_law") else (False if options.pop("plan_force") else None)
    emit(run_simulate({**options, "force_law": choice}), options["as_json"])


@cli.command()
@click.argument("out_dir", type=click.Path(path_type=Path, file_okay=False, exists=True))
@click.option("--host", required=True, help="The robot's address (FCI), or a franky-sim server.")
@click.option(
    "--robot", type=click.Choice(["panda", "fr3"]), default=None,
    help="The connected arm; by default the one the drawing was planned for.",
)  # fmt: skip
@click.option(
    "--speed-factor", type=POSITIVE_FLOAT, default=0.5, show_default=True,
    help="franky's relative dynamics factor for the move to the start and the playback.",
)  # fmt: skip
@click.option(
    "--playback", type=click.Choice(["references", "waypoints"]), default="references",
    show_default=True,
    help="references: the plan streamed each 1 ms as the reference of franky's joint "
    "impedance tracking controller; waypoints: a waypoint motion every 10 ms with the plan's "
    "velocities (franky times the moves between them).",
)  # fmt: skip
@click.option(
    "--press", is_flag=True,
    help="Add the planned contact torque -J^T F (drawing.csv's tau_contact) to each "
    "reference as feed-forward, so that the pen pushes on the board with the planned force "
    "(references playback only). Without a board there, the arm gives way by its compliance.",
)  # fmt: skip
@click.option(
    "--allow-infeasible", is_flag=True,
    help="Run a drawing its planner found infeasible (written with draw --allow-infeasible). "
    "The robot's own position and rate limits are still checked.",
)  # fmt: skip
@IGNORE_REALTIME_KERNEL
@click.option(
    "--resume", is_flag=True,
    help="Go on where the last run stopped (its journal, execute.journal.json): a checked "
    "move to above where the ink stopped, --resume-overlap back along the stroke, down "
    "onto it, and on to the end; refused if the drawing changed since.",
)  # fmt: skip
@click.option(
    "--resume-overlap", type=NONNEGATIVE_FLOAT, default=2.0, show_default=True,
    help="How far back along the stroke a resume starts [mm].",
)  # fmt: skip
@click.option("--from-stroke", type=click.IntRange(0), help="Start at this stroke (0 first).")
@click.option(
    "--force-control", is_flag=True,
    help="Run the pen-force law (simulate's) on the arm: touch down where the board is, "
    "push the planned force from the external force the arm estimates, lift from it.",
)  # fmt: skip
@click.option(
    "--dry-run", type=POSITIVE_FLOAT, metavar="HEIGHT",
    help="Rehearse: the whole drawing with the pen HEIGHT [m] above the board (the plan "
    "raised along the normal and checked again); nothing presses, no journal is kept.",
)  # fmt: skip
@board_file_option(
    "Where the board is (board.json from 'pandapen locate'): a drawing planned on "
    "another board, further than the file's uncertainty or turned, is refused."
)
@click.option("--yes", is_flag=True, help="Do not ask for confirmation before moving.")
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")
def execute(**options: Any) -> None:
    """Run OUT_DIR's drawing (from draw, at its 1 kHz default) on a Franka arm through franky.

    Refuses, before connecting, a drawing planned for the other arm, outside its limits
    (an FR3's velocity limits at each position included), not sampled at 1 kHz, or found
    infeasible by its planner; connects, reads the robot's state, and asks before moving
    (unless --yes). Moves to the start with a jerk-limited joint motion (planned around
    what is in the way when a straight one collides; lifting off the board first when the
    pen is on it), plays the trajectory cycle by cycle (or as waypoints), records
    OUT_DIR/executed.csv (executed-2.csv... after it; t, q1..q7 measured, q1_cmd..q7_cmd
    commanded, tau1..tau7 measured) and reports the command and the measured joints
    against the plan, and where the pen tip went along the board's
    normal while it pressed. A reflex, a lost connection or Ctrl-C stops the arm; the
    recording so far is kept. Needs the robot extra: pip install 'pandapen[robot]'.
    """
    from pandapen_cli.execute import run_execute
    from pandapen_cli.output import emit

    emit(run_execute(options), options["as_json"])


place.params = [*[param for param in draw.params if param.name in PLACE_SHARES], *place.params]


@cli.command()
@click.argument(
    "folder", required=False, type=click.Path(path_type=Path, file_okay=False, exists=True)
)
@click.option("--host", required=True, help="The robot's address (FCI), or a franky-sim server.")
@click.option(
    "--area", type=PAIR,
    help="Width and height of the area to probe around the board origin [m]; a drawing "
    "folder's drawing by default, else 0.15,0.1.",
)  # fmt: skip
@click.option(
    "--points",
    type=click.IntRange(3, 9),
    default=5,
    show_default=True,
    help="Points to probe: four near the area's corners and its centre by default.",
)
@click.option(
    "--band", type=click.FloatRange(1.0, 50.0), default=15.0, show_default=True, metavar="MM",
    help="How far either side of the guessed board to look for it [mm].",
)  # fmt: skip
@click.option(
    "--probe-speed", type=click.FloatRange(1.0, 20.0), default=8.0, show_default=True,
    metavar="MM/S", help="The speed the pen comes down at [mm/s].",
)  # fmt: skip
@click.option(
    "--threshold", type=click.FloatRange(0.5, 20.0), default=3.0, show_default=True,
    metavar="N", help="A push this much above the one at the hover pose is the board [N].",
)  # fmt: skip
@click.option(
    "--max-force", type=click.FloatRange(1.0, 50.0), default=10.0, show_default=True,
    metavar="N", help="A probe pushing more than this is stopped and refused [N].",
)  # fmt: skip
@click.option(
    "--speed-factor", type=click.FloatRange(0.0, 1.0, min_open=True), default=0.2,
    show_default=True, help="Share of the joint limits of the moves between the probes.",
)  # fmt: skip
@click.option(
    "--guide", is_flag=True,
    help="By hand, for an arm in guiding mode: move the pen's tip onto each point and press "
    "Enter; nothing moves by itself.",
)  # fmt: skip
@IGNORE_REALTIME_KERNEL
@click.option("--yes", is_flag=True, help="Do not ask for confirmation before moving.")
@click.option(
    "--out", type=OutputPath(path_type=Path),
    help="Folder for board.json [default: FOLDER, else out].",
)  # fmt: skip
@click.option("--json", "as_json", is_flag=True, help="Print one JSON object on stdout.")
def locate(**options: Any) -> None:
    """Find the board by touch: probe it, fit its plane, write board.json.

    From a rough board (draw's --board-* options, or the drawing FOLDER it is for), the arm
    moves, checked, to a hover pose above each of --points points spread over the
    drawing's area, comes down the board's normal at --probe-speed until it feels the
    board (the push on the pen from the measured joint torques, tau - g(q) through J^T,
    against its value at the hover pose), and goes back up. The points make the board's
    plane (least squares): each point's residual, the offset and tilt from the guess, and
    board.json, which --board FILE reads. Refuses (exit 3) when no board is felt within
    --band, a push passes --max-force or rises too fast, or the points are not on one
    plane (a point more than 1 mm from it). Asks before moving (unless --yes). Needs the
    robot extra: pip install 'pandapen[robot]'.
    """
    from pandapen_cli.locate import run_locate
    from pandapen_cli.output import emit

    emit(run_locate(options), options["as_json"])


LOCATE_SHARES = (
    "board_file", "board_origin", "board_normal", "board_up", "board_points", "board_size",
    "pen_length", "robot", "floor_z",
)  # fmt: skip
"""The options ``locate`` takes from ``draw``: the guessed board, the pen and the arm."""
locate.params = [
    *locate.params[:1],
    *[p for p in draw.params if p.name in LOCATE_SHARES],
    *locate.params[1:],
]


@cli.command()
@click.option(
    "--host", default="127.0.0.1", show_default=True,
    help="The interface the page listens on. Another than loopback serves the page only at "
    "an address with a token, printed at start.",
)  # fmt: skip
@click.option("--port", type=click.IntRange(0, 65535), default=8080, show_default=True)
@click.option(
    "--robot-host", metavar="HOST", help="The robot's address (FCI), shown in the page's Robot tab."
)
@click.option(
    "--out", type=OutputPath(path_type=Path), default=Path("studio-drawings"), show_default=True,
    help="Folder for the drawing folders the page writes (one per drawing).",
)  # fmt: skip
@IGNORE_REALTIME_KERNEL
def studio(**options: Any) -> None:
    """Serve the studio: a web page to place, preview, plan and run a drawing.

    Open the address it prints in a browser: the arm and the board in 3-D (drag the
    board's handle to move and turn it), a drawing from text or an uploaded SVG, Plan (the
    verdict, what binds, what works nearby), a preview played with its ink, and the run on
    the robot at --robot-host, which asks before every motion; Stop is always on the page.
    Listens on 127.0.0.1 unless --host says otherwise. Ctrl-C stops the arm and the server.
    Needs the studio extra: pip install 'pandapen[studio]' (and the robot extra to run).
    """
    from pandapen_cli.studio import run_studio

    run_studio(options)


studio.params = [*studio.params, *[p for p in draw.params if p.name == "robot"]]


def main() -> None:
    """Console-script entry point: SIGTERM cleans up like Ctrl-C; numpy stays quiet."""
    import signal
    import warnings

    signal.signal(signal.SIGTERM, _terminate)
    warnings.simplefilter("ignore", RuntimeWarning)  # non-finite results are refused instead
    cli(prog_name="pandapen")
