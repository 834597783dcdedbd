"""A planned drawing as the folder ``simulate``, ``execute`` and ``check`` read.

drawing.parquet (or drawing.csv, ``sample_table``) is the drawing's samples
(``export.drawing_table``), approach.csv and retreat.csv the checked moves to its start
from the rest pose and from its end back (``t``, ``q1..q7``, ``x, y, z``: the pen tip),
drawing.json what it was planned for and the planner's verdict, with the samples' file
named. The files are staged on an ``OutputSet`` and appear together.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError
from pandapen.io.export import drawing_table, write_csv
from pandapen.io.outputs import OutputSet
from pandapen.io.payloads import feasibility_payload, listed, move_payload
from pandapen.io.sample_table import SAMPLE_TABLES, table_format, write_samples
from pandapen.path.drawing_path import drawing_path, pause_samples, segments
from pandapen.planning.approach import Move
from pandapen.planning.result import Plan
from pandapen.robot.model import PenModel

__all__ = [
    "DRAWING_FILES",
    "drawing_metadata",
    "move_table",
    "stage_drawing_folder",
    "write_drawing_folder",
]

DRAWING_FILES = ("drawing.json", "approach.csv", "retreat.csv")
"""The files of a drawing folder besides its samples' (``SAMPLE_TABLES``) and figures."""


def move_table(model: PenModel, move: Move) -> tuple[list[str], FloatArray]:
    """A move as a table: ``t`` [s], ``q1..q7`` [rad], ``x, y, z`` (the pen tip) [m]."""
    header = ["t", *[f"q{j}" for j in range(1, 8)], "x", "y", "z"]
    return header, np.column_stack([move.t_s, move.q_rad, model.pen_tip_positions(move.q_rad)])


def _touch(plan: Plan) -> dict[str, Any]:
    """The soft landing: its band and speed, and what it costs of the drawing's time."""
    from pandapen.path.drawing_path import segments

    timing, path = plan.timing, plan.path
    if timing is None or plan.drawing is None or path.piece is None:
        return {}
    pieces = segments(plan.board, plan.drawing, timing)
    touches = [i for i, piece in enumerate(pieces) if piece.touch]
    search = timing.touch_search_samples if touches else 0
    return {
        "touch_band_m": timing.touch_band_m,
        "touch_speed_m_s": timing.touch_speed_m_s,
        "touch_downs": len(touches),
        "touch_down_s": float(np.isin(path.piece, touches).sum() - search) / timing.rate_hz,
        "touch_search_s": search / timing.rate_hz,
    }


def drawing_metadata(plan: Plan, *, fit_residual_m: float | None = None) -> dict[str, Any]:
    """What drawing.json holds: the drawing, the board, the pen, the arm, the verdicts.

    Raises:
        InvalidParameterError: If the plan is not a drawing's.
    """
    drawing, timing = plan.drawing, plan.timing
    if drawing is None or timing is None:
        raise InvalidParameterError("plan", "the circle's", "a drawing's plan")
    requested = plan.requested or timing
    trace, report, board, model = plan.trace, plan.feasibility, plan.board, plan.model
    constant = drawing_path(board, drawing, dataclasses.replace(requested, law="constant"))
    optimal = plan.optimal
    positions = {v.joint for v in report.violations if v.quantity == "position"}
    return {
        "source": drawing.source,
        "strokes": [s.tolist() for s in drawing.strokes],
        "stroke_count": len(drawing.strokes),
        "duration_s": plan.path.duration_s,
        "rate_hz": timing.rate_hz,
        "timing": timing.law,
        "constant_duration_s": constant.duration_s,
        "speed_factor": timing.speed_factor if optimal is not None else None,
        "speed_factor_requested": requested.speed_factor if optimal is not None else None,
        "stroke_duration_s": None if optimal is None else optimal.stroke_duration_s,
        "toppra_stroke_duration_s": None if optimal is None else optimal.toppra_duration_s,
        "travel_duration_s": None if optimal is None else optimal.travel_duration_s,
        "corner_tolerance_m": timing.corner_tolerance_m,
        "pauses": _pauses(plan),
        "binding_limits": None if plan.binding is None else plan.binding.as_dict(),
        "ink_length_m": drawing.ink_length_m(),
        "travel_length_m": drawing.travel_length_m(),
        "max_position_error_m": trace.max_position_error_m,
        "max_orientation_error_rad": trace.max_orientation_error_rad,
        "board": {
            "origin": listed(board.origin_in_world),
            "normal": listed(board.normal_in_world),
            "up": listed(board.up_in_world),
            "right": listed(board.right_in_world),
            "size": list(board.size_m),
            "fit_residual_m": fit_residual_m,
        },
        "pen_force_N": plan.pen_force_N,
        "lift_m": timing.lift_m,
        "hop_m": timing.hop_m,
        **_touch(plan),
        "q_start": listed(trace.q_rad[0]),
        "start_choice": None if plan.start is None else plan.start.reason,
        "within_joint_limits": not positions,
        "joint_limit_violations": sorted(positions),
        "feasibility": feasibility_payload(report),
        "feasible": plan.feasible,
        "first_failure": plan.first_failure,
        "approach": move_payload(plan.approach, _rest(plan.approach, 0)),
        "retreat": move_payload(plan.retreat, _rest(plan.retreat, -1)),
        "pen_length_m": model.pen_length_m,
        "pen_mass_kg": model.pen_mass_kg,
        "model": model.geometry,
        "floor_z_m": plan.floor_z_m,
        "robot": model.robot,
    }


