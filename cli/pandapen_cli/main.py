"""``pandapen`` commands: parse options, call the library, report, map errors to exit codes.

Exit codes: 0 success; 1 the task failed (tracking, output); 2 bad input; 3 the motion
is infeasible on a real Panda (``check``, or no feasible ``--start auto``).
The library is imported inside the commands so that ``pandapen --help`` stays fast.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar

import click

from pandapen_cli.params import NONNEGATIVE_FLOAT, POSITIVE_FLOAT, POSITIVE_INT, START, VECTOR3

__all__ = ["cli", "main"]

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_INFEASIBLE = 3

F = TypeVar("F", bound=Callable[..., Any])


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
        """Run the command line; exit with pandapen's exit codes."""
        try:
            result = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click.UsageError as exc:
            where = exc.ctx.command_path if exc.ctx else "pandapen"
            _fail(f"{where}: {exc.format_message()} (see '{where} --help')", EXIT_BAD_INPUT)
        except click.ClickException as exc:
            _fail(f"pandapen: {exc.format_message()}", exc.exit_code)
        except click.Abort:
            _fail("pandapen: aborted", EXIT_FAILED)
        except Exception as exc:
            from pandapen.errors import InfeasibleError, InvalidParameterError, PandapenError

            if not isinstance(exc, PandapenError):
                raise
            code = EXIT_FAILED
            if isinstance(exc, InvalidParameterError):
                code = EXIT_BAD_INPUT
            elif isinstance(exc, InfeasibleError):
                code = EXIT_INFEASIBLE
            _fail(f"pandapen: {exc}", code)
        if standalone_mode:
            sys.exit(result if isinstance(result, int) else 0)
        return result


def _fail(message: str, code: int) -> None:
    click.echo(f"error: {message}", err=True)
    sys.exit(code)


def _circle_options(
    default_period_s: float,
    *,
    geometry: bool = True,
    pen_mass: bool = True,
    start: bool = True,
    out: Path | None = Path("out"),
) -> Callable[[F], F]:
    """Options shared by the commands that trace a circle.

    ``--model``, ``--pen-mass`` and ``--start`` are left out where they do not apply;
    ``out=None`` makes ``--out`` optional (no files unless it is given).
    """

    def decorate(command: F) -> F:
        options = [
            click.option(
                "--radius",
                type=POSITIVE_FLOAT,
                default=0.1,
                show_default=True,
                help="Circle radius [m].",
            ),
            click.option(
                "--period",
                type=POSITIVE_FLOAT,
                default=default_period_s,
                show_default=True,
                help="Time to draw the circle [s].",
            ),
            click.option(
                "--steps",
                type=POSITIVE_INT,
                default=1000,
                show_default=True,
                help="Integration steps N (N + 1 samples, dt = period / N).",
            ),
            geometry
            and click.option(
                "--model",
                "geometry",
                type=click.Choice(["urdf", "seed-dh"]),
                default="urdf",
                show_default=True,
                help="Arm geometry: the real Panda's URDF, or the seed's rounded D-H table "
                "(massless; its joint angles in the seed's convention).",
            ),
            click.option(
                "--timing",
                type=click.Choice(["constant", "smooth"]),
                default="constant",
                show_default=True,
                help="Time law of the angle on the circle: the seed's constant speed (the pen "
                "starts and stops abruptly), or a rest-to-rest quintic (zero velocity and "
                "acceleration at both ends).",
            ),
            start
            and click.option(
                "--start",
                type=START,
                default="seed",
                show_default=True,
                help="Start configuration: the seed's pose; auto, a search for one that puts "
                "the pen at the same S and keeps the circle inside the joint limits; or seven "
                "joint angles q1,...,q7 [rad] (URDF convention; q3 is locked at its value).",
            ),
            start
            and click.option(
                "--free-joint3",
                is_flag=True,
                help="Track with all seven joints (joint 3 free from its start value), the "
                "redundancy resolved within the position and velocity limits (saturation in "
                "the null space).",
            ),
            click.option(
                "--open-loop",
                is_flag=True,
                help="Integrate q' = J^-1 x' without pose feedback, as the seed does.",
            ),
            click.option(
                "--pen-length",
                type=POSITIVE_FLOAT,
                default=0.1,
                show_default=True,
                help="Pen length beyond the flange [m].",
            ),
            pen_mass
            and click.option(
                "--pen-mass",
                type=NONNEGATIVE_FLOAT,
                default=0.0,
                show_default=True,
                help="Pen mass [kg], a uniform rod on the flange axis.",
            ),
            click.option(
                "--out",
                type=click.Path(path_type=Path),
                default=out,
                show_default=out is not None,
                help="Folder for the CSV and PNG files."
                if out is not None
                else "Folder for feasibility.png (no files without it).",
            ),
            click.option("--no-plot", is_flag=True, help="Write the CSV only, no PNG."),
            click.option(
                "--json",
                "as_json",
                is_flag=True,
                help="Print one JSON object on stdout instead of a summary.",
            ),
        ]
        for option in reversed(options):
            if option:
                command = option(command)
        return command

    return decorate


