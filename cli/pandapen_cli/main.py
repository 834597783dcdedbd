"""``pandapen`` commands: parse options, call the library, report, map errors to exit codes.

Exit codes: 0 success; 1 the task failed (tracking, output); 2 bad input.
The library is imported inside the commands so that ``pandapen --help`` stays fast.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any, TypeVar

import click

from pandapen_cli.params import NONNEGATIVE_FLOAT, POSITIVE_FLOAT, POSITIVE_INT, VECTOR3

__all__ = ["cli", "main"]

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2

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
            from pandapen.errors import InvalidParameterError, PandapenError

            if not isinstance(exc, PandapenError):
                raise
            code = EXIT_BAD_INPUT if isinstance(exc, InvalidParameterError) else EXIT_FAILED
            _fail(f"pandapen: {exc}", code)
        if standalone_mode:
            sys.exit(result if isinstance(result, int) else 0)
        return result


def _fail(message: str, code: int) -> None:
    click.echo(f"error: {message}", err=True)
    sys.exit(code)


def _circle_options(
    default_period_s: float, *, geometry: bool = True, pen_mass: bool = True
) -> Callable[[F], F]:
    """Options shared by the commands that trace a circle.

    ``--model`` and ``--pen-mass`` are left out where they do not apply.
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
                default=Path("out"),
                show_default=True,
                help="Folder for the CSV and PNG files.",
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
@click.option(
    "--force",
    type=VECTOR3,
    default="-5,0,0",
    show_default=True,
    help="Force fx,fy,fz the board applies to the pen, world axes [N].",
)
@click.option(
    "--moment",
    type=VECTOR3,
    default="0,0,0",
    show_default=True,
    help="Moment mx,my,mz the board applies to the pen, about the tip [Nm].",
)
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
@_circle_options(default_period_s=5.0, geometry=False, pen_mass=False)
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
