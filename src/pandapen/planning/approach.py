"""The moves to and from a drawing: from a rest pose to above the first stroke, and back.

An approach is a jerk-limited joint motion from the rest pose (Franka's ready pose by
default) to a hover pose ``hover_m`` above the drawing's first stroke, along the board's
normal, then a straight line of the pen down that normal to the lift height where the
drawing starts. A retreat is the same backwards from the drawing's end. The joint motion
is a straight line in joint space timed by ruckig (one jerk-limited law along it, within
every joint's velocity, acceleration and jerk limits times the speed factor, an FR3's
envelope and the torque rate);
the line is tracked like the drawing. Each move is checked like the drawing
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
from pandapen.checks.limits import torque_rate_of
from pandapen.checks.move import MoveReport, check_move, full_dynamics
from pandapen.drawing.board import Board
from pandapen.errors import InfeasibleError, InvalidParameterError, PandapenError
from pandapen.path.drawing_path import ramp_law
from pandapen.path.pen_path import PenPath
from pandapen.path.segments import Segment
from pandapen.planning.free_space import free_path
from pandapen.robot.limits import published_limits
from pandapen.robot.model import JOINT_NAMES, PenModel, load_model
from pandapen.robot.velocity_limits import robot_velocity_bounds
from pandapen.timing.travel import rest_to_rest_1d
from pandapen.tracking.track import track

__all__ = [
    "DEFAULT_HOVER_M",
    "READY_POSE_RAD",
    "VIA_HEIGHTS_M",
    "Move",
    "departure",
    "first_feasible",
    "joined_move",
    "joint_move",
    "plan_approach",
    "plan_retreat",
    "planned_route",
    "routes",
    "straight_line",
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
LINE_SPEED_M_S = 0.1
LINE_ACCELERATION_M_S2 = 0.5
"""The pen's cruise speed and peak acceleration along the normal line [m/s], [m/s^2]."""
ENVELOPE_SLOWDOWN = 0.7
"""A joint motion breaking an FR3's position-dependent velocity limits is slowed by this."""
TORQUE_RATE_SHARE = 0.8
"""A joint motion's jerk is softened until its torque rate is at most this share of the limit."""
CONTACT_BAND_M = 1e-3
"""A pen tip this near the board's surface, or behind it, is on it (a lift's start) [m]."""
MAX_ATTEMPTS = 10
"""Times a joint motion is planned again, slower or softer, before it is checked as is."""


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


SAMPLED_MARGIN = 0.95
"""Share of the (scaled) acceleration and jerk limits a joint move is planned to: at
speed factor 1 its samples at 1 kHz must keep within the limits themselves."""


def joint_move(
    model: PenModel,
    q_from_rad: Sequence[float] | FloatArray,
    q_to_rad: Sequence[float] | FloatArray,
    *,
    speed_factor: float,
    rate_hz: float,
) -> FloatArray:
    """A jerk-limited joint motion from rest to rest, every joint on one straight line.

    Args:
        model: The model (its robot's limits).
        q_from_rad: Full start configuration [rad].
        q_to_rad: Full end configuration [rad].
        speed_factor: Share of the velocity, acceleration and jerk limits, 0 < k <= 1.
        rate_hz: Sample rate [Hz].

    Returns:
        The samples, (K, 7) [rad], the first ``q_from``, the last ``q_to``.

    Raises:
        MissingDependencyError: If ruckig is not installed.
        InfeasibleError: If ruckig finds no motion.
    """
    start = finite_vector("q_from", q_from_rad, len(JOINT_NAMES))
    end = finite_vector("q_to", q_to_rad, len(JOINT_NAMES))
    k = positive_float("speed_factor", speed_factor)
    published = published_limits(model.robot)
    span = np.abs(end - start)
    if not span.max() > 0.0:
        return np.vstack([start, end])
    moving = span > 0.0
    # One law s(t) from 0 to 1 along the line q = start + s (end - start): each joint's
    # limit divided by its share of the line bounds s's rate, acceleration and jerk.
    velocity = k * np.asarray(model.velocity_limits_rad_s)
    # ruckig's law reaches its limits exactly; sampled, its finite differences overshoot.
    acceleration = SAMPLED_MARGIN * k * np.asarray(published.qdd_max_rad_s2)
    jerk = SAMPLED_MARGIN * k * np.asarray(published.jerk_max_rad_s3)
    q = np.vstack([start, end])
    for _ in range(MAX_ATTEMPTS):
        law = rest_to_rest_1d(
            1.0,
            float((velocity[moving] / span[moving]).min()),
            float((acceleration[moving] / span[moving]).min()),
            float((jerk[moving] / span[moving]).min()),
        )
        count = math.ceil(law.duration * rate_hz - 1e-9) + 1
        t = np.minimum(np.arange(count) / rate_hz, law.duration)
        s = np.clip([law.at_time(float(time))[0][0] for time in t], 0.0, 1.0)
        s[-1] = 1.0
        q = start + np.outer(s, end - start)
        q[0], q[-1] = start, end
        # An FR3 lowers its velocity limits near its position limits: slow down there.
        step = np.diff(q, axis=0) * rate_hz
        low, high = robot_velocity_bounds(model.robot, q[:-1], published.qd_max_rad_s)
        if ((step < low) | (step > high)).any():
            velocity = ENVELOPE_SLOWDOWN * velocity
            continue
        # The torque's rate follows the jerk (the inertia times it, and more): soften
        # the jerk until the torque rate keeps within its limits.
        if not model.has_inertia or len(q) < 3:
            break
        rate = torque_rate_of(t, full_dynamics(model, t, q))
        peak = float((np.abs(rate) / published.tau_rate_max_Nm_s).max())
        if peak <= TORQUE_RATE_SHARE:
            break
        jerk = jerk * TORQUE_RATE_SHARE / peak
    return np.asarray(q, dtype=np.float64)


