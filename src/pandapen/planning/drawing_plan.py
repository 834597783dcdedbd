"""A drawing on a board to a checked motion: which model, which start, which tracker.

``plan_drawing`` makes the choices ``pandapen draw`` makes and returns a ``Plan``. By
default all seven joints draw and the pen's roll about its axis is free
(``drawing_start``: the start over the roll and the arm's self-motion); the joint path
q(s) tracked along the drawing's arc length then sets the time law: at constant pen
speed each piece slows where a joint or the conditioning demands (``timing.caps``), or
time-optimal within every joint limit (``timing.optimal``). ``lock_joint3`` plans the
seed's way instead, joint 3 locked and the roll held (``locked_start``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray, finite_float, nonnegative_float, of_type
from pandapen.checks.collisions import DEFAULT_FLOOR_Z_M
from pandapen.checks.statics import Wrench
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InfeasibleError, InvalidParameterError, TrackingError
from pandapen.path.drawing_path import (
    StrokeTiming,
    drawing_path,
    force_ramp_s,
    geometric_path,
    segments,
)
from pandapen.path.pen_path import PenPath
from pandapen.path.segments import Segment
from pandapen.planning.approach import (
    DEFAULT_HOVER_M,
    READY_POSE_RAD,
    plan_approach,
    plan_retreat,
)
from pandapen.planning.board_checks import check_on_board, check_path_reach, facing_away
from pandapen.planning.drawing_start import FINE_STEP_M, search_drawing_start
from pandapen.planning.locked_start import DEFAULT_ROLLS_RAD, given_drawing_start, locked_start
from pandapen.planning.result import Plan
from pandapen.planning.start_search import StartChoice
from pandapen.robot.model import PenModel, load_model
from pandapen.timing.caps import PieceSpeed

if TYPE_CHECKING:
    from pandapen.timing.optimal import OptimalTiming
    from pandapen.timing.prediction import RateBreak
from pandapen.tracking.conditioning import (
    DEFAULT_HALT_CONDITION,
    DEFAULT_SLOWDOWN_CONDITION,
    DRAWING_HALT_CONDITION,
    DRAWING_SLOWDOWN_CONDITION,
    condition_band,
)
from pandapen.tracking.trace import Trace
from pandapen.tracking.track import track

__all__ = ["DEFAULT_ROLLS_RAD", "LOCK_SEARCH", "PLAN_STAGES", "plan_drawing"]

PLAN_STAGES = ("the start", "the time law", "the moves")
"""What ``plan_drawing`` does, in order: the stages its ``progress`` callback is told of."""

MAX_SLOWDOWNS = 4
SLOWDOWN = 0.75
"""A piece where a rate breaks is slowed down by this factor, at most 4 times."""
MAX_PREDICTED_SLOWDOWNS = 8
"""The optimal law is slowed down where its joint path predicts a rate breaks, at most 8
times (``timing.prediction``)..."""
MAX_LOCAL_SLOWDOWNS = 3
"""...and where the tracked path's samples break one, at most 3 times."""

LOCK_SEARCH = "search"
"""``lock_joint3`` value for joint 3 locked where the search finds best."""


