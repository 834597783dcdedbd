"""``place``: the placement map of a region, and the nearest board that works.

``place`` screens every candidate of a region (``placement_screen.screen``), plans the most
promising ``full`` of them as ``draw`` does, and returns the table: one row a candidate.
``nearest_board`` is the search a refused drawing runs: a few changes of the asked board
(further or nearer along its normal, up or down, tilted), screened, then planned in the
order of how small the change is until one holds every limit.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InvalidParameterError
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.planning.placement import Candidate, PlacementRegion, PlacementRow, candidates
from pandapen.planning.placement_screen import evaluate
from pandapen.planning.sweep import Sweep

__all__ = ["BoardChange", "PlacementTable", "nearest_board", "place"]

DEFAULT_FULL = 6
"""How many of the best screened candidates ``place`` plans fully."""


@dataclass(frozen=True)
class PlacementTable:
    """A region's candidates, screened and the best planned.

    Attributes:
        region: The region.
        rows: One per candidate, in the region's order.
    """

    region: PlacementRegion
    rows: tuple[PlacementRow, ...]

    @property
    def best(self) -> PlacementRow | None:
        """The feasible candidate with the widest margin (the shortest drawing on a tie)."""
        feasible = [row for row in self.rows if row.feasible]
        if not feasible:
            return None
        return max(feasible, key=lambda r: (round(r.worst_margin_rad, 3), -(r.duration_s or 0)))

    @property
    def planned(self) -> int:
        """How many candidates were planned fully."""
        return sum(1 for row in self.rows if row.planned)


def place(
    drawing: Drawing,
    region: PlacementRegion,
    timing: StrokeTiming | None = None,
    *,
    full: int = DEFAULT_FULL,
    jobs: int | None = None,
    scheduler: str | None = None,
    progress: Callable[[str, int, int], None] | None = None,
    **options: Any,
) -> PlacementTable:
    """Where a drawing can go in a region: every candidate screened, the best planned.

    Args:
        drawing: The drawing, in board coordinates [m].
        region: The boards to consider.
        timing: The drawing's timing (``StrokeTiming()`` by default).
        full: How many of the best screened candidates to plan fully.
        jobs: Local processes (all cores by default).
        scheduler: A Dask scheduler's address (``tcp://HOST:PORT``) to run the jobs on.
        progress: Called with (stage, done, total).
        **options: ``plan_drawing``'s options (pen, robot, floor, rest pose, hover).

    Returns:
        The table.

    Raises:
        InvalidParameterError: If the region holds no candidate or ``full`` is negative.
    """
    timing = StrokeTiming() if timing is None else timing
    if full < 0:
        raise InvalidParameterError("full", full, "0 or more")
    found = candidates(region, drawing.size_m)
    if not found:
        raise InvalidParameterError("region", "no candidate", "a region of one board at least")
    tell = progress or (lambda stage, done, total: None)
    with Sweep(jobs, scheduler) as sweep:
        screened = sweep.map(
            evaluate,
            [("screen", drawing, c, timing, options) for c in found],
            lambda done, total: tell("screening", done, total),
        )
        ranked = sorted((r for r in screened if r.screened), key=lambda r: r.rank, reverse=True)
        planned = sweep.map(
            evaluate,
            [("plan", drawing, row, timing, options) for row in ranked[:full]],
            lambda done, total: tell("planning", done, total),
        )
    rows = list(screened)
    for row in planned:
        rows[row.candidate.index] = row
    return PlacementTable(region, tuple(rows))


@dataclass(frozen=True)
class BoardChange:
    """A change of the asked board that works, planned.

    Attributes:
        board: The changed board.
        description: The change in words (``"move it 0.05 m further, to x = 0.60"``).
        row: Its full plan's row.
    """

    board: Board
    description: str
    row: PlacementRow


def _changes(board: Board) -> list[tuple[float, Board, str]]:
    """Small changes of a board, with their size (metres; a tilt 0.2 m per 45 deg).

    Moves of 0.05 to 0.15 m along its normal, its up and its right axes; tilts of 15 to
    90 deg about its right axis (its face up or down); and a tilt of 30 deg with a move of
    0.1 m up or down.
    """
    origin, normal, up = board.origin_in_world, board.normal_in_world, board.up_in_world
    right = board.right_in_world
    out: list[tuple[float, Board, str]] = []

    def moved(offset: np.ndarray, n: np.ndarray, u: np.ndarray) -> Board:
        return Board(origin + offset, n, u, board.size_m)

    for distance in (0.05, 0.1, 0.15):
        for axis, words in (
            (normal, ("nearer", "further")),
            (up, ("higher", "lower")),
            (right, ("to its right", "to its left")),
        ):
            for sign, word in zip((1.0, -1.0), words, strict=True):
                changed = moved(sign * distance * axis, normal, up)
                out.append((distance, changed, f"move it {distance:.2f} m {word}, to origin "
                            f"{_xyz(changed.origin_in_world)}"))  # fmt: skip
    for degrees in (15.0, -15.0, 30.0, -30.0, 45.0, -45.0, 60.0, 90.0):
        n, u = _tilted(normal, up, degrees)
        way = "its face up" if degrees > 0 else "its face down"
        tilt = f"tilt it {abs(degrees):.0f} deg ({way}), normal {_xyz(n, 3)}"
        out.append((0.2 * abs(degrees) / 45.0, moved(np.zeros(3), n, u), tilt))
        if abs(degrees) == 30.0:
            for sign, word in ((1.0, "higher"), (-1.0, "lower")):
                changed = moved(sign * 0.1 * up, n, u)
                out.append((0.23, changed, f"{tilt}, and 0.10 m {word}, to origin "
                            f"{_xyz(changed.origin_in_world)}"))  # fmt: skip
    return sorted(out, key=lambda item: item[0])


def _tilted(normal: np.ndarray, up: np.ndarray, degrees: float) -> tuple[np.ndarray, np.ndarray]:
    """The normal and up axis turned about the right axis, the normal towards the up."""
    angle = math.radians(degrees)
    return (
        math.cos(angle) * normal + math.sin(angle) * up,
        -math.sin(angle) * normal + math.cos(angle) * up,
    )


def _xyz(vector: np.ndarray, digits: int = 2) -> str:
    return ",".join(f"{round(float(v), digits) + 0.0:.{digits}f}" for v in vector)  # no -0.00


WIDE_MARGIN_RAD = 0.1
"""A screened change whose worst margin is at least this is planned before the others."""


def nearest_board(
    drawing: Drawing,
    board: Board,
    timing: StrokeTiming | None = None,
    *,
    max_plans: int = 3,
    jobs: int | None = 1,
    **options: Any,
) -> BoardChange | None:
    """The smallest change of a board that makes the drawing hold every limit, or None.

    The changes (``_changes``) are screened; those whose coarse trace follows the drawing
    are planned fully, at most ``max_plans``: first those with a worst margin of at least
    ``WIDE_MARGIN_RAD``, each group in the order of the change's size. The first that holds
    every limit is returned.
    """
    timing = StrokeTiming() if timing is None else timing
    changes = _changes(board)
    tried = []
    for k, (_, changed, _) in enumerate(changes):
        x, y, z = (float(v) for v in changed.origin_in_world)
        tried.append(Candidate(k, (x, y, z), 0.0, changed))
    with Sweep(jobs) as sweep:
        screened = sweep.map(evaluate, [("screen", drawing, c, timing, options) for c in tried])
        hopeful = [row for row in screened if row.screened and row.traced]
        hopeful.sort(key=lambda row: row.worst_margin_rad < WIDE_MARGIN_RAD)  # stable: by size
        for row in hopeful[:max_plans]:
            (planned,) = sweep.map(evaluate, [("plan", drawing, row, timing, options)])
            if planned.feasible:
                _, changed, words = changes[row.candidate.index]
                return BoardChange(changed, words, planned)
    return None
