"""A drawing on a board to a checked motion: which model, which start, which tracker.

``plan_drawing`` makes the choices ``pandapen draw`` makes (the start configuration, its
pen roll, joint 3 locked or free, the time law) and returns a ``Plan``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence

import numpy as np

from pandapen._validation import FloatArray, finite_float, finite_vector, nonnegative_float
from pandapen.checks.collisions import DEFAULT_FLOOR_Z_M
from pandapen.checks.statics import Wrench
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InfeasibleError, InvalidParameterError, TrackingError
from pandapen.path.drawing_path import StrokeTiming, drawing_path
from pandapen.path.pen_path import PenPath
from pandapen.planning.approach import (
    DEFAULT_HOVER_M,
    READY_POSE_RAD,
    plan_approach,
    plan_retreat,
)
from pandapen.planning.result import Plan
from pandapen.planning.start_search import StartChoice, find_path_start
from pandapen.robot.model import JOINT_NAMES, PenModel, load_model
from pandapen.tracking.checks import check_reach
from pandapen.tracking.conditioning import (
    DEFAULT_HALT_CONDITION,
    DEFAULT_SLOWDOWN_CONDITION,
    condition_band,
)
from pandapen.tracking.start import START_TOLERANCE_M, START_TOLERANCE_RAD, solve_start
from pandapen.tracking.trace import Trace
from pandapen.tracking.track import track

__all__ = ["DEFAULT_ROLLS_RAD", "plan_drawing"]

DEFAULT_ROLLS_RAD = (0.0, 0.5 * math.pi, math.pi, -0.5 * math.pi)
"""Pen rolls about its own axis the start search tries for a drawing [rad]."""

MAX_SLOWDOWNS = 4
SLOWDOWN = 0.75
"""The optimal law is slowed down at most 4 times, by this factor of its speed factor."""

SHOULDER_IN_WORLD = np.array([0.0, 0.0, 0.333])
"""Joint 2's axis on the base's vertical: where a board's normal should point [m]."""
MILLIMETRE_LOOKING_M = 5.0
"""A board this far from the base was given in millimetres, most likely [m]."""

SCREENING_RATE_HZ = 25.0
"""Sample rate of the coarse drawing paths the start search traces [Hz]."""


