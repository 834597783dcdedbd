"""The commands that run on an arm: ``execute``, ``locate`` (the board by touch), ``studio``.

Their options and help; each command's work is in its own module (``execute.py``,
``locate.py``, ``studio.py``), which imports the library.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from pandapen_cli.draw_command import draw
from pandapen_cli.options import IGNORE_REALTIME_KERNEL, board_file_option
from pandapen_cli.params import NONNEGATIVE_FLOAT, PAIR, POSITIVE_FLOAT, OutputPath

__all__ = ["execute", "locate", "studio"]


@click.command()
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


@click.command()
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


@click.command()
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
