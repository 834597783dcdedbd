"""One entry from a task to a checked Plan: a drawing on a board, or the seed's circle."""

from __future__ import annotations

from typing import Any

from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InvalidParameterError
from pandapen.path.circle_spec import CircleSpec
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.planning.circle_plan import plan_circle
from pandapen.planning.drawing_plan import plan_drawing
from pandapen.planning.result import Plan

__all__ = ["plan"]


def plan(
    task: Drawing | CircleSpec,
    board: Board | None = None,
    timing: StrokeTiming | None = None,
    **options: Any,
) -> Plan:
    """Plan a task: its start, its model and tracker, its time law; checked on demand.

    Args:
        task: A ``Drawing`` (strokes in board coordinates) or the seed's circle
            (``CircleSpec``: radius, period, steps, timing).
        board: For a drawing, the board it goes on (the seed's by default).
        timing: For a drawing, its lift, speeds, time law and rate.
        **options: The task's own options: ``plan_drawing``'s for a drawing (``start``,
            ``robot``, ``pen_force_N``, ...), ``plan_circle``'s for the circle (``start``,
            ``closed_loop``, ``wrench``, ...).

    Returns:
        The plan: the model, the trace, how the start was chosen; ``plan.torques`` and
        ``plan.feasibility`` are computed when first read.

    Raises:
        InvalidParameterError: If the task is neither, or a drawing's options are given
            for the circle.
        InfeasibleError: If no start keeps the task inside the limits.
        TrackingError: If the path cannot be followed.
    """
    if isinstance(task, Drawing):
        return plan_drawing(task, board, timing, **options)
    if isinstance(task, CircleSpec):
        if board is not None or timing is not None:
            raise InvalidParameterError(
                "board", "given for the circle", "none: the circle's board is the plane x = S_x"
            )
        return plan_circle(task, **options)
    raise InvalidParameterError("task", type(task).__name__, "a Drawing or a CircleSpec")