def plan_drawing(
    drawing: Drawing,
    board: Board | None = None,
    timing: StrokeTiming | None = None,
    *,
    pen_force_N: float = 5.0,
    start: str | Sequence[float] = "auto",
    free_joint3: bool = False,
    pen_length_m: float = 0.1,
    pen_mass_kg: float = 0.0,
    geometry: str = "urdf",
    rolls_rad: Sequence[float] = DEFAULT_ROLLS_RAD,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
    robot: str = "panda",
    slowdown_condition: float = DEFAULT_SLOWDOWN_CONDITION,
    halt_condition: float = DEFAULT_HALT_CONDITION,
    from_rad: Sequence[float] | None = READY_POSE_RAD,
    hover_m: float = DEFAULT_HOVER_M,
) -> Plan:
    """Plan a drawing on a board: its pen path, a start, the trace, forces and checks.

    The pen points into the board along its normal; its roll about its own axis is free
    and chosen by the start search among ``rolls_rad`` (or taken from a given start).

    Args:
        drawing: Strokes in board coordinates [m], in drawing order.
        board: The board; the seed's by default.
        timing: Lift, speeds and sampling; ``StrokeTiming()`` by default.
        pen_force_N: How hard the pen presses while down [N]: the board pushes back with
            this force along its normal.
        start: ``"auto"`` (search) or a full start configuration [rad] within 5 mm and
            0.05 rad of the pen pose above the first stroke (it is refined onto it).
        free_joint3: Track with all seven joints from the start found with joint 3 locked.
        pen_length_m: Pen length [m].
        pen_mass_kg: Pen mass [kg].
        geometry: ``"urdf"`` or ``"seed-dh"``.
        rolls_rad: Pen rolls the start search tries [rad].
        floor_z_m: Height of the floor for the collision checks [m].
        robot: ``"panda"`` or ``"fr3"``: whose limits the plan keeps.
        slowdown_condition: Condition number where the slow-down band starts.
        halt_condition: Condition number beyond which the motion is infeasible (the
            start search prefers starts below it).
        from_rad: Where the arm rests before and after [rad]: the approach comes from
            it and the retreat goes back to it (``approach.plan_approach``); Franka's
            ready pose by default, None for no moves.
        hover_m: How far above the first and last strokes the moves meet the board's
            normal [m].

    Returns:
        The plan.

    Raises:
        InvalidParameterError: On a bad option.
        InfeasibleError: If the drawing is out of reach (naming the first point, in board
            coordinates) or no start keeps it inside the limits.
        TrackingError: If the path cannot be followed from the start.
    """
    board = Board() if board is None else board
    timing = StrokeTiming() if timing is None else timing
    force = nonnegative_float("pen_force", pen_force_N)
    floor = finite_float("floor_z", floor_z_m)
    slowdown, halt = condition_band(slowdown_condition, halt_condition)
    wrench = Wrench(force * board.normal_in_world)
    reference = load_model(
        pen_length_m=pen_length_m, pen_mass_kg=pen_mass_kg, geometry=geometry, robot=robot
    )
    choice = None
    # The start is searched on the constant-speed law (positions and speeds decide it).
    search = dataclasses.replace(timing, law="constant", rate_hz=min(timing.rate_hz, 200.0))
    _check_on_board(board, drawing)
    unrolled = drawing_path(board, drawing, search)  # where the pen goes, at most 200 Hz
    _check_reach(reference, unrolled)
    if isinstance(start, str):
        if start != "auto":
            raise InvalidParameterError("start", start, "auto or seven joint angles [rad]")
        rolls = [float(r) for r in rolls_rad]
        screening = dataclasses.replace(search, rate_hz=SCREENING_RATE_HZ)
        try:
            model, choice = find_path_start(
                [
                    unrolled if roll == 0.0 else drawing_path(board, drawing, search, roll)
                    for roll in rolls
                ],
                [drawing_path(board, drawing, screening, roll) for roll in rolls],
                what="the drawing",
                pose="above the first stroke pointing into the board",
                guesses_per_lock=4,
                lock_values_rad=[float(v) for v in np.linspace(-2.7, 2.7, 9)],
                pen_length_m=pen_length_m,
                pen_mass_kg=pen_mass_kg,
                geometry=geometry,
                robot=robot,
                halt_condition=halt,
            )
        except InfeasibleError as error:
            raise _facing_away(board, error) from None
        q_start, roll = choice.q_rad, rolls[choice.path_index]
    else:
        model, q_start, roll = _given_drawing_start(
            start, board, drawing, search, (pen_length_m, pen_mass_kg), geometry, robot
        )
    if free_joint3:
        model = load_model(
            pen_length_m=pen_length_m,
            pen_mass_kg=pen_mass_kg,
            locked_joints={},
            geometry=geometry,
            robot=robot,
        )

    def follow(path: PenPath) -> Trace:
        return track(model, path, q_start=q_start)

    bands = (floor, slowdown, halt)
    if timing.law == "constant":
        trace = follow(drawing_path(board, drawing, timing, roll))
        plan = Plan(model, trace, choice, wrench, drawing, timing, None, None, *bands)
    else:
        plan = _optimal_plan(
            model, q_start, roll, board, drawing, timing, wrench, choice, follow, bands
        )
    plan = dataclasses.replace(plan, pen_force_N=force)
    if from_rad is None:
        return plan
    used = plan.timing or timing
    moves = {
        "lift_m": used.lift_m,
        "hover_m": hover_m,
        "speed_factor": used.speed_factor,
        "rate_hz": used.rate_hz,
        "floor_z_m": floor,
    }
    q = plan.trace.q_rad
    return dataclasses.replace(
        plan,
        approach=plan_approach(model, from_rad, q[0], board, **moves),
        retreat=plan_retreat(model, q[-1], from_rad, board, **moves),
    )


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
) -> Plan:
    """The time-optimal law, slowed down while a joint rate limit is broken at the rate."""
    from pandapen.timing.optimal import optimal_laws

    force = float(wrench.force_in_world_N @ board.normal_in_world)
    effective = timing
    slowdowns = 0
    while True:
        optimal = optimal_laws(
            model, q_start, board, drawing, effective, roll, force, lambda p: track(p).q_rad
        )
        trace = track(drawing_path(board, drawing, effective, roll, optimal.laws))
        plan = Plan(model, trace, choice, wrench, drawing, effective, optimal, timing, *bands)
        rates = {"velocity", "acceleration", "jerk", "effort rate"}
        broken = [v for v in plan.feasibility.violations if v.quantity in rates]
        if not broken or slowdowns == MAX_SLOWDOWNS:
            return plan
        slowdowns += 1
        effective = dataclasses.replace(effective, speed_factor=SLOWDOWN * effective.speed_factor)


