"""Where a seven-joint drawing may start: configurations with the pen at its first point.

With the pen's roll free and seven joints, the configurations that put the pen above the
first stroke, pointing into the board, form a family two numbers wide: the pen's roll
about its axis and the arm's self-motion. ``start_candidates`` samples both: rolls in
steps of 45 degrees, and the self-motion by solving the pose with joint 3 held at values
across its range, from several guesses (every inverse-kinematics branch it finds);
``wider_start_candidates`` solves all seven joints from many random guesses, for a
drawing none of those can draw.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.path.pen_path import PenPath
from pandapen.robot.loading import load_model
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.start import solve_starts

__all__ = ["ROLLS_RAD", "start_candidates", "wider_start_candidates"]

ROLLS_RAD = tuple(math.radians(d) for d in range(0, 360, 45))
"""Pen rolls about its axis the search starts from [rad]."""
LOCK_VALUES_RAD = tuple(float(v) for v in np.linspace(-2.7, 2.7, 10))
"""Joint-3 values that sample the arm's self-motion [rad]."""
GUESSES = 3
"""Random inverse-kinematics guesses per roll and joint-3 value, besides the rest pose."""
WIDER_GUESSES = 25
"""Random guesses per roll, all seven joints solved, when no sampled start holds."""


def start_candidates(
    model: PenModel,
    board: Board,
    path: PenPath,
    rolls_rad: Sequence[float],
    rest: FloatArray | None,
    seed: int,
) -> list[tuple[FloatArray, float]]:
    """Distinct configurations that put the pen at the path's first point, each roll."""
    rng = np.random.default_rng(seed)
    q3 = JOINT_NAMES.index("q3")
    found: list[tuple[FloatArray, float]] = []
    position = path.position_in_world[0]
    for value in LOCK_VALUES_RAD:
        locked = load_model(
            model.pen_length_m, model.pen_mass_kg, {"q3": value}, model.geometry, robot=model.robot
        )
        guesses = [locked.seed_start()] + [
            rng.uniform(locked.lower_limits_rad, locked.upper_limits_rad) for _ in range(GUESSES)
        ]
        if rest is not None:
            guesses.insert(0, rest.copy())
        for guess in guesses:
            guess[q3] = value
        pairs = [(roll, guess) for roll in rolls_rad for guess in guesses]
        rotations = [board.pen_rotation(roll) for roll, _ in pairs]
        solved = solve_starts(locked, [g for _, g in pairs], position, rotations)
        for (roll, _), q in zip(pairs, solved, strict=True):
            if q is None or any(np.abs(q - other).max() < 1e-3 for other, _ in found):
                continue
            found.append((q, float(roll)))
    return found


def wider_start_candidates(
    model: PenModel,
    board: Board,
    path: PenPath,
    rolls_rad: Sequence[float],
    known: Sequence[tuple[FloatArray, float]],
    seed: int,
) -> list[tuple[FloatArray, float]]:
    """More configurations at the path's first point, the ones not among ``known``.

    All seven joints solved from random guesses (``WIDER_GUESSES`` per roll).

    Sweeping joint 3 misses branches whose joint 3 lies between its values or that its
    few guesses per value do not converge to; a drawing no sampled start can draw is
    searched again this way before it is refused.
    """
    rng = np.random.default_rng(seed + 1)
    pairs = [
        (roll, rng.uniform(model.lower_limits_rad, model.upper_limits_rad))
        for roll in rolls_rad
        for _ in range(WIDER_GUESSES)
    ]
    rotations = [board.pen_rotation(roll) for roll, _ in pairs]
    solved = solve_starts(model, [g for _, g in pairs], path.position_in_world[0], rotations)
    found: list[tuple[FloatArray, float]] = []
    for (roll, _), q in zip(pairs, solved, strict=True):
        if q is None or any(np.abs(q - other).max() < 1e-3 for other, _ in [*known, *found]):
            continue
        found.append((q, float(roll)))
    return found
