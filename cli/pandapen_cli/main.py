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
    board_file_option,
    circle_options,
    condition_options,
    wrench_options,
)
from pandapen_cli.params import (
    FINITE_FLOAT,
    POSITIVE_FLOAT,
    OutputPath,
    given,
    refuse_together,
)
from pandapen_cli.place_command import place
from pandapen_cli.robot_commands import execute, locate, studio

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
cli.add_command(execute)
cli.add_command(locate)
cli.add_command(studio)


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


def main() -> None:
    """Console-script entry point: SIGTERM cleans up like Ctrl-C; numpy stays quiet."""
    import signal
    import warnings

    signal.signal(signal.SIGTERM, _terminate)
    warnings.simplefilter("ignore", RuntimeWarning)  # non-finite results are refused instead
    cli(prog_name="pandapen")
