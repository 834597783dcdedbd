"""Where should the board go: every candidate screened cheaply, the best planned fully.

A placement region is a grid of board origins (x, y, z ranges and a step) and of tilts,
for one kind of board: ``vertical`` (its normal horizontal, towards the robot's base, the
drawing's up vertical), ``table`` (lying flat, its normal up, the drawing's up pointing
away from the robot) or ``free`` (any tilt between the two: 0 deg is vertical, 90 deg
flat). A tilt turns a board about its right axis, its normal towards the sky.

Each candidate is screened in a fraction of a second (``screen``): the drawing fits the
board, its path is within the arm's reach, inverse kinematics puts the pen on the
drawing's four corners and centre within the position limits (the widest margin over
four pen rolls), and one coarse seven-joint trace follows the whole drawing from its
start. The best screened candidates (by their worst margin) are then planned as ``draw``
plans them (``plan_drawing``), which says whether every limit holds and how long the
drawing takes. The jobs are small and picklable (the drawing, the board, the options): a
process pool or a Dask cluster runs them (``planning.sweep``), each worker loading its
model once.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from pandapen._validation import FloatArray, positive_float
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InvalidParameterError, PandapenError
from pandapen.path.stroke_timing import StrokeTiming

__all__ = [
    "BOARD_KINDS",
    "Candidate",
    "Job",
    "PlacementRegion",
    "PlacementRow",
    "board_at",
    "candidates",
    "evaluate",
]

BOARD_KINDS = ("vertical", "table", "free")
"""The kinds of board a region holds."""
SCREEN_ROLLS_RAD = tuple(math.radians(d) for d in (0.0, 90.0, 180.0, 270.0))
"""Pen rolls the corners are solved for."""
SCREEN_STEP_M = 0.004
"""The coarse trace's step along the drawing [m]."""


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


@functools.cache
def _models(arm: tuple[float, float, str, str]) -> Any:
    """The seven-joint model, loaded once per process."""
    from pandapen.robot.loading import load_model

    length, mass, geometry, robot = arm
    return load_model(length, mass, {}, geometry, robot=robot)


SPREAD_GUESSES = 6
"""Configurations spread over the joints' ranges the corners are also solved from."""


@functools.cache
def _spread_of(arm: tuple[float, float, str, str]) -> tuple[FloatArray, ...]:
    """``SPREAD_GUESSES`` configurations across the position ranges, the same each call."""
    seven = _models(arm)
    rng = np.random.default_rng(7)
    low, high = seven.lower_limits_rad, seven.upper_limits_rad
    middle, half = 0.5 * (low + high), 0.35 * (high - low)
    return tuple(middle + half * rng.uniform(-1.0, 1.0, (SPREAD_GUESSES, 7)))


def _spread(seven: Any) -> tuple[FloatArray, ...]:
    return _spread_of((seven.pen_length_m, seven.pen_mass_kg, seven.geometry, seven.robot))


def screen(
    drawing: Drawing, candidate: Candidate, timing: StrokeTiming, arm: tuple[float, float, str, str]
) -> PlacementRow:
    """The cheap checks of a candidate (see the module's docstring)."""
    from pandapen.path.drawing_path import geometric_path, segments
    from pandapen.planning.approach import READY_POSE_RAD
    from pandapen.planning.board_checks import check_on_board, check_path_reach
    from pandapen.tracking.start import solve_starts
    from pandapen.tracking.track import track

    board = candidate.board
    seven = _models(arm)
    try:
        check_on_board(board, drawing)
        pieces = segments(board, drawing, timing)
        check_path_reach(seven, geometric_path(board, drawing, timing, 0.0, 0.01, pieces))
    except PandapenError as error:
        return PlacementRow(candidate, False, str(error).split(":")[0], math.nan)
    u0, v0, u1, v1 = drawing.bounds()
    points = [(u0, v0), (u1, v0), (u1, v1), (u0, v1), (0.5 * (u0 + u1), 0.5 * (v0 + v1))]
    path = geometric_path(board, drawing, timing, 0.0, SCREEN_STEP_M, pieces)
    lower, upper = seven.lower_limits_rad, seven.upper_limits_rad
    fixed = [np.asarray(READY_POSE_RAD, dtype=np.float64), seven.seed_start(), *_spread(seven)]
    rotations = [board.pen_rotation(roll) for roll in SCREEN_ROLLS_RAD]
    worst, first, previous = math.inf, None, None
    # The pen's roll is free along a drawing: each point may have its own. Every roll
    # from every guess (the last point's best first) at once; the widest margin kept.
    for k, uv in enumerate([None, *points]):
        where = path.position_in_world[0] if uv is None else board.to_world(np.array(uv))
        guesses = fixed if previous is None else [previous, *fixed]
        pairs = [(g, r) for r in rotations for g in guesses]
        solved = solve_starts(seven, [g for g, _ in pairs], where, [r for _, r in pairs])
        found = [q for q in solved if q is not None]
        if not found:
            what = (
                "the first stroke"
                if uv is None
                else (f"the drawing's corner ({uv[0] * 1e3:.0f}, {uv[1] * 1e3:.0f}) mm")
            )
            return PlacementRow(candidate, False, f"the pen cannot reach {what}", math.nan)
        margins = [float(np.minimum(q - lower, upper - q).min()) for q in found]
        best_q = found[int(np.argmax(margins))]
        worst = min(worst, max(margins))
        first = best_q if k == 0 else first
        previous = best_q
    try:
        trace = track(seven, path, q_start=first, velocity_limited=False, correct=False)
    except PandapenError as error:  # one start's trace: the full search may find others
        return PlacementRow(candidate, True, f"coarse trace: {error}"[:160], worst)
    q = trace.q_rad
    along = float(np.minimum(q - seven.lower_limits_rad, seven.upper_limits_rad - q).min())
    return PlacementRow(candidate, True, "", min(worst, along), traced=True)


Job = tuple[str, Drawing, "Candidate | PlacementRow", StrokeTiming, dict[str, Any]]
"""``("screen", drawing, candidate, timing, options)``, or ``("plan", drawing, the
candidate's screened row, timing, options)``."""


def evaluate(job: Job) -> PlacementRow:
    """One job, on whichever process runs it: a candidate screened, or a screened one planned.

    The options are ``plan_drawing``'s (pen, robot, floor, rest pose, hover).
    """
    stage, drawing, subject, timing, options = job
    if isinstance(subject, Candidate):
        arm = (
            float(options.get("pen_length_m", 0.1)),
            float(options.get("pen_mass_kg", 0.0)),
            str(options.get("geometry", "urdf")),
            str(options.get("robot", "panda")),
        )
        row = screen(drawing, subject, timing, arm)
    else:
        row = subject
    if stage == "screen" or not row.screened:
        return row
    from pandapen.planning.drawing_plan import plan_drawing

    try:
        plan = plan_drawing(drawing, row.candidate.board, timing, **options)
    except PandapenError as error:
        return replace(row, reason=str(error)[:160], planned=True, feasible=False)
    q, model = plan.trace.q_rad, plan.model
    margin = float(np.minimum(q - model.lower_limits_rad, model.upper_limits_rad - q).min())
    return replace(
        row,
        reason="" if plan.feasible else str(plan.first_failure),
        worst_margin_rad=margin,
        planned=True,
        feasible=plan.feasible,
        first_limit=plan.first_failure_kind,
        duration_s=plan.path.duration_s,
    )
