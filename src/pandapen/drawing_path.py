"""From a drawing on a board to a pen path: strokes, lifts and travel, with their time law.

The pen starts at rest ``lift_m`` above the first stroke's start, comes down along the
board's normal, draws the stroke, goes up along the normal, travels ``lift_m`` above the
board to the next stroke, comes down, and so on; it ends at rest above the last stroke.
Every piece is a straight or polyline segment with its own rest-to-rest speed profile:
the speed ramps up and down with a quintic smoothstep (continuous acceleration, finite
jerk) and cruises in between. A stroke keeps its speed through gentle bends (flattened
curves) and stops at corners sharper than ``corner_deg``, where the pen would otherwise
turn instantly.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from pandapen._checks import FloatArray, nonnegative_float, positive_float
from pandapen.board import Board
from pandapen.drawing import Drawing
from pandapen.errors import InvalidParameterError
from pandapen.path import MAX_SAMPLES, PenPath

__all__ = ["StrokeTiming", "drawing_path"]


@dataclass(frozen=True)
class StrokeTiming:
    """How the pen moves: lift height, speeds, acceleration, sampling.

    Attributes:
        lift_m: Height of pen-up travel above the board [m].
        pen_speed_m_s: Cruise speed along the strokes [m/s].
        travel_speed_m_s: Cruise speed of pen-up moves [m/s].
        acceleration_m_s2: Peak pen-tip acceleration of every speed ramp [m/s^2].
        corner_deg: A stroke stops at a vertex that turns by more than this [deg].
        rate_hz: Samples per second [Hz].
    """

    lift_m: float = 0.01
    pen_speed_m_s: float = 0.05
    travel_speed_m_s: float = 0.1
    acceleration_m_s2: float = 0.5
    corner_deg: float = 15.0
    rate_hz: float = 200.0

    def __post_init__(self) -> None:
        positive_float("lift", self.lift_m)
        positive_float("pen_speed", self.pen_speed_m_s)
        positive_float("travel_speed", self.travel_speed_m_s)
        positive_float("acceleration", self.acceleration_m_s2)
        if not 0.0 <= nonnegative_float("corner_deg", self.corner_deg) <= 180.0:
            raise InvalidParameterError("corner_deg", self.corner_deg, "0 to 180 [deg]")
        positive_float("rate", self.rate_hz)


@dataclass(frozen=True)
class _Segment:
    """A polyline the pen follows from rest to rest."""

    points: FloatArray
    speed: float
    pen_down: bool
    stroke: int


def drawing_path(
    board: Board, drawing: Drawing, timing: StrokeTiming | None = None, roll_rad: float = 0.0
) -> PenPath:
    """The pen path that draws ``drawing`` on ``board``.

    Args:
        board: Where the drawing is.
        drawing: Strokes in board coordinates [m], in drawing order.
        timing: Lift, speeds, acceleration and sampling; ``StrokeTiming()`` by default.
        roll_rad: The pen's roll about its axis, held along the path [rad].

    Returns:
        The path, sampled uniformly at ``timing.rate_hz``, at rest at both ends.

    Raises:
        InvalidParameterError: If the path would need more than ``MAX_SAMPLES`` samples.
    """
    timing = StrokeTiming() if timing is None else timing
    segments = _segments(board, drawing, timing)
    durations = [_duration(s, timing.acceleration_m_s2) for s in segments]
    total = float(sum(durations))
    count = math.ceil(total * timing.rate_hz - 1e-9) + 1
    if count > MAX_SAMPLES:
        raise InvalidParameterError(
            "drawing",
            f"{total:.1f} s at {timing.rate_hz:g} Hz",
            f"a path of at most {MAX_SAMPLES} samples (a shorter drawing, a lower rate)",
        )
    t = np.arange(count) / timing.rate_hz
    position = np.empty((count, 3))
    velocity = np.zeros((count, 3))
    acceleration = np.zeros((count, 3))
    pen_down = np.zeros(count, dtype=bool)
    stroke = np.full(count, -1, dtype=np.int64)
    starts = np.concatenate([[0.0], np.cumsum(durations)])
    owner = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(segments) - 1)
    for index, segment in enumerate(segments):
        rows = np.flatnonzero(owner == index)
        if not rows.size:
            continue
        local = np.minimum(t[rows] - starts[index], durations[index])
        s, rate, accel = _profile(local, segment, timing.acceleration_m_s2)
        point, tangent = _along(segment.points, s)
        position[rows] = point
        velocity[rows] = tangent * rate[:, None]
        acceleration[rows] = tangent * accel[:, None]
        pen_down[rows] = segment.pen_down
        stroke[rows] = segment.stroke
    velocity[-1] = acceleration[-1] = 0.0
    return PenPath(
        t_s=t,
        position_in_world=position,
        velocity_in_world=velocity,
        acceleration_in_world=acceleration,
        rotation_in_world=board.pen_rotation(roll_rad),
        pen_down=pen_down,
        stroke=stroke,
        board=board,
    )


def _segments(board: Board, drawing: Drawing, timing: StrokeTiming) -> list[_Segment]:
    """Lower, stroke pieces, lift and travel, in order."""
    lift, travel = timing.lift_m, timing.travel_speed_m_s
    segments: list[_Segment] = []
    for index, stroke in enumerate(drawing.strokes):
        start = board.to_world(stroke[0])
        above_start = board.to_world(stroke[0], lift)
        if index > 0:
            previous_end = board.to_world(drawing.strokes[index - 1][-1], lift)
            segments.append(_Segment(np.stack([previous_end, above_start]), travel, False, -1))
        segments.append(_Segment(np.stack([above_start, start]), travel, False, -1))
        for piece in _split_at_corners(stroke, timing.corner_deg):
            segments.append(_Segment(board.to_world(piece), timing.pen_speed_m_s, True, index))
        end = board.to_world(stroke[-1])
        segments.append(
            _Segment(np.stack([end, board.to_world(stroke[-1], lift)]), travel, False, -1)
        )
    return [s for s in segments if _length(s.points) > 0.0]


def _split_at_corners(stroke: FloatArray, corner_deg: float) -> list[FloatArray]:
    """The stroke cut at every vertex where its direction turns by more than the angle."""
    steps = np.diff(stroke, axis=0)
    heading = steps / np.linalg.norm(steps, axis=1, keepdims=True)
    cosine = np.einsum("ij,ij->i", heading[:-1], heading[1:])
    corners = np.flatnonzero(cosine < math.cos(math.radians(corner_deg))) + 1
    bounds = [0, *corners.tolist(), len(stroke) - 1]
    return [stroke[a : b + 1] for a, b in itertools.pairwise(bounds)]


def _length(points: FloatArray) -> float:
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def _ramp(speed: float, length: float, acceleration: float) -> tuple[float, float]:
    """Cruise speed and ramp time: peak acceleration 15/8 v / tau = ``acceleration``."""
    tau = 15.0 / 8.0 * speed / acceleration
    if speed * tau > length:  # too short to reach the speed: ramp up, then straight down
        speed = math.sqrt(8.0 * acceleration * length / 15.0)
        tau = 15.0 / 8.0 * speed / acceleration
    return speed, tau


def _duration(segment: _Segment, acceleration: float) -> float:
    length = _length(segment.points)
    speed, tau = _ramp(segment.speed, length, acceleration)
    return 2.0 * tau + (length - speed * tau) / speed


def _profile(
    t: FloatArray, segment: _Segment, acceleration: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Arc length, speed and its rate at local times ``t`` of a rest-to-rest segment.

    Ramps: speed v h(u), h = 10u^3 - 15u^4 + 6u^5, u = t / tau, covering v tau / 2 each.
    """
    length = _length(segment.points)
    speed, tau = _ramp(segment.speed, length, acceleration)
    total = 2.0 * tau + (length - speed * tau) / speed
    s, rate, accel = np.empty_like(t), np.empty_like(t), np.empty_like(t)
    up = t < tau
    down = t > total - tau
    cruise = ~(up | down)

    def ramp(u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        distance = speed * tau * u**4 * (2.5 - 3.0 * u + u**2)
        velocity = speed * u**3 * (10.0 - 15.0 * u + 6.0 * u**2)
        rate_of = speed / tau * 30.0 * u**2 * (1.0 - u) ** 2
        return distance, velocity, rate_of

    s[up], rate[up], accel[up] = ramp(t[up] / tau)
    s[cruise] = 0.5 * speed * tau + speed * (t[cruise] - tau)
    rate[cruise], accel[cruise] = speed, 0.0
    distance, velocity, rate_of = ramp((total - t[down]) / tau)
    s[down], rate[down], accel[down] = length - distance, velocity, -rate_of
    return np.clip(s, 0.0, length), rate, accel


def _along(points: FloatArray, s: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Points at arc lengths ``s`` of a polyline, and the unit tangent there."""
    pieces = np.diff(points, axis=0)
    lengths = np.linalg.norm(pieces, axis=1)
    cumulative = np.concatenate([[0.0], np.cumsum(lengths)])
    piece = np.clip(np.searchsorted(cumulative, s, side="right") - 1, 0, len(pieces) - 1)
    with np.errstate(invalid="ignore", divide="ignore"):
        tangent = pieces[piece] / lengths[piece, None]
    tangent = np.nan_to_num(tangent)
    offset = (s - cumulative[piece])[:, None]
    return points[piece] + offset * tangent, tangent