def plan_drawing(
    drawing: Drawing,
    board: Board | None = None,
    timing: StrokeTiming | None = None,
    *,
    pen_force_N: float = 5.0,
    start: str | Sequence[float] = "auto",
    lock_joint3: float | str | None = None,
    free_joint3: bool = True,
    pen_length_m: float = 0.1,
    pen_mass_kg: float = 0.0,
    geometry: str = "urdf",
    rolls_rad: Sequence[float] = DEFAULT_ROLLS_RAD,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
    robot: str = "panda",
    slowdown_condition: float | None = None,
    halt_condition: float | None = None,
    from_rad: Sequence[float] | None = READY_POSE_RAD,
    hover_m: float = DEFAULT_HOVER_M,
    progress: Callable[[str], None] | None = None,
) -> Plan:
    """Plan a drawing on a board: its pen path, a start, the trace, forces and checks.

    The pen points into the board along its normal. With all seven joints (the default)
    its roll about its own axis is free along the drawing, and the redundancy keeps the
    joints away from their limits.

    Args:
        drawing: Strokes in board coordinates [m], in drawing order.
        board: The board; the seed's by default.
        timing: Lift, speeds and sampling; ``StrokeTiming()`` by default.
        pen_force_N: How hard the pen presses while down [N]: the board pushes back with
            this force along its normal.
        start: ``"auto"`` (search) or a full start configuration [rad] within 5 mm and
            0.05 rad of the pen pose above the first stroke (it is refined onto it).
        lock_joint3: Plan the seed's way, joint 3 locked and the pen's roll held: at
            this angle [rad], or where the search finds best (``LOCK_SEARCH``).
        free_joint3: With ``lock_joint3``, track with all seven joints from the locked
            start (without it, seven joints is the default: this has no effect).
        pen_length_m: Pen length [m].
        pen_mass_kg: Pen mass [kg].
        geometry: ``"urdf"`` or ``"seed-dh"``.
        rolls_rad: Pen rolls the locked search tries [rad].
        floor_z_m: Height of the floor for the collision checks [m].
        robot: ``"panda"`` or ``"fr3"``: whose limits the plan keeps.
        slowdown_condition: Condition number where the slow-down band starts; by
            default ``DRAWING_SLOWDOWN_CONDITION`` (seven joints, the scale-free task
            measure) or ``DEFAULT_SLOWDOWN_CONDITION`` (joint 3 locked, the seed's).
        halt_condition: Condition number beyond which the motion is infeasible (the
            start search prefers starts below it); defaults likewise.
        from_rad: Where the arm rests before and after [rad]: the approach comes from
            it and the retreat goes back to it (``approach.plan_approach``); Franka's
            ready pose by default, None for no moves.
        hover_m: How far above the first and last strokes the moves meet the board's
            normal [m].
        progress: Called with each of ``PLAN_STAGES`` as it begins (a bar's label).

    Returns:
        The plan (check ``plan.feasible``: the best start found is planned even when it
        breaks a limit, and says which).

    Raises:
        InvalidParameterError: On a bad option.
        InfeasibleError: If the drawing is out of reach (naming the first point, in board
            coordinates) or no configuration reaches its first pose.
        TrackingError: If the path cannot be followed from the start.
    """
    of_type("drawing", drawing, Drawing)
    board = Board() if board is None else of_type("board", board, Board)
    timing = StrokeTiming() if timing is None else of_type("timing", timing, StrokeTiming)
    force = nonnegative_float("pen_force", pen_force_N)
    floor = finite_float("floor_z", floor_z_m)
    locked = lock_joint3 is not None
    slowdown, halt = condition_band(
        slowdown_condition
        if slowdown_condition is not None
        else DEFAULT_SLOWDOWN_CONDITION
        if locked
        else DRAWING_SLOWDOWN_CONDITION,
        halt_condition
        if halt_condition is not None
        else DEFAULT_HALT_CONDITION
        if locked
        else DRAWING_HALT_CONDITION,
    )
    if isinstance(start, str) and start != "auto":
        raise InvalidParameterError("start", start, "auto or seven joint angles [rad]")
    wrench = Wrench(force * board.normal_in_world)
    arm = (pen_length_m, pen_mass_kg, geometry, robot)
    seven = load_model(pen_length_m, pen_mass_kg, {}, geometry, robot=robot)
    check_on_board(board, drawing)
    pieces = segments(board, drawing, timing)
    check_path_reach(seven, geometric_path(board, drawing, timing, 0.0, 0.01, pieces))
    _check_length(board, drawing, timing, force)
    stage = progress or (lambda _: None)
    stage(PLAN_STAGES[0])
    choice: StartChoice | None = None
    geometric: Trace | None = None
    if locked:
        model, q_start, roll, choice = _locked(
            lock_joint3, start, board, drawing, timing, arm, halt
        )
        if free_joint3:
            model = seven
    elif isinstance(start, str):

        def moves_fail(q_first: FloatArray, q_last: FloatArray) -> str | None:
            """What fails first on the moves to and from a candidate (screened at 50 Hz)."""
            if from_rad is None:
                return None
            screen = {"lift_m": timing.lift_m, "hover_m": hover_m, "rate_hz": 50.0,
                      "speed_factor": timing.speed_factor, "floor_z_m": floor}  # fmt: skip
            for move in (
                plan_approach(seven, from_rad, q_first, board, **screen),
                plan_retreat(seven, q_last, from_rad, board, **screen),
            ):
                if not move.feasible:
                    return move.first_failure
            return None

        try:
            found = search_drawing_start(
                seven, board, drawing, timing, rest_rad=from_rad, halt_condition=halt,
                moves=moves_fail,
            )  # fmt: skip
        except InfeasibleError as error:
            raise facing_away(board, error) from None
        model, q_start, roll, choice, geometric = (
            seven, found.q_rad, found.roll_rad, found.choice, found.geometric,
        )  # fmt: skip
    else:
        _, q_start, roll = given_drawing_start(
            start, board, drawing, timing, (pen_length_m, pen_mass_kg), geometry, robot
        )
        model = seven
    if geometric is None and len(model.free_indices) == 7:
        fine = geometric_path(board, drawing, timing, roll, FINE_STEP_M, pieces)
        geometric = track(model, fine, q_start=q_start, velocity_limited=False)

    def follow(path: PenPath) -> Trace:
        return track(model, path, q_start=q_start)

    stage(PLAN_STAGES[1])
    bands = (floor, slowdown, halt)
    if timing.law == "constant" and geometric is not None:
        from pandapen.timing.caps import piece_speeds

        speeds = piece_speeds(
            model, pieces, geometric.q_rad, geometric.task_condition_number, timing,
            FINE_STEP_M, (slowdown, halt),
        )  # fmt: skip
        grids = [piece.grid(FINE_STEP_M) for piece in pieces]
        plan = _capped_plan(
            model, pieces, speeds, follow, choice, wrench, drawing, board, timing, roll, bands,
            (grids, geometric.q_rad),
        )  # fmt: skip
    elif timing.law == "constant":
        path = drawing_path(
            board, drawing, timing, roll, pieces=pieces, force_ramp_s=force_ramp_s(force)
        )
        trace = _followed(follow, path, choice)
        plan = Plan(model, trace, choice, wrench, drawing, timing, None, None, *bands)
    else:
        known = None if geometric is None else geometric.q_rad
        plan = _optimal_plan(
            model, q_start, roll, board, drawing, timing, wrench, choice, follow, bands, known
        )
    plan = _with(plan, pen_force_N=force)
    if from_rad is None:
        return plan
    stage(PLAN_STAGES[2])
    used = plan.timing or timing
    moves = {
        "lift_m": used.lift_m,
        "hover_m": hover_m,
        "speed_factor": used.speed_factor,
        "rate_hz": used.rate_hz,
        "floor_z_m": floor,
    }
    q = plan.trace.q_rad
    return _with(
        plan,
        approach=plan_approach(model, from_rad, q[0], board, **moves),
        retreat=plan_retreat(model, q[-1], from_rad, board, **moves),
    )


