"""The pen's straight lines: along the board's normal, or wherever a move needs one.

A straight line keeps the pen's orientation and ramps its speed up and down
(``ramp_law``), tracked like the drawing. ``departure`` is a lift off the board from where
the pen is, when a stop left it on or near the board.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.path.drawing_path import ramp_law
from pandapen.path.pen_path import PenPath
from pandapen.path.segments import Segment
from pandapen.robot.model import PenModel
from pandapen.tracking.track import track

__all__ = ["departure", "normal_line", "straight_line"]

LINE_SPEED_M_S = 0.1
LINE_ACCELERATION_M_S2 = 0.5
"""The pen's cruise speed and peak acceleration along the normal line [m/s], [m/s^2]."""
CONTACT_BAND_M = 1e-3
"""A pen tip this near the board's surface, or behind it, is on it (a lift's start) [m]."""


def normal_line(
    model: PenModel, q_at_lift: FloatArray, board: Board, length_m: float, rate_hz: float
) -> FloatArray:
    """The joints as the pen goes ``length_m`` straight up the board's normal from ``q``."""
    if length_m <= 0.0:
        return q_at_lift[None, :]
    position, _ = model.pen_tip_pose(q_at_lift)
    end = position + length_m * board.normal_in_world
    return straight_line(
        model, q_at_lift, board, end, LINE_SPEED_M_S, LINE_ACCELERATION_M_S2, rate_hz
    )


def straight_line(
    model: PenModel,
    q_start_rad: FloatArray,
    board: Board,
    end_in_world: FloatArray,
    speed_m_s: float,
    acceleration_m_s2: float,
    rate_hz: float,
) -> FloatArray:
    """The joints as the pen tip goes in a straight line from where it is at ``q_start``.

    The pen keeps its orientation; the speed ramps up and down (``ramp_law``).

    Args:
        model: The model, every joint free.
        q_start_rad: The joints at the line's start [rad].
        board: The board the path is drawn near (the path's frame).
        end_in_world: The line's end [m].
        speed_m_s: Its cruise speed [m/s].
        acceleration_m_s2: Its ramps' peak acceleration [m/s^2].
        rate_hz: Sample rate [Hz].

    Returns:
        The tracked joints, (K, 7) [rad].
    """
    position, rotation = model.pen_tip_pose(q_start_rad)
    piece = Segment(np.stack([position, np.asarray(end_in_world)]), speed_m_s, False, -1)
    law = ramp_law(piece, acceleration_m_s2, rate_hz)
    point, tangent, _ = piece.at(law.s_m)
    count = len(law.s_m)
    path = PenPath(
        t_s=np.arange(count) / rate_hz,
        position_in_world=point,
        velocity_in_world=tangent * law.rate_m_s[:, None],
        acceleration_in_world=tangent * law.acceleration_m_s2[:, None],
        rotation_in_world=rotation,
        pen_down=np.zeros(count, dtype=bool),
        stroke=np.full(count, -1, dtype=np.int64),
        board=board,
        contact=np.zeros(count),
    )
    return track(model, path, q_start=q_start_rad).q_rad


def departure(
    model: PenModel, q_rad: FloatArray, board: Board, *, hover_m: float, rate_hz: float
) -> tuple[FloatArray, npt.NDArray[np.bool_]]:
    """The lift off the board from where the pen is, when it is on or near it.

    A pen nearer the board than ``hover_m`` over its plate (on it after a stop mid-stroke,
    or pressed past where the plan put its surface) first rises straight up the board's
    normal to ``hover_m``; elsewhere the move starts where the arm is.

    Returns:
        The lift's joints, (K, 7) [rad] (one sample when there is none), and which
        samples have the pen on or behind the board's planned surface (a contact the
        plan itself makes, allowed by the checks), (K,).
    """
    tip = model.pen_tip_positions(q_rad[None, :])
    uv, height = board.to_board(tip)
    width, tall = board.size_m
    over = abs(uv[0, 0]) <= 0.5 * width and abs(uv[0, 1]) <= 0.5 * tall
    if not over or float(height[0]) >= hover_m:
        return q_rad[None, :], np.zeros(1, dtype=bool)
    line = normal_line(model, q_rad, board, hover_m - float(height[0]), rate_hz)
    _, heights = board.to_board(model.pen_tip_positions(line))
    touching = heights <= CONTACT_BAND_M
    return line, np.asarray(np.maximum.accumulate(touching[::-1])[::-1], dtype=bool)
