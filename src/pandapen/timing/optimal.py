"""The time-optimal drawing: TOPP-RA on every piece, strokes and hops alike.

Each piece is a geometric path q(s) in joint space (the pen-tip curve tracked at every
millimetre of arc length, through a cubic spline) to which the ``toppra`` package gives
the fastest time law within the joint velocity, acceleration and torque limits (the
torque with the pen's force on the strokes, ``rnea - J^T F``) and a speed cap (the pen
speed on the strokes, Franka's Cartesian speed limit times the speed factor off them),
from rest to rest. TOPP-RA's acceleration is piecewise constant, so its jerk is unbounded: the time
law s(t) is then smoothed by a moving average as long as the acceleration's largest jump
needs to keep the jerk within Franka's limits (which also makes both ends rest with zero
acceleration), and the acceleration limits given to TOPP-RA keep a margin for it.
A hop between two strokes is one piece: the arm does not stop in the air. Pieces whose
samples still break a limit at the final rate are slowed down and timed again.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._jobs import JobMap, in_order
from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InfeasibleError, InvalidParameterError
from pandapen.path.drawing_path import SegmentLaw, geometric_path, grid_count, segments
from pandapen.path.pen_path import PenPath
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.robot.limits import published_limits
from pandapen.robot.model import PenModel
from pandapen.timing.constraints import (
    bend_caps,
    path_dynamics,
    toppra_package,
    torque_constraint,
    turning_constraint,
    velocity_constraint,
)

__all__ = [
    "OptimalTiming",
    "optimal_laws",
    "scaled_limits",
    "speed_cap_m_s",
    "timed_piece",
    "toppra_law",
]

GRID_STEP_M = 1e-3
"""Arc length between the gridpoints TOPP-RA works on [m]."""
ACCELERATION_MARGIN = 0.95
"""Share of the (scaled) acceleration limits TOPP-RA may use; the rest absorbs smoothing."""
JERK_MARGIN = 1.0
"""Share of the jerk and torque-rate budgets the smoothing is sized for."""
LAW_CEILING = 0.85
"""Share of the published joint limits a law is made to at most, whatever the speed factor:
the 1 kHz samples are held to 0.9 of them (``timing.prediction.MARGIN``), and the
samples between the grid's points and the smoothing's onset need the rest. Without it, a
speed factor near 1 gave laws whose samples broke the prediction's margin everywhere, and
slowing them down there made k = 1 slower than k = 0.5. (The torque rate, which no speed
factor scales, keeps its whole limit: its breaks are the bends', ``bend_caps``.)"""
CARTESIAN_SPEED_M_S = 1.7
"""Franka's Cartesian speed limit [m/s]: off the board, the pen goes at most this times
the speed factor."""


@dataclass(frozen=True)
class OptimalTiming:
    """How long each part of the time-optimal drawing takes.

    Attributes:
        laws: One time law per segment.
        stroke_duration_s: Time on the strokes after smoothing [s].
        toppra_duration_s: TOPP-RA's own time on the strokes, before smoothing [s].
        travel_duration_s: Time of the pen-up moves (lowering, hops, lifting) [s].
        scales: Each piece's slow-down: the share of its speed cap kept at each point of
            its grid (1 where nothing broke).
        toppra_s: TOPP-RA's own time on each piece [s].
        q_grid_rad: The joint path the laws were found on, the pieces' grids one after
            the other, (K, 7) [rad].
        retimed: The pieces this call timed (the others kept the laws of the one before).
    """

    laws: tuple[SegmentLaw, ...]
    stroke_duration_s: float
    toppra_duration_s: float
    travel_duration_s: float
    scales: tuple[FloatArray, ...] = ()
    toppra_s: tuple[float, ...] = ()
    q_grid_rad: FloatArray | None = None
    retimed: tuple[int, ...] = ()


def optimal_laws(
    model: PenModel,
    q_start: FloatArray,
    board: Board,
    drawing: Drawing,
    timing: StrokeTiming,
    roll_rad: float,
    pen_force_N: float,
    track: Callable[[PenPath], FloatArray],
    scales: Sequence[FloatArray] | None = None,
    previous: OptimalTiming | None = None,
    run: JobMap = in_order,
) -> OptimalTiming:
    """The time-optimal law of every segment of a drawing.

    Args:
        model: The model the drawing is tracked with.
        q_start: Its start configuration [rad].
        board: The board.
        drawing: The drawing.
        timing: Lift, pen speed cap, rate and speed factor.
        roll_rad: The pen's roll [rad].
        pen_force_N: The pen's push on the board while down [N].
        track: Joint positions (N + 1, 7) [rad] of a pen path tracked from ``q_start``.
        scales: Each piece's slow-down, one share 0 < share <= 1 per point of its grid:
            its speed cap there times it (where a limit broke at the sample rate); 1 by
            default.
        previous: The laws found before for the same drawing and timing: the pieces whose
            scale has not changed keep theirs, and the joint path is reused.
        run: Runs the pieces' TOPP-RA (independent of each other): here in order by
            default, or on a pool (``planning.sweep.Sweep.map``); the laws are the same.

    Returns:
        The laws and their durations.

    Raises:
        MissingDependencyError: If toppra or ruckig is not installed.
        InfeasibleError: If TOPP-RA finds no time law within the limits for a stroke.
    """
    pieces = segments(board, drawing, timing)
    grids = [piece.grid(GRID_STEP_M) for piece in pieces]
    shares = [np.ones(len(g)) for g in grids] if scales is None else list(scales)
    if [len(v) for v in shares] != [len(g) for g in grids] or not all(
        np.all((v > 0.0) & (v <= 1.0)) for v in shares
    ):
        raise InvalidParameterError("scales", len(shares), "a share in (0, 1] per grid point")
    if previous is not None and previous.q_grid_rad is not None:
        q = previous.q_grid_rad
    else:
        q = track(geometric_path(board, drawing, timing, roll_rad, GRID_STEP_M, pieces))
    velocity, acceleration, jerk = scaled_limits(model, timing.speed_factor)
    wrench = np.concatenate([pen_force_N * board.normal_in_world, np.zeros(3)])
    free = np.zeros(6)
    kept: dict[int, tuple[SegmentLaw, float]] = {}
    jobs: dict[int, PieceJob] = {}
    row = 0
    for index, piece in enumerate(pieces):
        count = grid_count(piece, GRID_STEP_M)
        q_piece = q[row : row + count]
        row += count - 1
        share = shares[index]
        if (
            previous is not None
            and previous.scales
            and np.array_equal(previous.scales[index], share)
        ):
            kept[index] = (previous.laws[index], previous.toppra_s[index])
            continue
        jobs[index] = (
            model,
            grids[index],
            f"stroke {piece.stroke}" if piece.pen_down else "a pen-up move",
            q_piece,
            (velocity, acceleration, jerk),
            wrench if piece.pen_down else free,
            share * (piece.speed if piece.touch else speed_cap_m_s(piece.pen_down, timing)),
            timing.rate_hz,
        )
    kept.update(zip(jobs, run(timed_piece, list(jobs.values())), strict=True))
    laws = [kept[index][0] for index in range(len(pieces))]
    raws = [kept[index][1] for index in range(len(pieces))]
    rate = timing.rate_hz
    down = [p.pen_down for p in pieces]
    strokes = sum(len(w.s_m) - 1 for w, d in zip(laws, down, strict=True) if d)
    travel = sum(len(w.s_m) - 1 for w, d in zip(laws, down, strict=True) if not d)
    toppra_s = sum(r for r, d in zip(raws, down, strict=True) if d)
    return OptimalTiming(
        tuple(laws), strokes / rate, toppra_s, travel / rate, tuple(shares), tuple(raws), q,
        tuple(jobs),
    )  # fmt: skip


PieceJob = tuple[
    PenModel,
    FloatArray,
    str,
    FloatArray,
    tuple[FloatArray, FloatArray, FloatArray],
    FloatArray,
    "float | FloatArray",
    float,
]
"""One piece's TOPP-RA: ``toppra_law``'s arguments, small and picklable."""


def timed_piece(job: PieceJob) -> tuple[SegmentLaw, float]:
    """``toppra_law`` of one piece's job, wherever it runs."""
    return toppra_law(*job)


def speed_cap_m_s(pen_down: bool, timing: StrokeTiming) -> float:
    """The pen's speed cap of the optimal law [m/s].

    The pen speed on the board; off it, Franka's Cartesian limit times the speed factor.
    """
    return timing.pen_speed_m_s if pen_down else CARTESIAN_SPEED_M_S * timing.speed_factor


def scaled_limits(
    model: PenModel, speed_factor: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Joint velocity (the model's), acceleration and jerk limits (Franka's), times k."""
    published = published_limits(model.robot)
    return (
        speed_factor * np.asarray(model.velocity_limits_rad_s),
        speed_factor * np.asarray(published.qdd_max_rad_s2),
        speed_factor * np.asarray(published.jerk_max_rad_s3),
    )


def toppra_law(
    model: PenModel,
    s_grid: FloatArray,
    what: str,
    q: FloatArray,
    limits_k: tuple[FloatArray, FloatArray, FloatArray],
    wrench: FloatArray,
    speed_cap_m_s: float | FloatArray,
    rate_hz: float,
) -> tuple[SegmentLaw, float]:
    """TOPP-RA on a piece's curve from rest to rest, then the smoothing.

    Args:
        model: The model.
        s_grid: Arc lengths along the curve from 0 to its length, increasing, (n,) [m].
        what: Its name, for the messages.
        q: Full joint configurations at those arc lengths, (n, 7) [rad].
        limits_k: Joint velocity, acceleration and jerk limits, already scaled.
        wrench: The board's wrench on the pen, (6,) [N, Nm] (zeros off the board).
        speed_cap_m_s: Largest pen speed, or one at each grid point [m/s].
        rate_hz: Sample rate of the law [Hz].

    Returns:
        The smoothed law, and TOPP-RA's own duration [s].
    """
    published = published_limits(model.robot)
    velocity = np.minimum(limits_k[0], LAW_CEILING * np.asarray(model.velocity_limits_rad_s))
    acceleration = np.minimum(
        ACCELERATION_MARGIN * limits_k[1], LAW_CEILING * np.asarray(published.qdd_max_rad_s2)
    )
    jerk = np.minimum(limits_k[2], LAW_CEILING * np.asarray(published.jerk_max_rad_s3))
    torque_rate = np.asarray(published.tau_rate_max_Nm_s)
    toppra = toppra_package()
    toppra.setup_logging("CRITICAL")
    s_grid = np.asarray(s_grid, dtype=np.float64)
    length_m = float(s_grid[-1])
    # The path's last coordinate is s itself: its velocity limit is the pen speed cap.
    path = toppra.SplineInterpolator(s_grid, np.column_stack([q, s_grid]))
    q_s, q_ss = path(s_grid, 1)[:, :7], path(s_grid, 2)[:, :7]
    dynamics = path_dynamics(model, q, q_s, q_ss, wrench)
    caps = bend_caps(model, q, s_grid, q_ss, dynamics, jerk, speed_cap_m_s, torque_rate)
    limits = [
        velocity_constraint(model, q, q_s, velocity, caps),
        toppra.constraint.JointAccelerationConstraint(np.r_[acceleration, 1e9]),
        torque_constraint(dynamics, np.asarray(model.effort_limits_Nm, dtype=np.float64)),
        turning_constraint(model, q, q_ss, dynamics, caps, jerk, torque_rate),
    ]
    instance = toppra.algorithm.TOPPRA(limits, path, gridpoints=s_grid, solver_wrapper="seidel")
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)  # (sdd, sd, v)
    if sd is None or not np.all(np.isfinite(sd)):
        raise InfeasibleError(f"TOPP-RA finds no time law within the limits for {what}")
    sd = np.maximum(sd, 0.0)
    ds = np.diff(s_grid)
    steps = 2.0 * ds / np.maximum(sd[:-1] + sd[1:], 1e-12)
    times = np.concatenate([[0.0], np.cumsum(steps)])
    sdd = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
    rate = rate_hz
    t = np.arange(math.ceil(times[-1] * rate) + 1) / rate
    i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, len(ds) - 1)
    tau = np.minimum(t - times[i], steps[i])
    s = np.minimum(s_grid[i] + sd[i] * tau + 0.5 * sdd[i] * tau**2, length_m)
    s_rate = np.maximum(sd[i] + sdd[i] * tau, 0.0)
    s_accel = sdd[i]
    # The largest jumps of the joint accelerations and of the inertial torques decide how
    # long the moving average must be for the jerk and the torque rate to stay bounded.
    qdd = np.abs(q_s[:-1] * sdd[:, None]) + np.abs(q_ss[:-1] * sd[:-1, None] ** 2)
    inertial = dynamics.a[:-1] * sdd[:, None] + dynamics.b[:-1] * sd[:-1, None] ** 2
    width_s = max(
        float((2.0 * qdd.max(axis=0) / (JERK_MARGIN * jerk)).max()),
        float((2.0 * np.abs(inertial).max(axis=0) / (JERK_MARGIN * torque_rate)).max()),
    )
    width = max(math.ceil(width_s * rate), 3)
    return _smoothed(s, s_rate, s_accel, width, length_m), float(times[-1])


def _smoothed(
    s: FloatArray, rate: FloatArray, accel: FloatArray, width: int, length: float
) -> SegmentLaw:
    """A moving average of ``width`` samples of the law, held at rest before and after.

    The averaged law's acceleration is a difference of rates over the window and its
    jerk a difference of accelerations: both bounded, and zero at both ends.
    """
    kernel = np.full(width, 1.0 / width)

    def average(values: FloatArray, before: float, after: float) -> FloatArray:
        padded = np.concatenate([np.full(width - 1, before), values, np.full(width - 1, after)])
        return np.convolve(padded, kernel, mode="valid")

    smooth = average(s, 0.0, length)
    smooth[0], smooth[-1] = 0.0, length
    return SegmentLaw(smooth, average(rate, 0.0, 0.0), average(accel, 0.0, 0.0))