def _check_on_board(board: Board, drawing: Drawing) -> None:
    """Refuse a drawing whose ink would leave the board's plate, naming both sizes."""
    u0, v0, u1, v1 = drawing.bounds()
    width, height = board.size_m
    if max(-u0, u1) > 0.5 * width + 1e-9 or max(-v0, v1) > 0.5 * height + 1e-9:
        raise InvalidParameterError(
            "drawing",
            f"{(u1 - u0) * 1e3:.1f} x {(v1 - v0) * 1e3:.1f} mm",
            f"a drawing within the board's {width * 1e3:.0f} x {height * 1e3:.0f} mm "
            "(a smaller drawing, or the board's true size)",
        )


def _facing_away(board: Board, error: InfeasibleError) -> InfeasibleError:
    """``error``, saying the board's normal faces away when that is why nothing reaches."""
    towards = float(board.normal_in_world @ (SHOULDER_IN_WORLD - board.origin_in_world))
    if towards >= 0.0 or " 0 configurations" not in str(error):
        return error
    shown = ",".join(f"{v:.3g}" for v in -board.normal_in_world)
    return InfeasibleError(
        f"{error}; the board's normal points away from the robot (a board's normal points "
        f"from the board towards the arm): flip it ({shown}), or touch the board's points "
        "in the other order"
    )


def _check_reach(model: PenModel, path: PenPath) -> None:
    """Refuse a drawing whose path leaves the arm's reach, naming the first point."""
    try:
        check_reach(model, path)
    except TrackingError as exc:
        uv, height = path.board.to_board(path.position_in_world[exc.sample])
        origin = path.board.origin_in_world
        units = ""
        if np.abs(origin).max() > MILLIMETRE_LOOKING_M:
            units = (
                f" (board coordinates are in metres: {','.join(f'{v:g}' for v in origin)} "
                "looks like millimetres)"
            )
        raise InfeasibleError(
            f"the drawing is out of reach: the point (u, v) = ({uv[0] * 1e3:.1f}, "
            f"{uv[1] * 1e3:.1f}) mm on the board ({height * 1e3:.1f} mm above it): "
            f"{exc.reason}{units}"
        ) from None


def _given_drawing_start(
    start: Sequence[float],
    board: Board,
    drawing: Drawing,
    timing: StrokeTiming,
    pen: tuple[float, float],
    geometry: str,
    robot: str,
) -> tuple[PenModel, FloatArray, float]:
    """A user's start: the pen above the first stroke pointing into the board, any roll."""
    q = finite_vector("start", start, len(JOINT_NAMES))
    q3 = float(q[JOINT_NAMES.index("q3")])
    model = load_model(pen[0], pen[1], {"q3": q3}, geometry, robot=robot)
    position, rotation = model.pen_tip_pose(q)
    start_point = board.to_world(drawing.strokes[0][0], timing.lift_m)
    # The pen's roll is whatever q gives: the angle of its x axis from the board's up.
    roll = math.atan2(
        float(rotation[:, 0] @ board.right_in_world), float(rotation[:, 0] @ board.up_in_world)
    )
    distance = float(np.linalg.norm(position - start_point))
    tilt = float(np.arccos(np.clip(-rotation[:, 2] @ board.normal_in_world, -1.0, 1.0)))
    refined = None
    if distance <= START_TOLERANCE_M and tilt <= START_TOLERANCE_RAD:
        refined = solve_start(model, q, start_point, board.pen_rotation(roll))
    if refined is None:
        raise InvalidParameterError(
            "--start",
            ",".join(f"{v:g}" for v in q),
            f"a configuration with the pen tip {timing.lift_m * 1e3:g} mm above the first "
            f"stroke at ({', '.join(f'{v:.4f}' for v in start_point)}) m, pointing into the "
            f"board; this one puts it {distance:.3g} m away, {tilt:.3g} rad off the normal",
        )
    return model, refined, roll