def _wrench_options(command: F) -> F:
    """``--force`` and ``--moment``: the wrench the board applies to the pen."""
    command = click.option(
        "--moment",
        type=VECTOR3,
        default="0,0,0",
        show_default=True,
        help="Moment mx,my,mz the board applies to the pen, about the tip [Nm].",
    )(command)
    return click.option(
        "--force",
        type=VECTOR3,
        default="-5,0,0",
        show_default=True,
        help="Force fx,fy,fz the board applies to the pen, world axes [N].",
    )(command)


@click.group(cls=_Group, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="pandapen")
def cli() -> None:
    """Kinematics and statics of a Franka Emika Panda drawing a circle with a pen.

    The Panda has joint 3 locked at 0 and a pen on its flange; it starts at the seed's
    pose q(0) = [0, 0, 0, pi/2, 0, pi, 0] (D-H convention), which is
    [0, 0, 0, -pi/2, 0, pi, 0] in the URDF's. The circle lies in the vertical board
    plane x = S_x through the start point S, which is the circle's top. World frame:
    the robot's base, z up, x towards the board. Units: m, s, rad, N, Nm.
    """


@cli.command()
@_circle_options(default_period_s=5.0)
@click.option(
    "--animate",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Also write a self-contained HTML page that plays the arm drawing (needs the viz "
    "extra: pip install 'pandapen[viz]').",
)
@click.option(
    "--snapshot",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Also write a PNG of the arm at a few instants with the ink trail.",
)
def trace(**options: Any) -> None:
    """Trace the circle by resolved rate; write trace.csv and trace.png.

    Joint velocities come from the inverse of the square 6x6 pen-tip Jacobian in world
    axes at the tip. Joint position and velocity limits are checked along the path: a
    violation is a warning on stderr and a field in the JSON, not an error.
    """
    from pandapen_cli.output import emit
    from pandapen_cli.report import run_trace

    emit(run_trace(options), options["as_json"])


@cli.command()
@_circle_options(default_period_s=200.0)
@_wrench_options
def torques(**options: Any) -> None:
    """Quasi-static joint torques tau = g(q) - J^T F along the circle; write torques.*.

    F is the wrench the board applies to the pen, at the tip, in world axes: pressing
    the pen on the board (+x) makes the board push back with F = (-5, 0, 0) N. tau is
    what the motors apply; it balances gravity g(q) and the contact wrench (from
    M q'' + C q' + g = tau + J^T F with q' = q'' = 0). The default period is the seed's
    200 s, slow enough for the quasi-static assumption.
    """
    from pandapen_cli.output import emit
    from pandapen_cli.report import run_torques

    emit(run_torques(options), options["as_json"])


@cli.command()
@_circle_options(default_period_s=5.0, out=None)
@_wrench_options
@click.option(
    "--slowdown-condition",
    type=POSITIVE_FLOAT,
    default=17.0,
    show_default=True,
    help="Jacobian condition number where a servo controller starts slowing down.",
)
@click.option(
    "--halt-condition",
    type=POSITIVE_FLOAT,
    default=30.0,
    show_default=True,
    help="Jacobian condition number where it halts (beyond it: infeasible).",
)
def check(**options: Any) -> int:
    """Could a real Panda draw this circle? Every limit along the motion; exit 3 if not.

    A per-joint table of the position range used and the peak speed, acceleration, jerk
    and torque (full dynamics, with the board's wrench) against the Panda's limits
    (URDF; Franka's published acceleration and jerk limits), the Jacobian's smallest
    singular value and condition number against a slow-down and a halt band, and the
    first time each limit is broken. The motion starts and ends at rest. Exit 0 when
    everything holds, 3 when it does not.
    """
    from pandapen_cli.check import run_check
    from pandapen_cli.output import emit
    from pandapen_cli.report import build_trace

    model, trace, note = build_trace(options)
    job = run_check(model, trace, options)
    if note:
        job.summary.insert(1, f"  start: {note}")
        job.payload["start_choice"] = note
    emit(job, options["as_json"])
    return 0 if job.payload["feasible"] else EXIT_INFEASIBLE


@cli.command()
@_circle_options(default_period_s=5.0, geometry=False, pen_mass=False, start=False)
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


def main() -> None:
    """Console-script entry point."""
    cli(prog_name="pandapen")