def _check_length(board: Board, drawing: Drawing, timing: StrokeTiming, force: float) -> None:
    """Refuse at once a drawing whose path is sure to be longer than ``MAX_SAMPLES``.

    At constant speed the estimate is the least a plan takes (``path.estimate``), so a
    drawing it puts beyond the bound is refused before minutes of planning.

    Raises:
        InvalidParameterError: If it is.
    """
    from pandapen._validation import MAX_SAMPLES
    from pandapen.path.estimate import estimate_duration

    if timing.law != "constant":  # the time-optimal law may be faster than the estimate
        return
    least_s = estimate_duration(board, drawing, timing, pen_force_N=force).duration_s
    if least_s * timing.rate_hz > MAX_SAMPLES:
        raise InvalidParameterError(
            "drawing",
            f"at least {least_s:.0f} s at {timing.rate_hz:g} Hz",
            f"a path of at most {MAX_SAMPLES} samples (a shorter drawing, a lower rate, a "
            "faster pen, sparser hatching)",
        )


KEPT_CHECKS = ("feasibility", "torques")
"""The plan's checks of its own trace, which a change of its moves or force leaves as they are."""


def _with(plan: Plan, **changes: Any) -> Plan:
    """The plan with other moves or pen force, its trace's checks already made kept.

    ``dataclasses.replace`` makes a new plan whose cached checks would be computed again;
    these fields do not change what they check (the model, the trace, the wrench, the
    bands).
    """
    changed = dataclasses.replace(plan, **changes)
    for name in KEPT_CHECKS:
        if name in plan.__dict__:
            changed.__dict__[name] = plan.__dict__[name]
    return changed


