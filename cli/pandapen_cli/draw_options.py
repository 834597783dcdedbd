"""``draw``'s options as the library's values: the board, the drawing, its timing, the plan.

``place`` and ``locate`` read the same options the same way.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import pandapen as pp
from pandapen_cli.params import given

__all__ = [
    "board_from_options",
    "drawing_from_options",
    "plan_from_options",
    "plan_options",
    "timing_from_options",
    "within_reach",
]


DEFAULT_BOARD_SIZE_M = (0.6, 0.4)
"""The board's size when neither --board-size nor touched points give it [m]."""

MAX_REACH_M = 2.0
"""No board point is farther from the base than this [m] (a Franka arm reaches 0.855 m)."""


def board_from_options(options: dict[str, Any]) -> tuple[pp.Board, pp.BoardFit | None]:
    """The board of ``--board-points``, or of ``--board-origin/normal/up``."""
    size = options["board_size"]
    if options.get("board_file") is not None:
        from pandapen.io import read_board_file

        given = [
            name for name in ("board_points", "board_origin", "board_normal", "board_up")
            if options[name] is not None
        ]  # fmt: skip
        if given:
            raise pp.InvalidParameterError(
                "--board", "with --" + given[0].replace("_", "-"), "one or the other"
            )
        board = read_board_file(options["board_file"]).board
        if size is not None:
            board = pp.Board(board.origin_in_world, board.normal_in_world, board.up_in_world, size)
        return board, None
    if options["board_points"] is not None:
        given = [name for name in ("board_origin", "board_normal", "board_up") if options[name]]
        if given:
            raise pp.InvalidParameterError(
                "--board-points", "with --" + given[0].replace("_", "-"), "one or the other"
            )
        for point in options["board_points"]:
            within_reach("--board-points", point)
        fit = pp.board_from_points(options["board_points"], size)
        return fit.board, fit
    defaults = pp.Board()
    if options["board_origin"] is not None:
        within_reach("--board-origin", options["board_origin"])
    board = pp.Board(
        options["board_origin"] or defaults.origin_in_world,
        options["board_normal"] or defaults.normal_in_world,
        options["board_up"] or defaults.up_in_world,
        size or DEFAULT_BOARD_SIZE_M,
    )
    return board, None


def within_reach(option: str, point_m: Any) -> None:
    """Refuse a point no Franka arm could reach as bad input (often millimetres for metres).

    Raises:
        InvalidParameterError: If the point is farther than ``MAX_REACH_M`` from the base.
    """
    point = np.asarray(point_m, dtype=np.float64)
    if float(np.linalg.norm(point)) <= MAX_REACH_M:
        return
    hint = " (these look like millimetres: give metres)" if np.abs(point).max() > 10.0 else ""
    shown = ",".join(f"{v:g}" for v in point)
    raise pp.InvalidParameterError(
        option, shown, f"a point within {MAX_REACH_M:g} m of the robot's base [m]{hint}"
    )


