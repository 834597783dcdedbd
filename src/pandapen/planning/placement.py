"""Where should the board go: every candidate screened cheaply, the best planned fully.

A placement region is a grid of board origins (x, y, z ranges and a step) and of tilts,
for one kind of board: ``vertical`` (its normal horizontal, towards the robot's base, the
drawing's up vertical), ``table`` (lying flat, its normal up, the drawing's up pointing
away from the robot) or ``free`` (any tilt between the two: 0 deg is vertical, 90 deg
flat). A tilt turns a board about its right axis, its normal towards the sky.

Each candidate is screened cheaply, the best planned fully (``placement_screen``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray, positive_float
from pandapen.drawing.board import Board
from pandapen.errors import InvalidParameterError

__all__ = [
    "BOARD_KINDS",
    "Candidate",
    "PlacementRegion",
    "PlacementRow",
    "board_at",
    "candidates",
]

BOARD_KINDS = ("vertical", "table", "free")
"""The kinds of board a region holds."""


@dataclass(frozen=True)
class PlacementRegion:
    """The boards to consider.

    Attributes:
        kind: ``"vertical"``, ``"table"`` or ``"free"``.
        x_m, y_m, z_m: Ranges (low, high) of the board's origin [m]; low == high for one.
        step_m: Grid step of the origins [m].
        tilt_deg: Range of tilts [deg] (0 vertical, 90 flat); (0, 0) for a vertical
            board, (90, 90) for a table, unless given.
        tilt_step_deg: Grid step of the tilts [deg].
        size_m: The boards' width and height [m].
        on_board: A board whose plane is fixed (one located by touch): the candidates are
            the drawing's places on it, its origin moved along its right and up on the
            grid of ``step_m`` with the drawing kept inside it; ``kind``, the ranges and
            the tilts are then not used.
    """

    kind: str = "vertical"
    x_m: tuple[float, float] = (0.4, 0.8)
    y_m: tuple[float, float] = (0.0, 0.0)
    z_m: tuple[float, float] = (0.1, 0.8)
    step_m: float = 0.05
    tilt_deg: tuple[float, float] | None = None
    tilt_step_deg: float = 15.0
    size_m: tuple[float, float] = (0.6, 0.4)
    on_board: Board | None = None

    def __post_init__(self) -> None:
        if self.kind not in BOARD_KINDS:
            raise InvalidParameterError("kind", self.kind, " or ".join(BOARD_KINDS))
        positive_float("step", self.step_m)
        positive_float("tilt_step", self.tilt_step_deg)
        for name, (low, high) in (("x", self.x_m), ("y", self.y_m), ("z", self.z_m)):
            if not (math.isfinite(low) and math.isfinite(high) and low <= high):
                raise InvalidParameterError(name, f"{low}:{high}", "LOW:HIGH, LOW <= HIGH [m]")
        low, high = self.tilts_range
        if not (-90.0 <= low <= high <= 90.0):
            raise InvalidParameterError("tilt", f"{low}:{high}", "-90 <= LOW <= HIGH <= 90 [deg]")

    @property
    def tilts_range(self) -> tuple[float, float]:
        """The tilt range [deg]: given, or the kind's."""
        if self.tilt_deg is not None:
            return self.tilt_deg
        return {"vertical": (0.0, 0.0), "table": (90.0, 90.0), "free": (0.0, 90.0)}[self.kind]


@dataclass(frozen=True)
class Candidate:
    """One board to try: its place in the grid and the board itself."""

    index: int
    origin_in_world: tuple[float, float, float]
    tilt_deg: float
    board: Board


@dataclass(frozen=True)
class PlacementRow:
    """What a candidate gave.

    Attributes:
        candidate: The board tried.
        screened: Whether it passed the screening (the pen reaches the drawing's corners).
        reason: Why it did not, why the coarse trace failed, or the first limit the full
            plan broke ("" otherwise).
        worst_margin_rad: The smallest distance to a position limit seen [rad] (NaN if
            the screening stopped before).
        planned: Whether it was planned fully.
        feasible: Whether the full plan holds every limit (None when not planned).
        first_limit: The kind of the first limit the plan broke, or None.
        duration_s: The drawing's time, planned [s] (None when not planned).
        traced: Whether one coarse trace from a screened start followed the drawing.
    """

    candidate: Candidate
    screened: bool
    reason: str
    worst_margin_rad: float
    planned: bool = False
    feasible: bool | None = None
    first_limit: str | None = None
    duration_s: float | None = None
    traced: bool = False

    @property
    def rank(self) -> tuple[bool, bool, float]:
        """How promising it is: screened, traced, then its worst margin."""
        margin = self.worst_margin_rad if math.isfinite(self.worst_margin_rad) else -math.inf
        return (self.screened, self.traced, margin)


