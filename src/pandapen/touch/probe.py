"""A probe's motions: to a hover pose above a point of the guessed board, and down slowly.

Each probe is planned and checked before it moves: a checked move from where the arm is
to the hover pose (``planning.approach.joined_move``: straight routes, or around what is
in the way), then the descent, a straight line down the guess's normal from the hover
height through the band where the board may be, at the probe's speed, tracked with every
joint and checked too (its contact with the board is the point of it, allowed).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.checks.move import MoveReport, check_move
from pandapen.drawing.board import Board
from pandapen.errors import InfeasibleError, InvalidParameterError
from pandapen.planning.approach import Move, first_feasible, joined_move
from pandapen.planning.pen_lines import straight_line
from pandapen.robot.model import PenModel
from pandapen.tracking.start import solve_starts

__all__ = ["ProbePath", "ProbeSettings", "probe_path"]

RATE_HZ = 1000.0
"""A Franka arm's control rate: the probe's samples [Hz]."""
DESCENT_ACCELERATION_M_S2 = 0.1
"""The descent's speed ramps at this [m/s^2]."""
ROLLS = 8
"""Pen rolls tried for the hover pose (the one nearest the arm's joints is kept)."""
LIMIT_MARGIN_RAD = 0.3
"""A hover pose this far from every position limit is preferred [rad]."""


@dataclass(frozen=True)
class ProbeSettings:
    """How the board is felt.

    Attributes:
        count: Points probed (3 to 9; 5: four near the drawing's corners and its centre).
        band_m: How far either side of the guessed board the board is looked for [m].
        clearance_m: The hover pose is this far above the band [m].
        speed_m_s: The descent's speed [m/s] (a guarded move: 5 to 10 mm/s).
        threshold_N: A push on the pen this much above the one at the hover pose is the
            board [N].
        max_force_N: A probe pushing more than this is stopped and refused [N].
        max_rise_N_s: A push rising faster than this is not a board met slowly (a
            collision, a hard edge): stopped and refused [N/s].
        speed_factor: Share of the joint limits of the moves between hover poses.
    """

    count: int = 5
    band_m: float = 0.015
    clearance_m: float = 0.01
    speed_m_s: float = 0.008
    threshold_N: float = 3.0
    max_force_N: float = 10.0
    max_rise_N_s: float = 2000.0
    speed_factor: float = 0.2

    def __post_init__(self) -> None:
        checks = [
            ("count", self.count, 3 <= self.count <= 9, "3 to 9"),
            ("band", self.band_m, 0.001 <= self.band_m <= 0.05, "1 to 50 mm"),
            ("clearance", self.clearance_m, 0.002 <= self.clearance_m <= 0.1, "2 to 100 mm"),
            ("probe speed", self.speed_m_s, 0.001 <= self.speed_m_s <= 0.02, "1 to 20 mm/s"),
            ("threshold", self.threshold_N, 0.5 <= self.threshold_N <= 20.0, "0.5 to 20 N"),
            ("max force", self.max_force_N, self.threshold_N < self.max_force_N <= 50.0,
             f"above the threshold ({self.threshold_N:g} N), at most 50 N"),
            ("max rise", self.max_rise_N_s, self.max_rise_N_s > 0.0, "a positive rate [N/s]"),
            ("speed factor", self.speed_factor, 0.0 < self.speed_factor <= 1.0, "0 < k <= 1"),
        ]  # fmt: skip
        for name, value, ok, valid in checks:
            if not (ok and math.isfinite(float(value))):
                raise InvalidParameterError(name, value, valid)

    @property
    def hover_m(self) -> float:
        """The hover pose's height above the guessed board [m]."""
        return self.band_m + self.clearance_m


