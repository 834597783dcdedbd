"""The moves to and from a drawing: from a rest pose to above the first stroke, and back.

An approach is a jerk-limited joint motion from the rest pose (Franka's ready pose by
default) to a hover pose ``hover_m`` above the drawing's first stroke, along the board's
normal, then a straight line of the pen down that normal to the lift height where the
drawing starts. A retreat is the same backwards from the drawing's end. The joint motion
is ``joint_moves``' (a straight line in joint space timed by ruckig, or a motion
planner's waypoints timed the same way where the straight ones collide); the line is
``pen_lines``', tracked like the drawing. Each move is checked like the drawing
(``checks.move``); when the direct one collides, the joint motion meets the normal
higher above the board (``VIA_HEIGHTS_M``), so that the pen comes straight at the board
from further away.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray, finite_vector, positive_float
from pandapen.checks.collisions import DEFAULT_FLOOR_Z_M
from pandapen.checks.move import MoveReport, check_move
from pandapen.drawing.board import Board
from pandapen.errors import InfeasibleError, InvalidParameterError, PandapenError
from pandapen.planning.joint_moves import planned_route, routes
from pandapen.planning.pen_lines import departure, normal_line
from pandapen.robot.loading import load_model
from pandapen.robot.model import JOINT_NAMES, PenModel

__all__ = [
    "DEFAULT_HOVER_M",
    "READY_POSE_RAD",
    "VIA_HEIGHTS_M",
    "Move",
    "first_feasible",
    "joined_move",
    "plan_approach",
    "plan_retreat",
]

READY_POSE_RAD: tuple[float, ...] = (
    0.0,
    -math.pi / 4,
    0.0,
    -3 * math.pi / 4,
    0.0,
    math.pi / 2,
    math.pi / 4,
)
"""Franka's ready pose [rad]: where an arm is after homing, and where moves start by default."""
DEFAULT_HOVER_M = 0.05
"""How far above the first stroke the approach reaches the board's normal [m]."""
VIA_HEIGHTS_M = (0.15, 0.3)
"""Heights above the board the joint motion meets the normal at when a lower one collides [m]."""


@dataclass(frozen=True)
class Move:
    """A checked move between a rest pose and the drawing.

    Attributes:
        name: ``"approach"`` or ``"retreat"``.
        t_s: Sample times from 0, at the drawing's rate, (K,) [s].
        q_rad: Full configurations, (K, 7) [rad]; at rest at both ends.
        line_start: The first sample of the straight line along the normal (approach)
            or the last (retreat): the joint motion is before (after) it.
        via_height_m: How far above the board the joint motion meets the normal [m].
        report: Every limit and collision along the move.
        note: Why no planned move goes around what fails (None when none was tried or
            one was found).
    """

    name: str
    t_s: FloatArray
    q_rad: FloatArray
    line_start: int
    via_height_m: float
    report: MoveReport
    note: str | None = None

    @property
    def duration_s(self) -> float:
        """How long the move takes [s]."""
        return float(self.t_s[-1] - self.t_s[0]) if len(self.t_s) else 0.0

    @property
    def feasible(self) -> bool:
        """True when every limit holds and nothing collides along it."""
        return self.report.feasible

    @property
    def first_failure(self) -> str | None:
        """What fails first, in words (None when feasible)."""
        failure = self.report.first_failure
        if failure is None:
            return None
        around = "" if self.note is None else f"; the planner found no way around it: {self.note}"
        return f"{self.name}: {failure}{around}"


def joined_move(
    name: str,
    model: PenModel,
    before: FloatArray,
    after: FloatArray,
    board: Board,
    *,
    speed_factor: float,
    rate_hz: float,
    floor_z_m: float,
    touching: npt.NDArray[np.bool_] | None = None,
    planned: bool = False,
) -> Move:
    """A checked move: the samples ``before``, a joint motion, then the samples ``after``.

    Args:
        name: ``"approach"`` or ``"retreat"``.
        model: The model, every joint free.
        before: Samples the move starts with, (A, 7) [rad]: a lift off the board, or
            the line up the normal from the drawing's end (a retreat).
        after: Samples it ends with, (B, 7) [rad]: the descent onto the drawing, or the
            rest pose alone.
        board: The board.
        speed_factor: Share of the joint limits the joint motion uses.
        rate_hz: Sample rate [Hz].
        floor_z_m: Height of the floor [m].
        touching: Which of ``before``'s samples have the pen on the board by plan, (A,).
        planned: Whether the joint motion goes around what is in the way (the planner)
            rather than the straight routes, tried in order.

    Returns:
        The first feasible move, or the first tried with what fails.

    Raises:
        InfeasibleError: If the planner finds no way (``planned``), saying why.
    """
    if planned:
        motions = [
            planned_route(
                model,
                before[-1],
                after[0],
                board,
                speed_factor=speed_factor,
                rate_hz=rate_hz,
                floor_z_m=floor_z_m,
            )
        ]
    else:
        # From the rest pose to the top of the normal line (approach), or back (retreat).
        rest, top = (before[-1], after[0]) if name == "approach" else (after[0], before[-1])
        motions = routes(model, rest, top, name, speed_factor=speed_factor, rate_hz=rate_hz)
    top = after[0] if name == "approach" else before[-1]
    _, height = board.to_board(model.pen_tip_positions(top[None, :]))
    moves = []
    for moving in motions:
        q = np.vstack([before[:-1], moving, after[1:]])
        line_start = len(before) - 1 + len(moving) - 1 if name == "approach" else len(before) - 1
        contact = np.zeros(len(q), dtype=bool)
        if touching is not None:
            contact[: len(touching)] = touching
        t = np.arange(len(q)) / rate_hz
        report = check_move(model, t, q, board, floor_z_m=floor_z_m, touching=contact)
        moves.append(Move(name, t, q, line_start, float(height[0]), report))
        if moves[-1].feasible:
            return moves[-1]
    return moves[0]


