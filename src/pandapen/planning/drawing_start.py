"""Where a seven-joint drawing starts: a search over the pen's roll and the arm's self-motion.

The candidates are ``start_candidates``' (rolls, and joint 3 held across its range); when
no start found so holds, ``wider_start_candidates``' as well (all seven joints from many
random guesses). From each distinct configuration the search tracks the whole drawing on
a coarse grid of its arc length with all seven joints, and ranks the starts by their
worst margin over the drawing: to the position limits, to the velocity limits at the
drawing's speeds (where the drawing is slowed instead, a start that needs it less is
better) and to the conditioning's halt band, preferring, among starts whose margins are
alike, one near the rest pose (a short approach). The best are confirmed on the fine
grid; a start beyond the halt band is kept only when none below it exists.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import (
    BoundHeldError,
    InfeasibleError,
    InvalidParameterError,
    PandapenError,
    TrackingError,
)
from pandapen.path.drawing_path import geometric_path, segments
from pandapen.path.pen_path import PenPath
from pandapen.path.segments import Segment
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.planning.start_candidates import (
    LOCK_VALUES_RAD,
    ROLLS_RAD,
    WIDER_GUESSES,
    start_candidates,
    wider_start_candidates,
)
from pandapen.planning.start_scores import StartScore, start_score
from pandapen.planning.start_search import StartChoice
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.square import DEFAULT_MAX_POSITION_ERROR_M
from pandapen.tracking.trace import Trace
from pandapen.tracking.track import track

__all__ = ["COARSE_STEP_M", "FINE_STEP_M", "DrawingStart", "search_drawing_start"]

COARSE_STEP_M = 0.004
"""Arc length between the samples the search tracks every candidate on [m]."""
COARSE_ERROR_M = 3e-3
"""How far the pen may stray from the path on the coarse grid, uncorrected [m]."""
FINE_STEP_M = 1e-3
"""Arc length between the samples the chosen start is confirmed on [m]."""
CONFIRMED = 6
"""Candidates confirmed on the fine grid, best first, before settling."""
SCREEN_BYTES = 2.5e8
"""The most memory the coarse traces screened at once may take [bytes]: a long drawing's
candidates are followed in batches of this size, each scored and let go."""
TRACE_BYTES_PER_SAMPLE = 8 * (6 * 7 + 6 * 7 + 6 + 3 + 7 + 7 + 1)
"""What a trace keeps per sample: its Jacobian, task rows, errors, pen axis, joints and
steps, and position error, as float64 [bytes]."""


@dataclass(frozen=True)
class DrawingStart:
    """The chosen start of a seven-joint drawing.

    Attributes:
        q_rad: The start configuration [rad].
        roll_rad: The pen's roll about its axis there [rad].
        choice: How it was chosen, for the user.
        geometric: The drawing tracked from it on the fine grid of its arc length
            (``FINE_STEP_M``): the joint path q(s) the time laws use.
        feasible: Whether it keeps the drawing inside the position limits and below
            the halt band (False: the best found, which fails).
    """

    q_rad: FloatArray
    roll_rad: float
    choice: StartChoice
    geometric: Trace
    feasible: bool


def search_drawing_start(
    model: PenModel,
    board: Board,
    drawing: Drawing,
    timing: StrokeTiming,
    *,
    rest_rad: Sequence[float] | None,
    halt_condition: float,
    rolls_rad: Sequence[float] = ROLLS_RAD,
    seed: int = 0,
    moves: Callable[[FloatArray, FloatArray], str | None] | None = None,
) -> DrawingStart:
    """The start from which the drawing keeps the widest margins, all seven joints free.

    Args:
        model: The seven-joint model (no joint locked).
        board: The board.
        drawing: The drawing.
        timing: Its lift and speeds (the pen's speeds decide the velocity margins).
        rest_rad: Where the arm rests before (starts near it are preferred), or None.
        halt_condition: The conditioning's halt band (starts below it are preferred).
        rolls_rad: Pen rolls to start from [rad].
        seed: Seed of the random guesses (the search is deterministic).
        moves: What fails first on the moves to a start and from the drawing's end
            (given the two configurations), or None when they hold: among starts whose
            drawing holds, one whose moves hold too is preferred.

    Returns:
        The start: the best candidate confirmed on the fine grid, or, when none keeps
        the limits, the best that fails (``feasible`` False).

    Raises:
        InvalidParameterError: If the model locks a joint.
        InfeasibleError: If no configuration reaches the pen's first pose at all, or the
            drawing cannot be tracked from any that does.
    """
    if len(model.free_indices) != len(JOINT_NAMES):
        raise InvalidParameterError("model", repr(model), "a model with all seven joints free")
    pieces = segments(board, drawing, timing)
    coarse = geometric_path(board, drawing, timing, 0.0, COARSE_STEP_M, pieces)
    rest = None if rest_rad is None else np.asarray(rest_rad, dtype=np.float64)
    candidates = start_candidates(model, board, coarse, rolls_rad, rest, seed)
    widened = not candidates
    if widened:
        candidates = wider_start_candidates(model, board, coarse, rolls_rad, [], seed)
    if not candidates:
        raise InfeasibleError(
            "no configuration puts the pen above the first stroke pointing into the board: "
            f"0 configurations reaching the pen pose found ({len(rolls_rad)} rolls, "
            f"{len(LOCK_VALUES_RAD)} joint-3 values, {WIDER_GUESSES} free guesses per roll)"
        )
    # Screened first with traces that stop where the path runs into a joint's bound (no
    # margin there: such a start ranks below any that keeps inside); those are followed
    # to the end only when no other start keeps inside the limits and below the halt band.
    scored, furthest, held = _screen(
        model, coarse, candidates, pieces, timing, rest, halt_condition, True
    )
    if not any(key[0] and key[1] for key, _, _ in scored):
        # None holds: the self-motion sampled more widely (every joint free, from random
        # guesses), then the starts held at a bound followed to the end.
        wider = (
            []
            if widened
            else wider_start_candidates(model, board, coarse, rolls_rad, candidates, seed)
        )
        candidates += wider
        more, further, more_held = _screen(
            model, coarse, wider, pieces, timing, rest, halt_condition, True
        )
        scored += more
        furthest = _further(furthest, further)
        if not any(key[0] and key[1] for key, _, _ in scored):
            more, further, _ = _screen(
                model, coarse, held + more_held, pieces, timing, rest, halt_condition, False
            )
            scored += more
            furthest = _further(furthest, further)
    if not scored:
        where = ""
        if furthest is not None:
            uv, _ = board.to_board(coarse.position_in_world[furthest.sample])
            where = (
                f"; the one that goes furthest stops at (u, v) = ({uv[0] * 1e3:.0f}, "
                f"{uv[1] * 1e3:.0f}) mm on the board: {furthest.reason}"
            )
        raise InfeasibleError(
            f"no start keeps the drawing within the joint limits: it cannot be followed from "
            f"any of the {len(candidates)} configurations that put the pen above its first "
            f"stroke{where}"
        )
    scored.sort(key=lambda item: item[0], reverse=True)
    fine_path = geometric_path(board, drawing, timing, 0.0, FINE_STEP_M, pieces)
    best: tuple[tuple[bool, bool, bool, float], FloatArray, float, Trace, StartScore] | None = None
    ranked = scored[:CONFIRMED]
    traces = [_trace(model, fine_path, ranked[0][1], correct=True)]  # the best mostly holds
    for index, (_, q, roll) in enumerate(ranked):
        if index == 1:  # it did not: the others followed at once
            traces += _traces(model, fine_path, [item[1] for item in ranked[1:]], correct=True)
        trace = traces[index]
        if not isinstance(trace, Trace):
            continue
        score = start_score(model, trace, pieces, FINE_STEP_M, timing, rest)
        inside, below, margin = score.key(halt_condition)
        clear = inside and below and (moves is None or moves(q, trace.q_rad[-1]) is None)
        key = (inside, below, clear, margin)
        if best is None or key > best[0]:
            best = (key, q, roll, trace, score)
        if clear:
            break
    if best is None:
        raise InfeasibleError(
            "the drawing cannot be followed to 1e-9 m from any of the best starts found"
        )
    key, q, roll, trace, score = best
    feasible = key[0] and key[1]
    holding = sum(1 for item in scored if item[0][0] and item[0][1])
    reason = (
        f"all seven joints, the pen's roll free: of {len(candidates)} configurations that put "
        f"the pen above the first stroke pointing into the board ({len(rolls_rad)} rolls, "
        f"the arm's self-motion), {holding} {'keeps' if holding == 1 else 'keep'} the drawing "
        f"inside the position limits and below the halt band; this one has the widest "
        f"margins: {score.margin_rad:.3f} rad to the position limits ({score.margin_joint}), "
        f"peak speed {score.speed_use:.0%} of the limits, condition number at most "
        f"{score.condition_max:.3g}"
        + ("" if rest is None else f", {score.distance_rad:.2f} rad from the rest pose")
    )
    choice = StartChoice(
        q, 0, score.margin_rad, score.margin_joint, score.speed_use, score.condition_max,
        len(candidates), holding, reason,
    )  # fmt: skip
    return DrawingStart(q, roll, choice, trace, feasible)


def _screen(
    model: PenModel,
    coarse: PenPath,
    candidates: Sequence[tuple[FloatArray, float]],
    pieces: Sequence[Segment],
    timing: StrokeTiming,
    rest: FloatArray | None,
    halt: float,
    stop_early: bool,
) -> tuple[
    list[tuple[tuple[bool, bool, float], FloatArray, float]],
    TrackingError | None,
    list[tuple[FloatArray, float]],
]:
    """The candidates' coarse traces scored, the furthest failure, the starts held.

    The candidates are followed at once, in batches of at most ``SCREEN_BYTES`` of traces
    (all of them but for a drawing of many metres).

    Returns:
        Each candidate whose trace holds, scored; of those that failed, the trace that
        went furthest; and the candidates stopped where they ran into a joint's bound
        (``stop_early``).
    """
    scored: list[tuple[tuple[bool, bool, float], FloatArray, float]] = []
    furthest: TrackingError | None = None
    held: list[tuple[FloatArray, float]] = []
    size = max(1, int(SCREEN_BYTES // (coarse.samples * TRACE_BYTES_PER_SAMPLE)))
    for first in range(0, len(candidates), size):
        batch = candidates[first : first + size]
        traces = _traces(model, coarse, [q for q, _ in batch], correct=False, stop_early=stop_early)
        for (q, roll), trace in zip(batch, traces, strict=True):
            if isinstance(trace, BoundHeldError):
                held.append((q, roll))
                continue
            if isinstance(trace, TrackingError):
                if furthest is None or trace.sample > furthest.sample:
                    furthest = trace
                continue
            if trace is not None:
                score = start_score(model, trace, pieces, COARSE_STEP_M, timing, rest)
                scored.append((score.key(halt), q, roll))
        del traces  # scored: the next batch's traces replace these
    return scored, furthest, held


def _further(a: TrackingError | None, b: TrackingError | None) -> TrackingError | None:
    """Of two failed traces (or None), the one that went further along the path."""
    if a is None or (b is not None and b.sample > a.sample):
        return b
    return a


def _trace(
    model: PenModel, path: PenPath, q: FloatArray, *, correct: bool, stop_early: bool = False
) -> Trace | TrackingError | None:
    """The path tracked from ``q`` with seven joints, or why it cannot be (None: no why).

    Uncorrected (a coarse screening trace), the pen may stray ``COARSE_ERROR_M`` from the
    path: its feedback alone lags through a tight bend at a coarse step.
    """
    error_m = DEFAULT_MAX_POSITION_ERROR_M if correct else COARSE_ERROR_M
    try:
        return track(
            model, path, q_start=q, correct=correct, velocity_limited=False,
            max_position_error_m=error_m, stop_early=stop_early,
        )  # fmt: skip
    except TrackingError as error:
        # Returned, not raised: without its frames, which hold the whole trace's arrays.
        return error.with_traceback(None)
    except PandapenError:
        return None


def _traces(
    model: PenModel,
    path: PenPath,
    starts: Sequence[FloatArray],
    *,
    correct: bool,
    stop_early: bool = False,
) -> list[Trace | TrackingError | None]:
    """``_trace`` from every start, all followed at once (``track_redundant_many``)."""
    from pandapen.tracking.batch import track_redundant_many

    error_m = DEFAULT_MAX_POSITION_ERROR_M if correct else COARSE_ERROR_M
    try:
        found = track_redundant_many(
            model, path, starts, correct=correct, velocity_limited=False,
            max_position_error_m=error_m, stop_early=stop_early,
        )  # fmt: skip
    except PandapenError:
        return [None] * len(starts)
    return [r if isinstance(r, Trace | TrackingError) else None for r in found]