def routes(
    model: PenModel,
    rest: FloatArray,
    top: FloatArray,
    name: str,
    *,
    speed_factor: float,
    rate_hz: float,
) -> list[FloatArray]:
    """The joint motions tried between the rest pose and the normal, in order.

    Straight from one to the other; then, turning the base first at the rest pose (the
    arm folded, far from the board) and reaching out after (for a retreat: drawing back
    first, then turning): the arm then comes at the board from the front, not across it.

    Args:
        model: The model.
        rest: The rest pose [rad].
        top: Where the move meets the board's normal [rad].
        name: ``"approach"`` (rest to top) or ``"retreat"`` (top to rest).
        speed_factor: Share of the joint limits.
        rate_hz: Sample rate [Hz].

    Returns:
        Each motion's samples, (K, 7), from its first configuration to its last.
    """
    turned = rest.copy()
    turned[0] = top[0]
    legs = [[rest, top]]
    if abs(turned[0] - rest[0]) > 1e-6:
        legs.append([rest, turned, top])
    found = []
    for leg in legs:
        points = leg if name == "approach" else leg[::-1]
        pieces = [
            joint_move(model, a, b, speed_factor=speed_factor, rate_hz=rate_hz)
            for a, b in itertools.pairwise(points)
        ]
        found.append(np.vstack([pieces[0], *(piece[1:] for piece in pieces[1:])]))
    return found


def _normal_line(
    model: PenModel, q_at_lift: FloatArray, board: Board, length_m: float, rate_hz: float
) -> FloatArray:
    """The joints as the pen goes ``length_m`` straight up the board's normal from ``q``."""
    if length_m <= 0.0:
        return q_at_lift[None, :]
    position, _ = model.pen_tip_pose(q_at_lift)
    end = position + length_m * board.normal_in_world
    return straight_line(model, q_at_lift, board, end, 0.1, LINE_ACCELERATION_M_S2, rate_hz)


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


def planned_route(
    model: PenModel,
    q_from: FloatArray,
    q_to: FloatArray,
    board: Board | None,
    *,
    speed_factor: float,
    rate_hz: float,
    floor_z_m: float,
) -> FloatArray:
    """A joint motion around what is in the way: the planner's waypoints, timed.

    ``free_space.free_path``'s waypoints joined by rest-to-rest straight joint motions
    (``joint_move``), so the samples lie on the planner's checked edges.

    Raises:
        InfeasibleError: If the planner finds no path (naming what is in the way).
        MissingDependencyError: If OMPL or ruckig is not installed.
    """
    waypoints = free_path(model, q_from, q_to, board, floor_z_m=floor_z_m)
    pieces = [
        joint_move(model, a, b, speed_factor=speed_factor, rate_hz=rate_hz)
        for a, b in itertools.pairwise(waypoints)
    ]
    return np.vstack([pieces[0], *(piece[1:] for piece in pieces[1:])])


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
    line = _normal_line(model, q_rad, board, hover_m - float(height[0]), rate_hz)
    _, heights = board.to_board(model.pen_tip_positions(line))
    touching = heights <= CONTACT_BAND_M
    return line, np.asarray(np.maximum.accumulate(touching[::-1])[::-1], dtype=bool)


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
            lines.append(_normal_line(free, q_drawing, board, height - lift_m, rate_hz))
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
