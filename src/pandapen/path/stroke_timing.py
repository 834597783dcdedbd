"""How the pen moves along a drawing: lift and hop heights, speeds, time law, sampling.

``StrokeTiming`` is what ``pandapen draw``'s timing options make, checked where it is
made: every value within its range, in SI units.
"""

from __future__ import annotations

from dataclasses import dataclass

from pandapen._validation import nonnegative_float, positive_float
from pandapen.errors import InvalidParameterError
from pandapen.path.segments import DEFAULT_CORNER_TOLERANCE_M

__all__ = ["TIME_LAWS", "StrokeTiming"]

TIME_LAWS = ("constant", "optimal")
"""A drawing's time laws: constant pen speed with smooth ramps, or time-optimal."""


@dataclass(frozen=True)
class StrokeTiming:
    """How the pen moves: lift height, speeds, time law, sampling.

    Attributes:
        lift_m: Height of pen-up travel above the board [m].
        pen_speed_m_s: Speed along the strokes [m/s]: the cruise speed of the constant
            law, the cap of the optimal one.
        travel_speed_m_s: Cruise speed of pen-up moves with the constant law [m/s].
        acceleration_m_s2: Peak pen-tip acceleration of the constant law's ramps [m/s^2].
        corner_deg: A stroke's vertex that turns by more than this is a corner [deg]:
            rounded within ``corner_tolerance_m`` where the rounding is not too tight,
            else a stop.
        corner_tolerance_m: How far a rounded corner may pass from its vertex [m]; 0
            for a stop at every corner.
        rate_hz: Samples per second [Hz] (1000 for a Franka arm's control loop).
        law: ``"constant"`` or ``"optimal"`` (TOPP-RA on the strokes, jerk-limited ruckig
            moves off them, within the joint limits scaled by ``speed_factor``).
        speed_factor: Scale of every joint velocity, acceleration and jerk limit for the
            optimal law, 0 < k <= 1 (like franky's relative dynamics factor).
        touch_band_m: Where the board may be, either side of the planned one [m]: every
            lowering ends with a touch-down at ``touch_speed_m_s`` over this band above
            the board, and the first ends with the pen at rest on the planned board as long
            as the force law takes to search the band beyond it (0: neither).
        touch_speed_m_s: The touch-down's speed [m/s].
        hop_m: A hop's least clearance over the touch band [m]: each hop between two
            strokes rises the band plus the larger of this and a tenth of its jump, at
            most ``lift_m`` (``hops.hop_height_m``); 0: every hop rises ``lift_m``.
    """

    lift_m: float = 0.01
    pen_speed_m_s: float = 0.05
    travel_speed_m_s: float = 0.1
    acceleration_m_s2: float = 0.5
    corner_deg: float = 15.0
    corner_tolerance_m: float = DEFAULT_CORNER_TOLERANCE_M
    rate_hz: float = 200.0
    law: str = "constant"
    speed_factor: float = 0.5
    touch_band_m: float = 0.0
    touch_speed_m_s: float = 0.0025
    hop_m: float = 0.0

    def __post_init__(self) -> None:
        positive_float("lift", self.lift_m)
        positive_float("pen_speed", self.pen_speed_m_s)
        positive_float("travel_speed", self.travel_speed_m_s)
        positive_float("acceleration", self.acceleration_m_s2)
        if not 0.0 <= nonnegative_float("corner_deg", self.corner_deg) <= 180.0:
            raise InvalidParameterError("corner_deg", self.corner_deg, "0 to 180 [deg]")
        if not nonnegative_float("corner_tolerance", self.corner_tolerance_m) <= 1e-3:
            raise InvalidParameterError(
                "corner_tolerance", self.corner_tolerance_m, "0 to 0.001 [m]"
            )
        if not 1.0 <= positive_float("rate", self.rate_hz) <= 10_000.0:
            raise InvalidParameterError("rate", self.rate_hz, "1 to 10000 [Hz]")
        if self.law not in TIME_LAWS:
            raise InvalidParameterError("timing", self.law, " or ".join(TIME_LAWS))
        if not 0.0 < positive_float("speed_factor", self.speed_factor) <= 1.0:
            raise InvalidParameterError("speed_factor", self.speed_factor, "0 < k <= 1")
        if not nonnegative_float("touch_band", self.touch_band_m) < self.lift_m:
            raise InvalidParameterError(
                "touch_band", self.touch_band_m, f"0 to under the lift, {self.lift_m:g} [m]"
            )
        if not positive_float("touch_speed", self.touch_speed_m_s) <= 0.05:
            raise InvalidParameterError("touch_speed", self.touch_speed_m_s, "up to 0.05 [m/s]")
        if not nonnegative_float("hop", self.hop_m) <= self.lift_m:
            raise InvalidParameterError("hop", self.hop_m, f"0 to the lift, {self.lift_m:g} [m]")

    @property
    def touch_search_samples(self) -> int:
        """The samples the first touch-down rests while the force law searches beyond it.

        The band over the touch speed, on the planned board; 0 without a band.
        """
        return round(self.touch_band_m / self.touch_speed_m_s * self.rate_hz)