def _followed(
    follow: Callable[[PenPath], Trace], path: PenPath, choice: StartChoice | None
) -> Trace:
    """The timed path followed; where the best start found cannot, why, as infeasible."""
    try:
        return follow(path)
    except TrackingError as error:
        if choice is None or choice.feasible:
            raise
        raise InfeasibleError(
            f"no start keeps the drawing inside the position limits and below the halt "
            f"band: the best found ({choice.margin_rad:+.3f} rad to the limits, "
            f"{choice.margin_joint}; condition number {choice.condition_max:.3g}) cannot "
            f"follow it at t = {error.time_s:.3f} s: {error.reason}"
        ) from None


def _capped_plan(
    model: PenModel,
    pieces: Sequence[Segment],
    speeds: Sequence[PieceSpeed],
    follow: Callable[[PenPath], Trace],
    choice: StartChoice | None,
    wrench: Wrench,
    drawing: Drawing,
    board: Board,
    timing: StrokeTiming,
    roll: float,
    bands: tuple[float, float, float],
    joint_path: tuple[Sequence[FloatArray], FloatArray],
) -> Plan:
    """The constant-speed law at the pieces' capped speeds, slowed where a rate still breaks.

    The timed path goes along the joint path the caps were found on (``joint_path``: the
    pieces' grids and q on them, read by ``tracking.along``, all samples at once), so
    that timing it again costs no step-by-step tracking at the sample rate. Where the
    joint path bends sharply, the joint rates at the path's sample rate can still break
    a limit the 1 mm grid did not show: the pieces where one breaks are slowed by
    ``SLOWDOWN`` and the drawing timed again, at most ``MAX_SLOWDOWNS`` times.
    """
    from pandapen.timing.caps import capped_laws, slowed

    speeds = list(speeds)
    ramp = force_ramp_s(float(wrench.force_in_world_N @ board.normal_in_world))
    for attempt in range(MAX_SLOWDOWNS + 1):
        laws = capped_laws(pieces, speeds, timing.rate_hz)
        path = drawing_path(board, drawing, timing, roll, laws, pieces=pieces, force_ramp_s=ramp)
        trace = _along(model, path, *joint_path, lambda timed: _followed(follow, timed, choice))
        plan = Plan(model, trace, choice, wrench, drawing, timing, None, None, *bands)
        broken = _pieces_breaking_rates(plan)
        if not broken or attempt == MAX_SLOWDOWNS:
            return plan
        speeds = [slowed(s, SLOWDOWN) if i in broken else s for i, s in enumerate(speeds)]
        del plan, trace, path  # the next timing's samples replace these rather than join them
    raise AssertionError("unreachable")  # pragma: no cover


def _pieces_breaking_rates(plan: Plan) -> set[int]:
    """The pieces (``PenPath.piece``) where a joint rate limit breaks."""
    samples = _samples_breaking_rates(plan)
    piece = plan.path.piece
    if piece is None or not samples.size:
        return set()
    # A rate at a sample comes from its neighbours too: the pieces around each.
    near = np.unique(
        np.clip(np.concatenate([samples - 2, samples, samples + 2]), 0, len(piece) - 1)
    )
    return {int(p) for p in piece[near]}


