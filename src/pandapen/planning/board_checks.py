"""Before a drawing is planned: on its board, in reach, not too long, the board facing the arm."""

from __future__ import annotations

import numpy as np

from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InfeasibleError, InvalidParameterError, TrackingError
from pandapen.path.pen_path import PenPath
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.robot.model import PenModel
from pandapen.tracking.checks import check_reach

__all__ = [
    "MILLIMETRE_LOOKING_M",
    "SHOULDER_IN_WORLD",
    "check_length",
    "check_on_board",
    "check_path_reach",
    "facing_away",
]

SHOULDER_IN_WORLD = np.array([0.0, 0.0, 0.333])
"""Joint 2's axis on the base's vertical: where a board's normal should point [m]."""
MILLIMETRE_LOOKING_M = 5.0
"""A board this far from the base was given in millimetres, most likely [m]."""


def check_on_board(board: Board, drawing: Drawing) -> None:
    """Refuse a drawing whose ink would leave the board's plate, naming both sizes."""
    u0, v0, u1, v1 = drawing.bounds()
    width, height = board.size_m
    if max(-u0, u1) > 0.5 * width + 1e-9 or max(-v0, v1) > 0.5 * height + 1e-9:
        raise InvalidParameterError(
            "drawing",
            f"{(u1 - u0) * 1e3:.1f} x {(v1 - v0) * 1e3:.1f} mm",
            f"a drawing within the board's {width * 1e3:.0f} x {height * 1e3:.0f} mm "
            "(a smaller drawing, or the board's true size)",
        )


def facing_away(board: Board, error: InfeasibleError) -> InfeasibleError:
    """``error``, saying the board's normal faces away when that is why nothing reaches."""
    towards = float(board.normal_in_world @ (SHOULDER_IN_WORLD - board.origin_in_world))
    if towards >= 0.0 or " 0 configurations" not in str(error):
        return error
    shown = ",".join(f"{v:.3g}" for v in -board.normal_in_world)
    return InfeasibleError(
        f"{error}; the board's normal points away from the robot (a board's normal points "
        f"from the board towards the arm): flip it ({shown}), or touch the board's points "
        "in the other order"
    )


def check_path_reach(model: PenModel, path: PenPath) -> None:
    """Refuse a drawing whose path leaves the arm's reach, naming the first point."""
    try:
        check_reach(model, path)
    except TrackingError as exc:
        uv, height = path.board.to_board(path.position_in_world[exc.sample])
        origin = path.board.origin_in_world
        units = ""
        if np.abs(origin).max() > MILLIMETRE_LOOKING_M:
            units = (
                f" (board coordinates are in metres: {','.join(f'{v:g}' for v in origin)} "
                "looks like millimetres)"
            )
        raise InfeasibleError(
            f"the drawing is out of reach: the point (u, v) = ({uv[0] * 1e3:.1f}, "
            f"{uv[1] * 1e3:.1f}) mm on the board ({height * 1e3:.1f} mm above it): "
            f"{exc.reason}{units}"
        ) from None


def check_length(board: Board, drawing: Drawing, timing: StrokeTiming, force: float) -> None:
    """Refuse at once a drawing whose path is sure to be longer than ``MAX_SAMPLES``.

    At constant speed the estimate is the least a plan takes (``path.estimate``), so a
    drawing it puts beyond the bound is refused before minutes of planning.

    Raises:
        InvalidParameterError: If it is.
    """
    from pandapen._validation import MAX_SAMPLES
    from pandapen.path.estimate import estimate_duration

    if timing.law != "constant":  # the time-optimal law may be faster than the estimate
        return
    least_s = estimate_duration(board, drawing, timing, pen_force_N=force).duration_s
    if least_s * timing.rate_hz > MAX_SAMPLES:
        raise InvalidParameterError(
            "drawing",
            f"at least {least_s:.0f} s at {timing.rate_hz:g} Hz",
            f"a path of at most {MAX_SAMPLES} samples (a shorter drawing, a lower rate, a "
            "faster pen, sparser hatching)",
        )
