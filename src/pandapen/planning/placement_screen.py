"""A placement's candidate screened in a fraction of a second, or planned fully.

Each candidate (``placement.candidates``) is screened in a fraction of a second
(``screen``): the drawing fits the board, its path is within the arm's reach, inverse
kinematics puts the pen on the drawing's four corners and centre within the position
limits (the widest margin over four pen rolls), and one coarse seven-joint trace follows
the whole drawing from its start. The best screened candidates (by their worst margin)
are then planned as ``draw`` plans them (``plan_drawing``), which says whether every
limit holds and how long the drawing takes. The jobs are small and picklable (the
drawing, the board, the options): a process pool or a Dask cluster runs them
(``planning.sweep``), each worker loading its model once.
"""

from __future__ import annotations

import functools
import math
from dataclasses import replace
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.drawing import Drawing
from pandapen.errors import PandapenError
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.planning.placement import Candidate, PlacementRow

__all__ = ["SCREEN_ROLLS_RAD", "SCREEN_STEP_M", "SPREAD_GUESSES", "Job", "evaluate", "screen"]

SCREEN_ROLLS_RAD = tuple(math.radians(d) for d in (0.0, 90.0, 180.0, 270.0))
"""Pen rolls the corners are solved for."""
SCREEN_STEP_M = 0.004
"""The coarse trace's step along the drawing [m]."""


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
