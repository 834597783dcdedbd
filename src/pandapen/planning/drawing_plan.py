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
from typing import Any

import numpy as np

from pandapen._validation import FloatArray, finite_float, nonnegative_float, of_type
from pandapen.checks.collisions import DEFAULT_FLOOR_Z_M
from pandapen.checks.statics import Wrench
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InfeasibleError, InvalidParameterError
from pandapen.path.drawing_path import drawing_path, force_ramp_s, geometric_path, segments
from pandapen.path.pen_path import PenPath
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.planning.approach import (
    DEFAULT_HOVER_M,
    READY_POSE_RAD,
    Move,
    plan_approach,
    plan_retreat,
)
from pandapen.planning.board_checks import (
    check_length,
    check_on_board,
    check_path_reach,
    facing_away,
)
from pandapen.planning.drawing_start import FINE_STEP_M, search_drawing_start
from pandapen.planning.locked_start import DEFAULT_ROLLS_RAD, given_drawing_start, locked_start
from pandapen.planning.result import Plan
from pandapen.planning.start_search import StartChoice
from pandapen.planning.sweep import Sweep
from pandapen.planning.timed_plans import capped_plan, followed, optimal_plan
from pandapen.robot.loading import load_model
from pandapen.robot.model import PenModel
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
    jobs: int | None = 1,
    scheduler: str | None = None,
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
        jobs: Local processes for the plan's independent jobs, once the start is found:
            the time-optimal law's pieces (timed, and their rates predicted), the
            samples' poses on the joint path, the approach and the retreat. 1 runs them
            here, None on every core; the plan is the same either way.
        scheduler: A Dask scheduler's address (``tcp://HOST:PORT``) to run them on
            instead (``planning.sweep``).

    Returns:
        The plan (check ``plan.feasible``: the best start found is planned even when it
        breaks a limit, and says which).

    Raises:
        InvalidParameterError: On a bad option.
        ConnectionFailedError: If the scheduler cannot be reached.
        MissingDependencyError: If a scheduler is given without ``distributed``.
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
    sweep = Sweep(jobs, scheduler)
    wrench = Wrench(force * board.normal_in_world)
    arm = (pen_length_m, pen_mass_kg, geometry, robot)
    seven = load_model(pen_length_m, pen_mass_kg, {}, geometry, robot=robot)
    check_on_board(board, drawing)
    pieces = segments(board, drawing, timing)
    check_path_reach(seven, geometric_path(board, drawing, timing, 0.0, 0.01, pieces))
    check_length(board, drawing, timing, force)
    stage = progress or (lambda _: None)
    with sweep:  # entered first: a scheduler that cannot be reached says so at once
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
            plan = capped_plan(
                model, pieces, speeds, follow, choice, wrench, drawing, board, timing, roll,
                bands, (grids, geometric.q_rad), sweep.map,
            )  # fmt: skip
        elif timing.law == "constant":
            path = drawing_path(
                board, drawing, timing, roll, pieces=pieces, force_ramp_s=force_ramp_s(force)
            )
            trace = followed(follow, path, choice)
            plan = Plan(model, trace, choice, wrench, drawing, timing, None, None, *bands)
        else:
            known = None if geometric is None else geometric.q_rad
            plan = optimal_plan(
                model, q_start, roll, board, drawing, timing, wrench, choice, follow, bands,
                known, sweep.map,
            )  # fmt: skip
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
        approach, retreat = sweep.map(
            planned_move,
            [
                (plan_approach, model, from_rad, q[0], board, moves),
                (plan_retreat, model, q[-1], from_rad, board, moves),
            ],
        )
        return _with(plan, approach=approach, retreat=retreat)


Configuration = Sequence[float] | FloatArray
MoveJob = tuple[Callable[..., Move], PenModel, Configuration, Configuration, Board, dict[str, Any]]
"""A move to plan: ``plan_approach`` or ``plan_retreat``, its model, its two
configurations [rad], the board and its options."""


def planned_move(job: MoveJob) -> Move:
    """The approach or the retreat of a job, wherever it runs."""
    planner, model, q_from, q_to, board, options = job
    return planner(model, q_from, q_to, board, **options)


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