def _samples_breaking_rates(plan: Plan) -> npt.NDArray[np.int64]:
    """The samples where a joint rate limit breaks, and their neighbours."""
    report = plan.feasibility
    if not any(v.quantity in RATES for v in report.violations):
        return np.zeros(0, dtype=np.int64)
    from pandapen.robot.limits import published_limits
    from pandapen.robot.velocity_limits import joint_velocity_limits

    motion, model = report.motion, plan.model
    limits = published_limits(model.robot)
    low, high = joint_velocity_limits(model, motion.q_rad)
    over = (motion.qd_rad_s < low) | (motion.qd_rad_s > high)
    over |= np.abs(motion.qdd_rad_s2) > limits.qdd_max_rad_s2
    over |= np.abs(motion.jerk_rad_s3) > limits.jerk_max_rad_s3
    if report.torques is not None:
        from pandapen.checks.limits import torque_rate_of

        rate = torque_rate_of(motion.t_s, report.torques.full_dynamics_Nm)
        over |= np.abs(rate) > limits.tau_rate_max_Nm_s
    samples = np.flatnonzero(over.any(axis=1))
    return np.asarray(samples, dtype=np.int64)


def _locked(
    lock_joint3: float | str | None,
    start: str | Sequence[float],
    board: Board,
    drawing: Drawing,
    timing: StrokeTiming,
    arm: tuple[float, float, str, str],
    halt: float,
) -> tuple[PenModel, FloatArray, float, StartChoice | None]:
    """The seed's way: joint 3 locked where asked or found, the roll held."""
    if not isinstance(start, str):
        model, q_start, roll = given_drawing_start(
            start, board, drawing, timing, (arm[0], arm[1]), arm[2], arm[3]
        )
        return model, q_start, roll, None
    if lock_joint3 == LOCK_SEARCH:
        values = [float(v) for v in np.linspace(-2.7, 2.7, 9)]
    else:
        values = [finite_float("lock_joint3", lock_joint3)]  # type: ignore[arg-type]
    model, q_start, roll, choice = locked_start(
        board, drawing, timing, values, DEFAULT_ROLLS_RAD, arm, halt
    )
    return model, q_start, roll, choice


def _optimal_plan(
    model: PenModel,
    q_start: FloatArray,
    roll: float,
    board: Board,
    drawing: Drawing,
    timing: StrokeTiming,
    wrench: Wrench,
    choice: StartChoice | None,
    track: Callable[[PenPath], Trace],
    bands: tuple[float, float, float],
    geometric_q: FloatArray | None,
) -> Plan:
    """The time-optimal law, its pieces slowed down where a joint rate breaks at the rate.

    Where the 1 kHz samples still break a rate limit (a velocity, acceleration, jerk or
    torque rate the grid did not show), the pieces around them get ``SLOWDOWN`` of their
    speed caps and acceleration limits and only they are timed again, at most
    ``MAX_LOCAL_SLOWDOWNS`` times; the others keep their laws.

    ``geometric_q``: the joint path already tracked on the drawing's 1 mm grid (the
    start search's), reused rather than tracked again.
    """
    from pandapen.timing.optimal import GRID_STEP_M, optimal_laws, speed_cap_m_s
    from pandapen.timing.prediction import predicted_breaks

    force = float(wrench.force_in_world_N @ board.normal_in_world)
    reuse = geometric_q is not None and abs(GRID_STEP_M - FINE_STEP_M) < 1e-15

    def joint_path(path: PenPath) -> FloatArray:
        if reuse and geometric_q is not None:
            return geometric_q
        if len(model.free_indices) == 7:
            from pandapen.tracking.track import track as track_path

            return track_path(model, path, q_start=q_start, velocity_limited=False).q_rad
        return track(path).q_rad

    pieces = segments(board, drawing, timing)
    grids = [piece.grid(GRID_STEP_M) for piece in pieces]
    scales = [np.ones(len(g)) for g in grids]
    caps = [p.speed if p.touch else speed_cap_m_s(p.pen_down, timing) for p in pieces]
    pushed = np.concatenate([wrench.force_in_world_N, np.zeros(3)])
    optimal = None
    for _ in range(MAX_PREDICTED_SLOWDOWNS + 1):
        optimal = optimal_laws(
            model, q_start, board, drawing, timing, roll, force, joint_path, scales, optimal
        )
        assert optimal.q_grid_rad is not None
        breaks = predicted_breaks(
            model, pieces, grids, optimal.q_grid_rad, optimal.laws, timing.rate_hz, pushed
        )
        if not breaks:
            break
        scales = _slowed_near(grids, scales, breaks, optimal, caps)
    for slowdowns in range(MAX_LOCAL_SLOWDOWNS + 1):
        if slowdowns:
            optimal = optimal_laws(
                model, q_start, board, drawing, timing, roll, force, joint_path, scales, optimal
            )
        assert optimal is not None
        path = drawing_path(
            board, drawing, timing, roll, optimal.laws, force_ramp_s=force_ramp_s(force),
            pieces=pieces,
        )  # fmt: skip
        trace = _along(model, path, grids, optimal.q_grid_rad, track)
        plan = Plan(model, trace, choice, wrench, drawing, timing, optimal, timing, *bands)
        samples = _samples_breaking_rates(plan)
        if not samples.size or slowdowns == MAX_LOCAL_SLOWDOWNS:
            return plan
        found = _breaks_at(plan.path, pieces, grids, samples)
        scales = _slowed_near(grids, scales, found, optimal, caps)
    raise AssertionError("unreachable")  # pragma: no cover


