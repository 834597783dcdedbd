"""``pandapen locate``: find the board by touch (or by hand) and write board.json."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click
import numpy as np

import pandapen as pp
from pandapen_cli.output import Job, fmt
from pandapen_cli.params import given

__all__ = ["run_locate"]

DEFAULT_AREA_M = (0.15, 0.1)
"""The area probed without a drawing folder [m]."""


def _guess(options: dict[str, Any]) -> tuple[pp.Board, tuple[float, float], Path, str]:
    """The guessed board, the drawing's area on it, where board.json goes, the arm."""
    from pandapen_cli.draw_options import board_from_options

    folder = options["folder"]
    if folder is None:
        board, _ = board_from_options(options)
        area = options["area"] or DEFAULT_AREA_M
        out = options["out"] or Path("out")
        return board, (float(area[0]), float(area[1])), out, options["robot"] or "panda"
    from pandapen.io import board_from_metadata

    path = folder / "drawing.json"
    try:
        metadata = json.loads(path.read_text())
        found = board_from_metadata(metadata["board"])
        strokes = [np.asarray(s, dtype=np.float64) for s in metadata["strokes"]]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise pp.InvalidParameterError("FOLDER", str(folder), f"a drawing folder ({exc})") from None
    if found is None:
        raise pp.InvalidParameterError("FOLDER", str(folder), "a drawing folder with its board")
    board = found
    ink = np.vstack(strokes) if strokes else np.zeros((1, 2))
    area = options["area"] or tuple(float(v) for v in np.ptp(ink, axis=0))
    robot = options["robot"] if given("robot") else str(metadata.get("robot", "panda"))
    return board, (max(area[0], 0.02), max(area[1], 0.02)), options["out"] or folder, robot


def run_locate(options: dict[str, Any]) -> Job:
    """Probe the board, fit its plane, write board.json, summarise.

    An error leaves without the frames that hold the robot (franky's connection closes
    when its ``Robot`` goes; a traceback kept would keep the arm's only connection open).
    """
    try:
        return _run_locate(options)
    except pp.PandapenError as error:
        raise error.with_traceback(None) from None


def _run_locate(options: dict[str, Any]) -> Job:
    """``run_locate``'s work."""
    from pandapen.io import OutputSet, board_file_text
    from pandapen.run import connect
    from pandapen.touch import ProbeSettings, fit_board, locate_board, probe_points

    guess, area, out, robot_name = _guess(options)
    settings = ProbeSettings(
        count=options["points"],
        band_m=options["band"] * 1e-3,
        speed_m_s=options["probe_speed"] * 1e-3,
        threshold_N=options["threshold"],
        max_force_N=options["max_force"],
        speed_factor=options["speed_factor"],
    )
    model = pp.load_model(options["pen_length"], 0.0, {}, robot=robot_name)
    target = out / "board.json"
    if target.exists() and not target.is_file():
        raise pp.OutputError(target, "it is not a regular file")
    robot = connect(
        options["host"], options["speed_factor"],
        ignore_realtime_kernel=options["ignore_realtime_kernel"],
    )  # fmt: skip
    points = probe_points(guess, area, settings.count)
    if options["guide"]:
        felt = _guided(robot, model, guess, points)
        record = fit_board(felt, guess, source="guided")
        location = None
    else:
        question = (
            f"the arm at {options['host']}: probe {settings.count} points over "
            f"{area[0] * 1e3:.0f} x {area[1] * 1e3:.0f} mm of the board near "
            f"{fmt(guess.origin_in_world)} m, each from {settings.hover_m * 1e3:.0f} mm above "
            f"it down to {settings.band_m * 1e3:.0f} mm beyond it at "
            f"{settings.speed_m_s * 1e3:g} mm/s?"
        )
        if not options["yes"] and not click.confirm(question, default=False, err=True):
            return Job({"moved": False, "files": []}, ["nothing moved"])
        location = locate_board(robot, model, guess, area, settings, floor_z_m=options["floor_z"])
        record = location.record
    with OutputSet() as outputs:
        outputs.stage(target).write_text(board_file_text(record))
        files = outputs.commit()
    board = record.board
    offset, tilt = record.offset_m or 0.0, record.tilt_deg or 0.0
    lines = [
        f"{record.source} board from {len(record.points_in_world)} points: origin "
        f"{fmt(board.origin_in_world, 4)} m, normal {fmt(board.normal_in_world, 4)}",
        f"  from the guess: {offset * 1e3:+.2f} mm along its normal (towards the robot), "
        f"tilted {tilt:.2f} deg",
        "  residuals from the plane: "
        + ", ".join(f"{r * 1e3:+.3f}" for r in record.residuals_m)
        + f" mm; uncertainty {record.uncertainty_m * 1e3:g} mm",
    ]
    payload: dict[str, Any] = {**record.as_dict(), "files": [str(f) for f in files]}
    if location is not None:
        payload["probes"] = [
            {
                "along_m": list(f.along_m),
                "point_in_world": [float(v) for v in f.point_in_world],
                "height_m": f.height_m,
                "peak_force_N": f.peak_force_N,
                "robot_force_N": f.robot_force_N,
            }
            for f in location.felt
        ]
        payload["max_force_N"] = location.max_force_N
        lines.append(
            f"  largest push while probing {location.max_force_N:.1f} N (from the joint "
            "torques, tau - g(q) through J^T); the robot's own estimate at each contact: "
            + ", ".join(f"{f.robot_force_N:.1f}" for f in location.felt)
            + " N"
        )
    lines += [
        f"  draw on it: pandapen draw ... --board {target}",
        "  wrote " + ", ".join(str(f) for f in files),
    ]
    return Job(payload, lines)


def _guided(robot: Any, model: pp.PenModel, guess: pp.Board, points: Any) -> Any:
    """The points the user moves the pen onto (the arm in guiding mode), Enter for each."""
    felt = []
    for index, (u, v) in enumerate(points):
        click.prompt(
            f"move the pen's tip onto the board near ({u * 1e3:.0f}, {v * 1e3:.0f}) mm from "
            f"its origin (point {index + 1} of {len(points)}), then press Enter",
            default="", show_default=False, err=True,
        )  # fmt: skip
        felt.append(model.pen_tip_pose(np.asarray(robot.state.q))[0])
    return np.array(felt)