def _plan(
    name: str,
    model: PenModel,
    rest_rad: Sequence[float] | FloatArray,
    q_drawing: FloatArray,
    board: Board,
    *,
    lift_m: float,
    hover_m: float,
    speed_factor: float,
    rate_hz: float,
    floor_z_m: float,
) -> Move:
    """A move between ``rest_rad`` and the drawing's first (approach) or last sample."""
    rest = finite_vector("from", rest_rad, len(JOINT_NAMES))
    # Off the drawing every joint may move: the line up the normal is tracked with seven.
    free = load_model(model.pen_length_m, model.pen_mass_kg, {}, model.geometry, robot=model.robot)
    hover = positive_float("hover", hover_m)
    if hover < lift_m:
        raise InvalidParameterError("hover", hover, f"at least the lift height {lift_m:g} m")
    heights = [hover, *(h for h in VIA_HEIGHTS_M if h > hover)]
    lines = []
    for height in heights:
        try:
            lines.append(normal_line(free, q_drawing, board, height - lift_m, rate_hz))
        except PandapenError:
            continue  # the pen cannot go that far up the normal from here
    if not lines:
        raise InfeasibleError(
            f"the {name} cannot be planned: the pen cannot rise {hover * 1e3:g} mm along the "
            "board's normal from the drawing's "
            + ("start" if name == "approach" else "end")
            + " within the arm's reach"
        )
    lift, touching = (
        departure(free, rest, board, hover_m=hover, rate_hz=rate_hz)
        if name == "approach"
        else (rest[None, :], None)
    )
    # Straight routes at every height first, then the planner, lowest first.
    return first_feasible(
        functools.partial(
            joined_move,
            name,
            free,
            *((lift, line[::-1]) if name == "approach" else (line, lift)),
            board,
            speed_factor=speed_factor,
            rate_hz=rate_hz,
            floor_z_m=floor_z_m,
            touching=touching,
            planned=planned,
        )
        for planned, line in itertools.product((False, True), lines)
    )


def first_feasible(attempts: Iterable[Callable[[], Move]]) -> Move:
    """The first feasible move of those tried in order, each made when it is tried.

    Returns:
        That move; where none is feasible, the first one made, with the first reason an
        attempt gave for making none (the planner's ``InfeasibleError``) as its note.

    Raises:
        InfeasibleError: If no attempt made a move.
    """
    tried: list[Move] = []
    notes: list[str] = []
    for attempt in attempts:
        try:
            move = attempt()
        except InfeasibleError as error:
            notes.append(error.reason)
            continue
        if move.feasible:
            return move
        tried.append(move)
    if not tried:
        raise InfeasibleError(notes[0] if notes else "no move was tried")
    return replace(tried[0], note=notes[0] if notes else None)


def plan_approach(
    model: PenModel,
    from_rad: Sequence[float] | FloatArray,
    q_start_rad: FloatArray,
    board: Board,
    *,
    lift_m: float,
    hover_m: float = DEFAULT_HOVER_M,
    speed_factor: float = 0.5,
    rate_hz: float = 1000.0,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
) -> Move:
    """The move from ``from_rad`` to the drawing's start, ``lift_m`` above its first stroke.

    Args:
        model: The model the drawing is tracked with (the line along the normal is).
        from_rad: Where the arm is before [rad] (``READY_POSE_RAD`` for a planned run).
        q_start_rad: The drawing's first configuration [rad].
        board: The board.
        lift_m: The drawing's lift height [m].
        hover_m: Where the joint motion meets the normal, above the board [m].
        speed_factor: Share of the joint limits the joint motion uses.
        rate_hz: Sample rate, the drawing's [Hz].
        floor_z_m: Height of the floor [m].

    Returns:
        The move, checked: the first feasible one of the hover and via heights, or the
        direct one with what fails.

    Raises:
        InvalidParameterError: If ``hover_m`` is below the lift height or ``from_rad``
            is not seven numbers.
        InfeasibleError: If the pen cannot rise along the normal at all.
    """
    return _plan(
        "approach", model, from_rad, q_start_rad, board, lift_m=lift_m, hover_m=hover_m,
        speed_factor=speed_factor, rate_hz=rate_hz, floor_z_m=floor_z_m,
    )  # fmt: skip


def plan_retreat(
    model: PenModel,
    q_end_rad: FloatArray,
    to_rad: Sequence[float] | FloatArray,
    board: Board,
    *,
    lift_m: float,
    hover_m: float = DEFAULT_HOVER_M,
    speed_factor: float = 0.5,
    rate_hz: float = 1000.0,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
) -> Move:
    """The move from the drawing's end, up the normal to ``hover_m``, back to ``to_rad``.

    Args:
        model: The model the drawing is tracked with.
        q_end_rad: The drawing's last configuration [rad].
        to_rad: Where the arm goes after [rad].
        board: The board.
        lift_m: The drawing's lift height [m].
        hover_m: Where the joint motion leaves the normal, above the board [m].
        speed_factor: Share of the joint limits the joint motion uses.
        rate_hz: Sample rate [Hz].
        floor_z_m: Height of the floor [m].

    Returns:
        The move, checked (see ``plan_approach``).
    """
    return _plan(
        "retreat", model, to_rad, q_end_rad, board, lift_m=lift_m, hover_m=hover_m,
        speed_factor=speed_factor, rate_hz=rate_hz, floor_z_m=floor_z_m,
    )  # fmt: skip