@dataclass(frozen=True)
class ProbePath:
    """One probe, planned and checked.

    Attributes:
        along_m: The point on the guessed board (right, up) [m].
        move: The move from where the arm was to the hover pose.
        descent_q_rad: The descent, (K, 7) [rad], at the probe's speed, sampled at 1 kHz.
        descent_height_m: The pen tip's height above the guess along it, (K,) [m].
        descent_report: Its check (limits, collisions but the pen on the board).
    """

    along_m: tuple[float, float]
    move: Move
    descent_q_rad: FloatArray
    descent_height_m: FloatArray
    descent_report: MoveReport

    @property
    def feasible(self) -> bool:
        """Whether both the move and the descent hold every limit."""
        return self.move.feasible and self.descent_report.feasible

    @property
    def first_failure(self) -> str | None:
        """What fails first, in words (None when feasible)."""
        if not self.move.feasible:
            return self.move.first_failure
        failure = self.descent_report.first_failure
        return None if failure is None else f"the descent: {failure}"


def probe_path(
    model: PenModel,
    guess: Board,
    along_m: tuple[float, float],
    q_from_rad: FloatArray,
    settings: ProbeSettings,
    *,
    floor_z_m: float = 0.0,
    seed_rad: FloatArray | None = None,
) -> ProbePath:
    """Plan one probe at ``along_m`` on ``guess`` from the arm's joints ``q_from_rad``.

    The hover pose is the inverse kinematics' solution nearest ``seed_rad`` (the joints
    the probes began from; ``q_from_rad`` by default), over the pen's rolls: every probe
    in one branch of the arm, not drifting from branch to branch.

    Raises:
        InfeasibleError: If no pose with the pen along the normal reaches the point.
    """
    uv = np.asarray(along_m, dtype=np.float64)[None, :]
    top = guess.to_world(uv, settings.hover_m)[0]
    bottom = guess.to_world(uv, -settings.band_m)[0]
    q_from = np.asarray(q_from_rad, dtype=np.float64)
    seed = q_from if seed_rad is None else np.asarray(seed_rad, dtype=np.float64)
    rolls = np.linspace(-math.pi, math.pi, ROLLS, endpoint=False)
    found = solve_starts(model, [seed] * ROLLS, top, [guess.pen_rotation(float(r)) for r in rolls])
    low, high = model.lower_limits_rad, model.upper_limits_rad
    reached = [q for q in found if q is not None and bool(np.all((q > low) & (q < high)))]
    if not reached:
        raise InfeasibleError(
            f"no pose with the pen along the board's normal reaches the probe point "
            f"({along_m[0] * 1e3:.0f}, {along_m[1] * 1e3:.0f}) mm on the board"
        )
    # Away from the position limits first (an FR3 slows its joints near them), then
    # nearest the seed.
    margin = [float(np.minimum(q - low, high - q).min()) for q in reached]
    roomy = [q for q, m in zip(reached, margin, strict=True) if m >= LIMIT_MARGIN_RAD]
    hover = min(roomy or reached, key=lambda q: float(np.abs(q - seed).max()))
    descent = straight_line(
        model, hover, guess, bottom, settings.speed_m_s, DESCENT_ACCELERATION_M_S2, RATE_HZ
    )
    _, heights = guess.to_board(model.pen_tip_positions(descent))
    t = np.arange(len(descent)) / RATE_HZ
    # Checked against the deepest board it looks for: meeting the board is its purpose.
    deepest = Board(
        guess.origin_in_world - settings.band_m * guess.normal_in_world,
        guess.normal_in_world, guess.up_in_world, guess.size_m,
    )  # fmt: skip
    report = check_move(model, t, descent, deepest, floor_z_m=floor_z_m)
    move = first_feasible(
        functools.partial(
            joined_move, "approach", model, q_from[None, :], hover[None, :], guess,
            speed_factor=settings.speed_factor, rate_hz=RATE_HZ, floor_z_m=floor_z_m,
            planned=planned,
        )
        for planned in (False, True)
    )  # fmt: skip
    return ProbePath(
        (float(along_m[0]), float(along_m[1])), move, descent, np.asarray(heights), report
    )
