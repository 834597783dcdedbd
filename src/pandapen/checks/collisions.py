"""Nothing collides: the floor, the arm itself and the board, along a trace.

The arm's collision geometry is the URDF's (example-robot-data's Panda collision meshes,
as their convex hulls) plus the pen, a capsule from just beyond the flange to short of its
tip. Self-collision pairs are every pair of links except the SRDF's disabled ones (the
Panda's adjacent and never-touching links) and the pen against the link it is mounted on.
Distances come from Pinocchio's collision API (``computeDistances`` over the pairs, coal
underneath). The floor is the plane
z = ``floor_z_m`` (every link but the base, which stands on it, and the pen stay above
it); the board is a plate of the board's size with a thickness behind its surface that
no link and no part of the pen but its tip may touch, and the tip only where it draws:
off the strokes it stays in front of the board's surface wherever it is over the plate.

Samples are checked wherever the arm has moved by more than ``step_rad`` (on any joint)
since the last checked one, and at the first and last sample.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray, finite_float, positive_float
from pandapen.checks.clearance import DEFAULT_FLOOR_Z_M, Scene, link_of
from pandapen.drawing.board import Board
from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace

__all__ = [
    "DEFAULT_FLOOR_Z_M",
    "Clearance",
    "CollisionReport",
    "check_collisions",
    "check_configurations",
]

DEFAULT_STEP_RAD = 0.01
TIE_M = 1e-6
"""Distances this close count as equal: the earliest of them is reported [m]."""
TIP_TOLERANCE_M = 1e-6
"""How far behind the board's surface the pen's tip may be found off the strokes [m]."""


@dataclass(frozen=True)
class Clearance:
    """The smallest distance found for one kind of check, and where.

    Attributes:
        kind: ``"floor"``, ``"self"`` or ``"board"``.
        distance_m: Smallest distance over the checked samples [m]; negative: penetration.
        pair: The two bodies (``("panda_link5", "floor")``).
        time_s: When [s].
    """

    kind: str
    distance_m: float
    pair: tuple[str, str]
    time_s: float

    def describe(self) -> str:
        """One sentence for the user."""
        verb = "collides with" if self.distance_m <= 0.0 else "comes within"
        gap = "" if self.distance_m <= 0.0 else f" {self.distance_m * 1e3:.1f} mm of"
        return f"{self.pair[0]} {verb}{gap} {self.pair[1]} at t = {self.time_s:.3f} s"


@dataclass(frozen=True)
class CollisionReport:
    """Clearances along a trace, and the first collision.

    Attributes:
        clearances: The closest approach for each kind of check.
        first_collision: The earliest sample where something touches (None if nothing).
        checked_samples: How many samples were checked.
    """

    clearances: tuple[Clearance, ...]
    first_collision: Clearance | None
    checked_samples: int

    @property
    def ok(self) -> bool:
        """Whether nothing collides."""
        return self.first_collision is None


def check_collisions(
    model: PenModel,
    trace: Trace,
    *,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
    board: bool = True,
    step_rad: float = DEFAULT_STEP_RAD,
) -> CollisionReport:
    """Check the floor, self-collisions and the board along a trace.

    Args:
        model: The model the trace was made with (``urdf`` geometry).
        trace: The trace; its pen may touch the board where its path has the pen down.
        floor_z_m: Height of the floor [m].
        board: Whether to check the trace's board (the plate of its size).
        step_rad: Largest joint motion between two checked samples [rad].

    Returns:
        The report.

    Raises:
        InvalidParameterError: If a parameter is out of range or the trace is not one
            of ``model``.
    """
    model.check_trace(trace)
    return check_configurations(
        model,
        trace.t_s,
        trace.q_rad,
        trace.path.board if board else None,
        floor_z_m=floor_z_m,
        step_rad=step_rad,
        pen_tip_in_world=trace.pen_tip_in_world,
        touching=trace.path.pen_down,
    )


def check_configurations(
    model: PenModel,
    t_s: FloatArray,
    q_rad: FloatArray,
    board: Board | None,
    *,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
    step_rad: float = DEFAULT_STEP_RAD,
    pen_tip_in_world: FloatArray | None = None,
    touching: npt.NDArray[np.bool_] | None = None,
) -> CollisionReport:
    """Check the floor, self-collisions and a board along joint configurations.

    Besides the bodies' distances, the pen's tip must stay in front of the board
    wherever it is over the plate, but where ``touching`` says it draws.

    Args:
        model: The model (``urdf`` geometry); any joints locked.
        t_s: Sample times, (K,) [s].
        q_rad: Full configurations, (K, 7) [rad].
        board: The board (a plate of its size), or None for none.
        floor_z_m: Height of the floor [m].
        step_rad: Largest joint motion between two checked samples [rad].
        pen_tip_in_world: The pen tip at every sample, (K, 3) [m]; from the forward
            kinematics when not given.
        touching: Samples where the tip is on the board by plan (the pen down), (K,);
            none by default.

    Returns:
        The report: per kind the closest approach of two bodies that move relative to
        each other (not the base on the floor, not the pen whose tip draws on the board),
        and the earliest collision.
    """
    floor = finite_float("floor_z", floor_z_m)
    step = positive_float("collision_step", step_rad)
    q_all = np.asarray(q_rad, dtype=np.float64)
    scene = Scene(model, board, floor_z_m=floor)
    pairs, labels = scene.pairs, scene.labels
    samples = _samples(q_all, step)
    closest: dict[str, list[Clearance]] = {}  # per kind, the closest pair at each sample
    first: Clearance | None = None
    reported = [_reported(kind, labels[a], labels[b]) for kind, a, b in pairs]
    for k in samples:
        # All pairs at once in Pinocchio's C++ loop (coal's distance per pair).
        here: dict[str, tuple[float, int, int]] = {}
        for (kind, a, b), shown, distance in zip(
            pairs, reported, scene.distances_m(q_all[k]).tolist(), strict=True
        ):
            earliest = first is None or first.time_s == float(t_s[k])
            if distance <= 0.0 and earliest and (first is None or distance < first.distance_m):
                first = Clearance(kind, distance, (labels[a], labels[b]), float(t_s[k]))
            if shown and (kind not in here or distance < here[kind][0]):
                here[kind] = (distance, a, b)
        for kind, (distance, a, b) in here.items():
            clearance = Clearance(kind, distance, (labels[a], labels[b]), float(t_s[k]))
            closest.setdefault(kind, []).append(clearance)
    if board is not None:
        tip_hit = _tip_behind_board(model, t_s, q_all, board, pen_tip_in_world, touching)
        if tip_hit is not None and (first is None or tip_hit.time_s < first.time_s):
            first = tip_hit
    found = {kind: _earliest_smallest(values) for kind, values in closest.items()}
    order = {"floor": 0, "self": 1, "board": 2}
    clearances = tuple(sorted(found.values(), key=lambda c: order[c.kind]))
    return CollisionReport(clearances, first, len(samples))


def _reported(kind: str, a: str, b: str) -> bool:
    """Whether a pair's distance tells the user something: the bodies move apart.

    The base and link 1 (which turns about the vertical) keep their height over the
    floor; the pen is near the board by design (its tip draws; the tip's own check is
    ``_tip_behind_board``).
    """
    bodies = {link_of(a), link_of(b)}
    if kind == "floor":
        return not bodies & {"panda_link0", "panda_link1"}
    if kind == "board":
        return "pen" not in bodies
    return True


def _tip_behind_board(
    model: PenModel,
    t_s: FloatArray,
    q_rad: FloatArray,
    board: Board,
    tips: FloatArray | None,
    touching: npt.NDArray[np.bool_] | None,
) -> Clearance | None:
    """The first sample where the pen's tip is behind the board's surface over the plate."""
    if tips is None:
        tips = model.pen_tip_positions(q_rad)
    uv, height = board.to_board(tips)
    width, tall = board.size_m
    over = (np.abs(uv[:, 0]) <= 0.5 * width) & (np.abs(uv[:, 1]) <= 0.5 * tall)
    behind = over & (height < -TIP_TOLERANCE_M)
    if touching is not None:
        behind &= ~np.asarray(touching, dtype=bool)
    hits = np.flatnonzero(behind)
    if not hits.size:
        return None
    k = int(hits[0])
    return Clearance("board", float(height[k]), ("pen tip", "board"), float(t_s[k]))


def _earliest_smallest(clearances: list[Clearance]) -> Clearance:
    """The earliest clearance within ``TIE_M`` of the smallest (ties are common: a lift)."""
    smallest = min(c.distance_m for c in clearances)
    return next(c for c in clearances if c.distance_m <= smallest + TIE_M)


def _samples(q: FloatArray, step: float) -> list[int]:
    """The first and last samples, and every one the arm has moved ``step`` away from."""
    chosen = [0]
    for k in range(1, len(q)):
        if np.abs(q[k] - q[chosen[-1]]).max() >= step:
            chosen.append(k)
    if chosen[-1] != len(q) - 1:
        chosen.append(len(q) - 1)
    return chosen
