"""A drawing's time law on its traced joint path, slowed where a rate breaks at the rate.

``capped_plan`` times the pieces at constant pen speed, each capped where a joint or the
conditioning demands (``timing.caps``); ``optimal_plan`` times them time-optimally within
every joint limit (``timing.optimal``). Either is then sampled at the plan's rate on the
joint path its laws were found on (``tracking.along``) and checked: where a joint rate
still breaks a limit the 1 mm grid did not show, the pieces there are slowed down and
timed again.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from pandapen._jobs import JobMap, in_order
from pandapen._validation import FloatArray
from pandapen.checks.statics import Wrench
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InfeasibleError, TrackingError
from pandapen.path.drawing_path import drawing_path, force_ramp_s, segments
from pandapen.path.pen_path import PenPath
from pandapen.path.segments import Segment
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.planning.drawing_start import FINE_STEP_M
from pandapen.planning.result import Plan
from pandapen.planning.start_search import StartChoice
from pandapen.robot.model import PenModel
from pandapen.timing.caps import PieceSpeed
from pandapen.tracking.trace import Trace

if TYPE_CHECKING:
    from pandapen.timing.optimal import OptimalTiming
    from pandapen.timing.prediction import RateBreak

__all__ = ["capped_plan", "followed", "optimal_plan"]

MAX_SLOWDOWNS = 4
SLOWDOWN = 0.75
"""A piece where a rate breaks is slowed down by this factor, at most 4 times."""
MAX_PREDICTED_SLOWDOWNS = 8
"""The optimal law is slowed down where its joint path predicts a rate breaks, at most 8
times (``timing.prediction``)..."""
MAX_LOCAL_SLOWDOWNS = 3
"""...and where the tracked path's samples break one, at most 3 times."""


def followed(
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


def capped_plan(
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
    run: JobMap = in_order,
) -> Plan:
    """The constant-speed law at the pieces' capped speeds, slowed where a rate still breaks.

    The timed path goes along the joint path the caps were found on (``joint_path``: the
    pieces' grids and q on them, read by ``tracking.along``, all samples at once), so
    that timing it again costs no step-by-step tracking at the sample rate. Where the
    joint path bends sharply, the joint rates at the path's sample rate can still break
    a limit the 1 mm grid did not show: the pieces where one breaks are slowed by
    ``SLOWDOWN`` and the drawing timed again, at most ``MAX_SLOWDOWNS`` times. ``run``
    runs the samples' poses (``tracking.along``).
    """
    from pandapen.timing.caps import capped_laws, slowed

    speeds = list(speeds)
    ramp = force_ramp_s(float(wrench.force_in_world_N @ board.normal_in_world))
    for attempt in range(MAX_SLOWDOWNS + 1):
        laws = capped_laws(pieces, speeds, timing.rate_hz)
        path = drawing_path(board, drawing, timing, roll, laws, pieces=pieces, force_ramp_s=ramp)
        trace = _along(model, path, *joint_path, lambda timed: followed(follow, timed, choice), run)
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


def optimal_plan(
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
    run: JobMap = in_order,
) -> Plan:
    """The time-optimal law, its pieces slowed down where a joint rate breaks at the rate.

    Where the 1 kHz samples still break a rate limit (a velocity, acceleration, jerk or
    torque rate the grid did not show), the pieces around them get ``SLOWDOWN`` of their
    speed caps and acceleration limits and only they are timed again, at most
    ``MAX_LOCAL_SLOWDOWNS`` times; the others keep their laws.

    ``geometric_q``: the joint path already tracked on the drawing's 1 mm grid (the
    start search's), reused rather than tracked again. ``run`` runs the pieces' timings
    and predictions, which are independent (``pandapen._jobs``).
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
            model, q_start, board, drawing, timing, roll, force, joint_path, scales, optimal,
            run,
        )  # fmt: skip
        assert optimal.q_grid_rad is not None
        breaks = predicted_breaks(
            model, pieces, grids, optimal.q_grid_rad, optimal.laws, timing.rate_hz, pushed,
            optimal.retimed, run,
        )  # fmt: skip
        if not breaks:
            break
        scales = _slowed_near(grids, scales, breaks, optimal, caps)
    for slowdowns in range(MAX_LOCAL_SLOWDOWNS + 1):
        if slowdowns:
            optimal = optimal_laws(
                model, q_start, board, drawing, timing, roll, force, joint_path, scales,
                optimal, run,
            )  # fmt: skip
        assert optimal is not None
        path = drawing_path(
            board, drawing, timing, roll, optimal.laws, force_ramp_s=force_ramp_s(force),
            pieces=pieces,
        )  # fmt: skip
        trace = _along(model, path, grids, optimal.q_grid_rad, track, run)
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
    run: JobMap = in_order,
) -> Trace:
    """The timed path on the joint path its laws were found on (``tracking.along``).

    With a joint locked, or where a sample cannot be corrected onto the pen's pose from
    there, it is tracked step by step (``track``) instead.
    """
    if q_grid_rad is None or len(model.free_indices) != 7:
        return track(path)
    from pandapen.tracking.along import track_along

    try:
        return track_along(model, path, grids, q_grid_rad, run=run)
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
