"""``place``: the placement map of a region, and the nearest board that works.

``place`` screens every candidate of a region (``placement.screen``), plans the most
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
from pandapen.path.drawing_path import StrokeTiming
from pandapen.planning.placement import Candidate, PlacementRegion, PlacementRow, candidates
from pandapen.planning.sweep import run_jobs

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
    found = candidates(region)
    if not found:
        raise InvalidParameterError("region", "no candidate", "a region of one board at least")
    tell = progress or (lambda stage, done, total: None)
    screened = run_jobs(
        [("screen", drawing, c, timing, options) for c in found],
        workers=jobs,
        scheduler=scheduler,
        progress=lambda done, total: tell("screening", done, total),
    )
    ranked = sorted((r for r in screened if r.screened), key=lambda r: r.rank, reverse=True)
    chosen = [r.candidate for r in ranked[:full]]
    planned = run_jobs(
        [("plan", drawing, c, timing, options) for c in chosen],
        workers=jobs,
        scheduler=scheduler,
        progress=lambda done, total: tell("planning", done, total),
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
    """Small changes of a board, with their size (metres, or 0.2 m per 45 deg)."""
    origin, normal, up = board.origin_in_world, board.normal_in_world, board.up_in_world
    out: list[tuple[float, Board, str]] = []
    for distance in (0.05, 0.1, 0.15):
        for sign, word in ((-1.0, "further"), (1.0, "nearer")):
            moved = origin + sign * distance * normal
            out.append((distance, Board(moved, normal, up, board.size_m),
                        f"move it {distance:.2f} m {word} (along its normal), to origin "
                        f"{_xyz(moved)}"))  # fmt: skip
        for sign, word in ((1.0, "higher"), (-1.0, "lower")):
            moved = origin + sign * distance * up
            out.append((distance, Board(moved, normal, up, board.size_m),
                        f"move it {distance:.2f} m {word} (along its up), to origin "
                        f"{_xyz(moved)}"))  # fmt: skip
    for degrees in (15.0, -15.0, 30.0, -30.0):
        angle = math.radians(degrees)
        # A turn about the board's right axis: the normal towards the up axis.
        turned_normal = math.cos(angle) * normal + math.sin(angle) * up
        turned_up = -math.sin(angle) * normal + math.cos(angle) * up
        tilted = Board(origin, turned_normal, turned_up, board.size_m)
        way = "its face up" if degrees > 0 else "its face down"
        words = f"tilt it {abs(degrees):.0f} deg ({way}), normal {_xyz(turned_normal, 3)}"
        out.append((0.2 * abs(degrees) / 45.0, tilted, words))
    return sorted(out, key=lambda item: item[0])


def _xyz(vector: np.ndarray, digits: int = 2) -> str:
    return ",".join(f"{v:.{digits}f}" for v in vector)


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

    The changes (``_changes``: along the normal, along the up axis, tilts) are screened,
    and the screened ones planned fully in the order of their size, at most
    ``max_plans``; the first that holds every limit is returned.
    """
    timing = StrokeTiming() if timing is None else timing
    changes = _changes(board)
    tried = []
    for k, (_, changed, _) in enumerate(changes):
        x, y, z = (float(v) for v in changed.origin_in_world)
        tried.append(Candidate(k, (x, y, z), 0.0, changed))
    screened = run_jobs([("screen", drawing, c, timing, options) for c in tried], workers=jobs)
    hopeful = [row for row in screened if row.screened and row.traced]
    for row in hopeful[:max_plans]:
        (planned,) = run_jobs([("plan", drawing, row.candidate, timing, options)], workers=1)
        if planned.feasible:
            _, changed, words = changes[row.candidate.index]
            return BoardChange(changed, words, planned)
    return None