def _span(low: float, high: float, step: float) -> FloatArray:
    count = max(math.floor((high - low) / step + 1e-9), 0) + 1
    return np.asarray(low + step * np.arange(count), dtype=np.float64)


def board_at(
    origin_in_world: Sequence[float], tilt_deg: float, size_m: Sequence[float] = (0.6, 0.4)
) -> Board:
    """A board at an origin, facing the robot's base, tilted by ``tilt_deg`` [deg].

    At 0 deg it is vertical, its normal horizontal towards the base's axis, the drawing's
    up vertical; at 90 deg it lies flat, its normal up, the drawing's up away from the
    robot. Right above the base (no horizontal direction to face) it faces -x.
    """
    origin = np.asarray(origin_in_world, dtype=np.float64)
    towards = -np.array([origin[0], origin[1], 0.0])
    towards = (
        towards / np.linalg.norm(towards)
        if np.linalg.norm(towards) > 1e-9
        else np.array([-1.0, 0, 0])
    )
    tilt = math.radians(tilt_deg)
    normal = math.cos(tilt) * towards + math.sin(tilt) * np.array([0.0, 0.0, 1.0])
    up = -math.sin(tilt) * towards + math.cos(tilt) * np.array([0.0, 0.0, 1.0])
    return Board(origin, normal, up, size_m)


def candidates(
    region: PlacementRegion, drawing_size_m: Sequence[float] = (0.0, 0.0)
) -> list[Candidate]:
    """Every board of the region, tilts innermost, then z, y and x.

    On a fixed board (``region.on_board``): the drawing (``drawing_size_m``, width and
    height [m]) at every grid point of the board where it stays inside, up innermost.
    """
    if region.on_board is not None:
        return _places_on(region.on_board, region.step_m, drawing_size_m)
    found: list[Candidate] = []
    low, high = region.tilts_range
    for x in _span(*region.x_m, region.step_m):
        for y in _span(*region.y_m, region.step_m):
            for z in _span(*region.z_m, region.step_m):
                for tilt in _span(low, high, region.tilt_step_deg):
                    origin = (float(x), float(y), float(z))
                    board = board_at(origin, float(tilt), region.size_m)
                    found.append(Candidate(len(found), origin, float(tilt), board))
    return found


def _places_on(board: Board, step_m: float, drawing_size_m: Sequence[float]) -> list[Candidate]:
    """The drawing's places on a fixed board: its origin moved in its plane (``candidates``).

    Each candidate board is centred on the drawing's place, and as large as it takes to
    cover the whole fixed board from there (the arm's clearance is checked against all of
    it, and a little more).
    """
    width, height = board.size_m
    tilt = math.degrees(math.asin(max(-1.0, min(1.0, float(board.normal_in_world[2])))))
    found: list[Candidate] = []
    for u in _centred_span(0.5 * (width - float(drawing_size_m[0])), step_m):
        for v in _centred_span(0.5 * (height - float(drawing_size_m[1])), step_m):
            origin = board.origin_in_world + u * board.right_in_world + v * board.up_in_world
            size = (width + 2.0 * abs(u), height + 2.0 * abs(v))
            moved = Board(origin, board.normal_in_world, board.up_in_world, size)
            xyz = (float(origin[0]), float(origin[1]), float(origin[2]))
            found.append(Candidate(len(found), xyz, tilt, moved))
    return found


def _centred_span(reach: float, step: float) -> FloatArray:
    """Offsets -reach..reach on a grid of ``step`` through 0 (0 alone when reach <= 0)."""
    if reach <= 0.0:
        return np.zeros(1)
    half = math.floor(reach / step + 1e-9)
    return np.asarray(step * np.arange(-half, half + 1), dtype=np.float64)