def _along(
    model: PenModel,
    path: PenPath,
    grids: Sequence[FloatArray],
    q_grid_rad: FloatArray | None,
    track: Callable[[PenPath], Trace],
) -> Trace:
    """The timed path on the joint path its laws were found on (``tracking.along``).

    With a joint locked, or where a sample cannot be corrected onto the pen's pose from
    there, it is tracked step by step (``track``) instead.
    """
    if q_grid_rad is None or len(model.free_indices) != 7:
        return track(path)
    from pandapen.tracking.along import track_along

    try:
        return track_along(model, path, grids, q_grid_rad)
    except TrackingError:
        return track(path)


SLOW_REACH_M = 2e-3
"""A piece is slowed down this far along it either side of a sample that broke a rate [m]."""


def _breaks_at(
    path: PenPath,
    pieces: Sequence[Segment],
    grids: Sequence[FloatArray],
    samples: npt.NDArray[np.int64],
) -> list[RateBreak]:
    """The pieces and arc lengths of a path's samples (the nearest grid points)."""
    from pandapen.timing.prediction import RateBreak

    piece = path.piece
    if piece is None:
        return []
    found = []
    for index in np.unique(piece[samples]).tolist():
        grid = grids[index]
        points = pieces[index].at(grid)[0]
        at = [
            grid[int(np.argmin(np.linalg.norm(points - path.position_in_world[k], axis=1)))]
            for k in samples[piece[samples] == index].tolist()
        ]
        found.append(RateBreak(index, np.asarray(at, dtype=np.float64)))
    return found


def _slowed_near(
    grids: Sequence[FloatArray],
    scales: Sequence[FloatArray],
    breaks: Sequence[RateBreak],
    optimal: OptimalTiming,
    caps_m_s: Sequence[float],
) -> list[FloatArray]:
    """The pieces' speed-cap shares near where a rate broke, slowed down.

    Within ``SLOW_REACH_M`` of each, the cap becomes ``SLOWDOWN`` of the speed the law
    had there (the law may have gone slower than its cap, held by the acceleration).
    """
    scaled = [v.copy() for v in scales]
    for found in breaks:
        index, grid = found.piece, grids[found.piece]
        near = np.zeros(len(grid), dtype=bool)
        for s in found.s_m.tolist():
            near |= np.abs(grid - s) <= SLOW_REACH_M
        law = optimal.laws[index]
        speed = np.interp(grid, law.s_m, law.rate_m_s) / caps_m_s[index]
        slower = np.maximum(SLOWDOWN * np.minimum(scaled[index], speed), 1e-3)
        scaled[index][near] = slower[near]
    return scaled


RATES = frozenset({"velocity", "acceleration", "jerk", "effort rate"})
"""The limits a slower time law helps."""
