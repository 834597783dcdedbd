"""``pandapen place``'s options and command: draw's drawing, timing and arm options, a region."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from pandapen_cli.draw_command import draw
from pandapen_cli.params import (
    POSITIVE_FLOAT,
    RANGE,
    OutputPath,
    given,
)

__all__ = ["PLACE_SHARES", "place"]


PLACE_SHARES = (
    "board_file", "svg", "text", "font", "width", "height", "size", "rotate", "fills", "pen_width",
    "min_length", "hatch_spacing", "hatch_angle", "crosshatch", "no_occlusion", "solid_dashes",
    "svg_text", "pause_between_layers", "split_every", "board_size", "lift", "hop", "touch_band",
    "touch_speed", "pen_speed", "corner_tolerance", "travel_speed", "pen_force", "rate", "timing",
    "speed_factor", "pen_length", "pen_mass", "floor_z", "robot", "from_q", "hover",
    "slowdown_condition", "halt_condition", "jobs", "scheduler",
)  # fmt: skip
"""The options ``place`` takes from ``draw``: the drawing, its timing, the pen and arm."""


@click.command()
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


place.params = [*[param for param in draw.params if param.name in PLACE_SHARES], *place.params]