def _pauses(plan: Plan) -> list[dict[str, Any]]:
    """The drawing's pauses with the samples where the pen rests for them."""
    drawing, timing = plan.drawing, plan.timing
    if drawing is None or timing is None or not drawing.pauses:
        return []
    samples = pause_samples(plan.path, segments(plan.board, drawing, timing))
    return [
        {
            "sample": sample,
            "before_stroke": pause.before_stroke,
            "reason": pause.reason,
            "layer": {
                "number": pause.layer.number,
                "name": pause.layer.name,
                "colours": list(pause.layer.colours),
            },
            "ink_before_m": pause.ink_before_m,
            "text": pause.describe(),
        }
        for sample, pause in zip(samples, drawing.pauses, strict=True)
    ]


def _rest(move: Move | None, index: int) -> FloatArray | None:
    return None if move is None else move.q_rad[index]


def stage_drawing_folder(
    plan: Plan,
    outputs: OutputSet,
    folder: Path | str,
    *,
    metadata: dict[str, Any] | None = None,
    table: str = "auto",
) -> tuple[list[str], FloatArray]:
    """Stage the samples, drawing.json and the moves' tables of ``plan`` in ``folder``.

    Args:
        plan: A drawing's plan.
        outputs: The run's output set (committed by the caller with the run's other files).
        folder: The drawing folder.
        metadata: drawing.json's content (``drawing_metadata(plan)`` by default).
        table: The samples' format, one of ``sample_table.TABLE_FORMATS``.

    Returns:
        The samples' header and table.

    Raises:
        InvalidParameterError: If the format is unknown or cannot be written here.
    """
    where = Path(folder)
    name = SAMPLE_TABLES[table_format(table)]
    torques = plan.feasibility.torques if plan.feasibility.torques is not None else plan.torques
    header, samples = drawing_table(plan.trace, torques)
    write_samples(outputs.stage(where / name), header, samples)
    content = drawing_metadata(plan) if metadata is None else metadata
    outputs.stage(where / "drawing.json").write_text(
        json.dumps({**content, "sample_table": name, "sample_columns": header}, indent=2) + "\n"
    )
    for move in plan.moves:
        write_csv(outputs.stage(where / f"{move.name}.csv"), *move_table(plan.model, move))
    return header, samples


def write_drawing_folder(plan: Plan, folder: Path | str, table: str = "auto") -> list[Path]:
    """Write a drawing's plan as a folder ``simulate``, ``execute`` and ``check`` read.

    Args:
        plan: A drawing's plan.
        folder: The drawing folder.
        table: The samples' format, one of ``sample_table.TABLE_FORMATS``.

    Returns:
        The files written, which appear together.
    """
    from pandapen.io.outputs import prepare_output_dir

    where = prepare_output_dir(folder)
    with OutputSet() as outputs:
        stage_drawing_folder(plan, outputs, where, table=table)
        return outputs.commit()
