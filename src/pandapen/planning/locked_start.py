"""A drawing's start with joint 3 locked, the seed's way: ``plan_drawing(lock_joint3=...)``.

The search over joint-3 lock values, inverse-kinematics branches and pen rolls with the
square 6 x 6 tracker (``start_search.find_path_start``), or a user's start refined onto
the pen's first pose.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import numpy as np

from pandapen._validation import FloatArray, finite_vector
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InfeasibleError, InvalidParameterError
from pandapen.path.drawing_path import drawing_path
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.planning.board_checks import facing_away
from pandapen.planning.start_search import StartChoice, find_path_start
from pandapen.robot.loading import load_model
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.start import START_TOLERANCE_M, START_TOLERANCE_RAD, solve_start

__all__ = ["DEFAULT_ROLLS_RAD", "SCREENING_RATE_HZ", "given_drawing_start", "locked_start"]

DEFAULT_ROLLS_RAD = (0.0, 0.5 * math.pi, math.pi, -0.5 * math.pi)
"""Pen rolls about its own axis the locked start search tries for a drawing [rad]."""

SCREENING_RATE_HZ = 25.0
"""Sample rate of the coarse drawing paths the start search traces [Hz]."""


def locked_start(
    board: Board,
    drawing: Drawing,
    timing: StrokeTiming,
    lock_values_rad: Sequence[float],
    rolls_rad: Sequence[float],
    arm: tuple[float, float, str, str],
    halt: float,
) -> tuple[PenModel, FloatArray, float, StartChoice]:
    """The start search with joint 3 locked at one of ``lock_values_rad``.

    Args:
        board: The board.
        drawing: The drawing.
        timing: Its timing (searched on the constant law, at most 200 Hz).
        lock_values_rad: Joint-3 values to try [rad].
        rolls_rad: Pen rolls to try [rad].
        arm: Pen length [m], pen mass [kg], geometry and robot.
        halt: The halt band (starts below it are preferred).

    Returns:
        The model locked where the start has it, the start, its roll and the choice.

    Raises:
        InfeasibleError: If no start keeps the drawing inside the limits.
    """
    pen_length_m, pen_mass_kg, geometry, robot = arm
    search = dataclasses.replace(timing, law="constant", rate_hz=min(timing.rate_hz, 200.0))
    screening = dataclasses.replace(search, rate_hz=SCREENING_RATE_HZ)
    rolls = [float(r) for r in rolls_rad]
    try:
        model, choice = find_path_start(
            [drawing_path(board, drawing, search, roll) for roll in rolls],
            [drawing_path(board, drawing, screening, roll) for roll in rolls],
            what="the drawing",
            pose="above the first stroke pointing into the board",
            guesses_per_lock=4,
            lock_values_rad=[float(v) for v in lock_values_rad],
            pen_length_m=pen_length_m,
            pen_mass_kg=pen_mass_kg,
            geometry=geometry,
            robot=robot,
            halt_condition=halt,
        )
    except InfeasibleError as error:
        raise facing_away(board, error) from None
    return model, choice.q_rad, rolls[choice.path_index], choice


def given_drawing_start(
    start: Sequence[float],
    board: Board,
    drawing: Drawing,
    timing: StrokeTiming,
    pen: tuple[float, float],
    geometry: str,
    robot: str,
) -> tuple[PenModel, FloatArray, float]:
    """A user's start: the pen above the first stroke pointing into the board, any roll."""
    q = finite_vector("start", start, len(JOINT_NAMES))
    q3 = float(q[JOINT_NAMES.index("q3")])
    model = load_model(pen[0], pen[1], {"q3": q3}, geometry, robot=robot)
    position, rotation = model.pen_tip_pose(q)
    start_point = board.to_world(drawing.strokes[0][0], timing.lift_m)
    # The pen's roll is whatever q gives: the angle of its x axis from the board's up.
    roll = math.atan2(
        float(rotation[:, 0] @ board.right_in_world), float(rotation[:, 0] @ board.up_in_world)
    )
    distance = float(np.linalg.norm(position - start_point))
    tilt = float(np.arccos(np.clip(-rotation[:, 2] @ board.normal_in_world, -1.0, 1.0)))
    refined = None
    if distance <= START_TOLERANCE_M and tilt <= START_TOLERANCE_RAD:
        refined = solve_start(model, q, start_point, board.pen_rotation(roll))
    if refined is None:
        raise InvalidParameterError(
            "--start",
            ",".join(f"{v:g}" for v in q),
            f"a configuration with the pen tip {timing.lift_m * 1e3:g} mm above the first "
            f"stroke at ({', '.join(f'{v:.4f}' for v in start_point)}) m, pointing into the "
            f"board; this one puts it {distance:.3g} m away, {tilt:.3g} rad off the normal",
        )
    return model, refined, roll