def drawing_from_options(options: dict[str, Any]) -> pp.Drawing:
    """The SVG's or the text's drawing, placed as the options ask."""
    place = {
        "width_m": options["width"],
        "height_m": options["height"],
        "rotate_deg": options["rotate"],
    }
    if (options["svg"] is None) == (options["text"] is None):
        raise pp.InvalidParameterError(
            "drawing", "both or neither", "an SVG file or --text TEXT, one of them"
        )
    layers = bool(options.get("pause_between_layers"))
    size = options.get("size", "fit")
    given = options.get("min_length")
    shortest = {} if given is None else {"min_length_m": given * 1e-3}
    if options["text"] is not None:
        if size != "fit":
            raise pp.InvalidParameterError("--size", size, "fit for --text (text has no page)")
        drawing = pp.text_drawing(options["text"], font=options["font"], **shortest, **place)
    elif Path(options["svg"]).suffix.lower() in pp.PICTURE_SUFFIXES:
        if size != "fit":
            raise pp.InvalidParameterError("--size", size, "fit for a picture (it has no page)")
        spacing = options.get("hatch_spacing")
        drawing = pp.picture_drawing(
            options["svg"], pen_width_m=options.get("pen_width", 0.5) * 1e-3,
            line_spacing_m=None if spacing is None else spacing * 1e-3, **place,
        )  # fmt: skip
    else:
        spacing = options.get("hatch_spacing")
        drawing = pp.svg_drawing(
            options["svg"], fills=options.get("fills", "hatch"), by_layer=layers, size=size,
            pen_width_m=options.get("pen_width", 0.5) * 1e-3,
            hatch_spacing_m=None if spacing is None else spacing * 1e-3,
            hatch_angle_deg=options.get("hatch_angle", 45.0),
            crosshatch=bool(options.get("crosshatch")),
            occlusion=not options.get("no_occlusion"), dashes=not options.get("solid_dashes"),
            text=options.get("svg_text", "hershey"),
            **shortest, **place,
        )  # fmt: skip
    drawing = pp.with_pauses(
        drawing, between_layers=layers, split_every_m=options.get("split_every")
    )
    if layers and len(drawing.layers) < 2:
        note = "--pause-between-layers: the drawing has one layer, no pen change"
        drawing = dataclasses.replace(drawing, notes=(*drawing.notes, note))
    return drawing


def _lock(value: str | None) -> float | str | None:
    """``--lock-joint3``'s value: None, the search, or an angle [rad]."""
    if value is None or value == "search":
        return value
    try:
        return float(value)
    except ValueError:
        raise pp.InvalidParameterError(
            "--lock-joint3", value, "an angle [rad], or no value for the search"
        ) from None


def plan_from_options(
    options: dict[str, Any], progress: Callable[[str], None] | None = None
) -> tuple[pp.Plan, pp.BoardFit | None]:
    """The drawing's plan, as ``draw``'s options ask for it (``progress``: each stage)."""
    board, fit = board_from_options(options)
    drawing = drawing_from_options(options)
    plan = pp.plan(
        drawing,
        board,
        timing_from_options(options),
        start=options["start"],
        lock_joint3=_lock(options["lock_joint3"]),
        free_joint3=options["free_joint3"] or options["lock_joint3"] is None,
        progress=progress,
        jobs=options["jobs"],
        scheduler=options["scheduler"],
        **plan_options(options),
    )
    return plan, fit


def timing_from_options(options: dict[str, Any]) -> pp.StrokeTiming:
    """The drawing's lift, speeds, corners, rate and time law, as the options ask."""
    return pp.StrokeTiming(
        lift_m=options["lift"],
        pen_speed_m_s=options["pen_speed"],
        travel_speed_m_s=options["travel_speed"],
        corner_tolerance_m=options["corner_tolerance"] * 1e-3,
        rate_hz=options["rate"],
        law=options["timing"],
        speed_factor=options["speed_factor"],
        touch_band_m=_touch_band_m(options),
        touch_speed_m_s=options["touch_speed"] * 1e-3,
        hop_m=options["hop"] * 1e-3,
    )


def _touch_band_m(options: dict[str, Any]) -> float:
    """--touch-band, or a board file's uncertainty when that is not given [m]."""
    if options.get("board_file") is not None and not given("touch_band"):
        from pandapen.io import read_board_file

        return read_board_file(options["board_file"]).uncertainty_m
    return float(options["touch_band"]) * 1e-3


def plan_options(options: dict[str, Any]) -> dict[str, Any]:
    """``plan_drawing``'s pen, arm and move options, as the options ask."""
    return {
        "pen_force_N": options["pen_force"],
        "pen_length_m": options["pen_length"],
        "pen_mass_kg": options["pen_mass"],
        "floor_z_m": options["floor_z"],
        "robot": options["robot"],
        "slowdown_condition": options["slowdown_condition"],
        "halt_condition": options["halt_condition"],
        "from_rad": options["from_q"],
        "hover_m": options["hover"],
    }
