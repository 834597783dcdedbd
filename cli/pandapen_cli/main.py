"""``pandapen`` commands: parse options, call the library, report, map errors to exit codes.

Exit codes: 0 success; 1 the task failed (tracking, output); 2 bad input; 3 the motion
is infeasible on a real Panda (``check``, or no feasible ``--start auto``); 4 a robot or a
Dask scheduler could not be reached (``execute``, ``place --scheduler``).
The library is imported inside the commands so that ``pandapen --help`` stays fast.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import click

from pandapen_cli.draw_command import draw
from pandapen_cli.exit_codes import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_INFEASIBLE, EXIT_NO_ROBOT
from pandapen_cli.options import (
    IGNORE_REALTIME_KERNEL,
    board_file_option,
    circle_options,
    condition_options,
    wrench_options,
)
from pandapen_cli.params import (
    FINITE_FLOAT,
    NONNEGATIVE_FLOAT,
    PAIR,
    POSITIVE_FLOAT,
    OutputPath,
    given,
    refuse_together,
)
from pandapen_cli.place_command import place

__all__ = ["cli", "main"]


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


cli.add_command(draw)
cli.add_command(place)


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

    OUT_DIR holds the samples and drawing.json from 'pandapen draw' (at its 1 kHz default).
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
    help="Add the planned contact torque -J^T F (the samples' tau_contact) to each "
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
