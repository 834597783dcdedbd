"""The constant-speed law where the arm must slow down: each piece's speed from q(s).

The pen's speed along a piece is the drawing's (``pen_speed`` on the strokes,
``travel_speed`` off them, a touch-down's own touch speed through the board's band)
unless a joint would then move faster than its velocity limit (an FR3's at its position)
or accelerate harder than its acceleration limit: from the joint path q(s) tracked along
the piece's arc length, the pen may go at most
``share * limit / |dq/ds|`` anywhere on it; a joint's acceleration, q' s'' + q'' s'^2,
is given half its limit for each part: the pen goes at most
``sqrt(share / 2 * limit / |d2q/ds2|)`` and its ramps accelerate at most
``share / 2 * limit / |dq/ds|``.
Where the task Jacobian's conditioning enters the slow-down band the piece is slowed in
proportion to how deep in the band it goes (to a quarter of its speed at the halt). A
piece is slowed as a whole: it keeps one cruise speed.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.path.drawing_path import SegmentLaw, grid_count, ramp_law
from pandapen.path.segments import Segment
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.robot.limits import published_limits
from pandapen.robot.model import PenModel
from pandapen.robot.velocity_limits import velocity_bounds

__all__ = [
    "LIMIT_SHARE",
    "SLOWEST_SHARE",
    "PieceSpeed",
    "capped_laws",
    "piece_speeds",
    "slowed",
]

LIMIT_SHARE = 0.8
"""Share of the joint velocity and acceleration limits a constant-speed piece may use."""
SLOWEST_SHARE = 0.25
"""A piece at the halt band's edge goes at this share of its speed."""


@dataclass(frozen=True)
class PieceSpeed:
    """How fast a piece goes, and why.

    Attributes:
        speed_m_s: Its cruise speed [m/s].
        acceleration_m_s2: Its ramps' peak acceleration [m/s^2].
        nominal_m_s: The speed it was asked to go at [m/s].
        bound_by: ``"pen speed"``, ``"joint velocity"``, ``"joint acceleration"``,
            ``"conditioning"`` or ``"joint rates"`` (slowed where a rate broke at the
            path's sample rate): what sets its speed.
    """

    speed_m_s: float
    acceleration_m_s2: float
    nominal_m_s: float
    bound_by: str


def piece_speeds(
    model: PenModel,
    pieces: Sequence[Segment],
    q_rad: FloatArray,
    condition: FloatArray,
    timing: StrokeTiming,
    step_m: float,
    band: tuple[float, float],
) -> list[PieceSpeed]:
    """Each piece's speed and acceleration within the joint limits and the conditioning.

    Args:
        model: The model (its robot's limits).
        pieces: The drawing's pieces.
        q_rad: The joint path tracked on their arc length, ``grid_count`` samples per
            piece sharing their ends, (K, 7) [rad].
        condition: The task Jacobian's condition number at those samples, (K,).
        timing: The drawing's speeds and ramps' acceleration.
        step_m: The grid's step [m].
        band: The conditioning's slow-down and halt condition numbers.

    Returns:
        One per piece.
    """
    acceleration_limit = np.asarray(published_limits(model.robot).qdd_max_rad_s2)
    slowdown, halt = band
    speeds = []
    row = 0
    for piece in pieces:
        count = grid_count(piece, step_m)
        part, kappa = q_rad[row : row + count], condition[row : row + count]
        row += count - 1
        nominal = (
            piece.speed
            if piece.touch
            else timing.pen_speed_m_s
            if piece.pen_down
            else timing.travel_speed_m_s
        )
        ds = np.maximum(np.diff(piece.grid(step_m)), 1e-12)[:, None]
        slope = np.abs(np.diff(part, axis=0)) / ds
        mid = 0.5 * (ds[1:] + ds[:-1])
        bend = np.abs(np.diff(np.diff(part, axis=0) / ds, axis=0)) / mid
        low, high = velocity_bounds(model, part[:-1])
        share = LIMIT_SHARE
        with np.errstate(divide="ignore", invalid="ignore"):
            velocity = float(np.nanmin(share * np.minimum(high, -low) / slope, initial=np.inf))
            # A joint's acceleration is q' s'' + q'' s'^2: half the limit for each part.
            turning = float(
                np.nanmin(np.sqrt(0.5 * share * acceleration_limit / bend), initial=np.inf)
            )
            accel = float(np.nanmin(0.5 * share * acceleration_limit / slope, initial=np.inf))
        depth = (float(kappa.max()) - slowdown) / max(halt - slowdown, 1e-12)
        conditioned = nominal * (1.0 - (1.0 - SLOWEST_SHARE) * float(np.clip(depth, 0.0, 1.0)))
        options = [
            (nominal, "pen speed"),
            (velocity, "joint velocity"),
            (turning, "joint acceleration"),
            (conditioned, "conditioning"),
        ]
        speed, bound = min(options, key=lambda option: option[0])
        acceleration = min(timing.acceleration_m_s2, accel)
        if acceleration < timing.acceleration_m_s2 and bound == "pen speed":
            bound = "joint acceleration"
        speeds.append(PieceSpeed(max(speed, 1e-6), max(acceleration, 1e-6), nominal, bound))
    return speeds


def slowed(speed: PieceSpeed, factor: float) -> PieceSpeed:
    """A piece's speed and acceleration times ``factor`` (a rate broke at its speed)."""
    return PieceSpeed(
        speed.speed_m_s * factor, speed.acceleration_m_s2 * factor, speed.nominal_m_s, "joint rates"
    )


def capped_laws(
    pieces: Sequence[Segment], speeds: Sequence[PieceSpeed], rate_hz: float
) -> list[SegmentLaw]:
    """The constant-speed law of each piece at its capped speed and acceleration."""
    return [
        ramp_law(
            dataclasses.replace(piece, speed=speed.speed_m_s), speed.acceleration_m_s2, rate_hz
        )
        for piece, speed in zip(pieces, speeds, strict=True)
    ]
