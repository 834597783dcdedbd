"""The options the commands share: the circle, the model, the start, the outputs, the wrench."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import click

from pandapen_cli.params import (
    FINITE_FLOAT,
    NONNEGATIVE_FLOAT,
    POSITIVE_FLOAT,
    POSITIVE_INT,
    START,
    VECTOR3,
    OutputPath,
)

__all__ = [
    "IGNORE_REALTIME_KERNEL",
    "board_file_option",
    "circle_options",
    "condition_options",
    "drawing_condition_options",
    "wrench_options",
]

F = TypeVar("F", bound=Callable[..., Any])

IGNORE_REALTIME_KERNEL = click.option(
    "--ignore-realtime-kernel", is_flag=True,
    help="Connect without a real-time kernel (libfranka's RealtimeConfig.Ignore): for a "
    "simulated robot (franky-sim) or a trial. Off by default: libfranka then refuses a "
    "machine whose kernel cannot keep its 1 kHz loop, where missed cycles stop a real arm.",
)  # fmt: skip
"""``--ignore-realtime-kernel``, for every command that connects to a robot."""


def board_file_option(help_text: str) -> Callable[[F], F]:
    """``--board FILE``: a board file (board.json from ``locate``), as each command uses it."""
    return click.option(
        "--board", "board_file", type=click.Path(dir_okay=False, exists=True, path_type=Path),
        metavar="FILE", help=help_text,
    )  # fmt: skip


def circle_options(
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
                type=click.Choice(["constant", "smooth", "optimal"]),
                default="constant",
                show_default=True,
                help="Time law of the angle on the circle: the seed's constant speed (the pen "
                "starts and stops abruptly), a rest-to-rest quintic (zero velocity and "
                "acceleration at both ends), or the fastest within the joint velocity, "
                "acceleration and torque limits times --speed-factor (TOPP-RA, jerk bounded; "
                "--period and --steps are then the law's: sampled at 1 kHz).",
            ),
            click.option(
                "--speed-factor",
                type=POSITIVE_FLOAT,
                default=0.5,
                show_default=True,
                help="With --timing optimal: scale of every joint velocity, acceleration and "
                "jerk limit, 0 < k <= 1; below 1 for a first run on a real arm.",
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
                "--robot",
                type=click.Choice(["panda", "fr3"]),
                default="panda",
                show_default=True,
                help="The arm: the Panda, or the Franka Research 3 (the Panda's kinematics, "
                "its own published limits).",
            ),
            click.option(
                "--floor-z",
                type=FINITE_FLOAT,
                default=0.0,
                show_default=True,
                help="Height of the floor the robot stands on [m]: no link but the base and "
                "no part of the pen may go below it.",
            ),
            click.option(
                "--out",
                type=OutputPath(path_type=Path),
                default=out,
                show_default=out is not None,
                help="Folder for the output files (tables and figures)."
                if out is not None
                else "Folder for feasibility.png (no files without it).",
            ),
            click.option("--no-plot", is_flag=True, help="Write no figures (PNG)."),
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


def wrench_options(command: F) -> F:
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


def condition_options(command: F) -> F:
    """``--slowdown-condition`` and ``--halt-condition``: the conditioning bands."""
    command = click.option(
        "--halt-condition",
        type=POSITIVE_FLOAT,
        default=30.0,
        show_default=True,
        help="Jacobian condition number where it halts (beyond it: infeasible). A joint "
        "trajectory played back is not servoed in Cartesian space: raise it to accept "
        "starts whose conditioning a servo controller would refuse.",
    )(command)
    return click.option(
        "--slowdown-condition",
        type=POSITIVE_FLOAT,
        default=17.0,
        show_default=True,
        help="Jacobian condition number where a servo controller starts slowing down.",
    )(command)


def drawing_condition_options(command: F) -> F:
    """``--slowdown-condition`` and ``--halt-condition`` for a drawing, whose measure differs.

    Unset, they are the drawing's defaults: on the task Jacobian's scale-free condition
    number with seven joints, the seed's 17 and 30 with ``--lock-joint3``.
    """
    command = click.option(
        "--halt-condition",
        type=POSITIVE_FLOAT,
        default=None,
        help="Condition number where the drawing halts (beyond it: infeasible): by default "
        "100 on the seven-joint task's scale-free condition number (the tip's velocity and "
        "the pen's tilt, the angular rows times 0.2 m), 30 on the 6x6 Jacobian's with "
        "--lock-joint3.",
    )(command)
    return click.option(
        "--slowdown-condition",
        type=POSITIVE_FLOAT,
        default=None,
        help="Condition number where the drawing slows down: by default 40 (seven joints) "
        "or 17 (--lock-joint3).",
    )(command)
