"""From a drawing on a board to a pen path: strokes, lifts and travel, with their time law.

The pen starts at rest ``lift_m`` above the first stroke's start, comes down along the
board's normal, draws the stroke, hops to the next one (up along the normal, across at
least ``lift_m`` above the board, down along the normal, in one smooth motion), and so
on; it ends at rest above the last stroke (``segments``). Every piece is followed from
rest to rest with its own time law, sampled at the path's rate: the constant-speed law
here (the speed ramps up and down with a quintic smoothstep, continuous acceleration,
finite jerk, and cruises in between), or the time-optimal one of
``pandapen.timing.optimal``. A stroke keeps moving through its corners, rounded within
``corner_tolerance_m``, and stops only where a corner is too sharp to round.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pandapen._validation import MAX_SAMPLES, FloatArray, nonnegative_float
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.errors import InvalidParameterError
from pandapen.path.pen_path import PenPath
from pandapen.path.segments import Segment, drawing_segments
from pandapen.path.stroke_timing import StrokeTiming

__all__ = [
    "SegmentLaw",
    "drawing_path",
    "force_ramp_s",
    "geometric_path",
    "grid_count",
    "pause_samples",
    "ramp_law",
    "ramp_profile",
    "segments",
]

FORCE_RAMP_S = 0.02
"""The pen rests at least this long on the board at each stroke's start and end while its
force ramps up or down: a step of force in one sample would be a torque-rate spike [s]."""
FORCE_RAMP_S_PER_N = 0.002
"""And this long per newton of the pen's force [s/N]: the torque J^T F it ramps is at most
the force times the pen's reach (under 1 m), so the torque rate stays under 500 Nm/s,
half Franka's limit."""


@dataclass(frozen=True)
class SegmentLaw:
    """A segment's time law sampled at the path's rate, from rest at s = 0 to rest at L.

    Attributes:
        s_m: Arc length at each sample [m].
        rate_m_s: Its rate ds/dt [m/s].
        acceleration_m_s2: d2s/dt2 [m/s^2].
    """

    s_m: FloatArray
    rate_m_s: FloatArray
    acceleration_m_s2: FloatArray


_LAST_SEGMENTS: list[tuple[Board, Drawing, tuple[float, ...], list[Segment]]] = []
"""The last pieces made, and what they were made of: planning asks for them many times."""


def _shape_of(timing: StrokeTiming) -> tuple[float, ...]:
    """What of the timing the pieces depend on (not the time law, rate or speed factor)."""
    return (
        timing.lift_m, timing.pen_speed_m_s, timing.travel_speed_m_s, timing.corner_deg,
        timing.corner_tolerance_m, timing.touch_band_m, timing.touch_speed_m_s, timing.hop_m,
    )  # fmt: skip


def segments(board: Board, drawing: Drawing, timing: StrokeTiming) -> list[Segment]:
    """The drawing's pieces (``segments.drawing_segments``) with the timing's speeds.

    The last ones made are kept: the same board and drawing (the same objects) and the
    same lift, speeds and corners give them again, whatever the time law and rate.
    """
    shape = _shape_of(timing)
    for known_board, known_drawing, known_shape, pieces in _LAST_SEGMENTS:
        if known_board is board and known_drawing is drawing and known_shape == shape:
            return list(pieces)
    pieces = drawing_segments(
        board,
        drawing,
        lift_m=timing.lift_m,
        pen_speed_m_s=timing.pen_speed_m_s,
        travel_speed_m_s=timing.travel_speed_m_s,
        corner_deg=timing.corner_deg,
        corner_tolerance_m=timing.corner_tolerance_m,
        touch_band_m=timing.touch_band_m,
        touch_speed_m_s=timing.touch_speed_m_s,
        hop_m=timing.hop_m,
    )
    _LAST_SEGMENTS[:] = [(board, drawing, shape, pieces)]
    return list(pieces)


def drawing_path(
    board: Board,
    drawing: Drawing,
    timing: StrokeTiming | None = None,
    roll_rad: float = 0.0,
    laws: Sequence[SegmentLaw] | None = None,
    *,
    force_ramp_s: float = FORCE_RAMP_S,
    pieces: Sequence[Segment] | None = None,
) -> PenPath:
    """The pen path that draws ``drawing`` on ``board``.

    Args:
        board: Where the drawing is.
        drawing: Strokes in board coordinates [m], in drawing order.
        timing: Lift, speeds, acceleration and sampling; ``StrokeTiming()`` by default.
        roll_rad: The pen's roll about its axis at the start [rad] (the path leaves it
            free: a seven-joint tracker chooses it; a square one holds it).
        laws: One time law per segment (``timing.optimal.optimal_laws``); the constant-speed
            ramps (``ramp_law``) by default.
        force_ramp_s: How long the pen rests on the board at each stroke's start and end
            while its force ramps [s]; 0 for none (the force then steps).
        pieces: The drawing's pieces when already made (``segments``).

    Returns:
        The path, sampled uniformly at ``timing.rate_hz``, at rest at both ends and
        between pieces.

    Raises:
        InvalidParameterError: If the path would need more than ``MAX_SAMPLES`` samples,
            or ``laws`` do not match the segments.
    """
    timing = StrokeTiming() if timing is None else timing
    pieces = segments(board, drawing, timing) if pieces is None else pieces
    if laws is None:
        laws = [ramp_law(p, timing.acceleration_m_s2, timing.rate_hz) for p in pieces]
    if len(laws) != len(pieces):
        raise InvalidParameterError("laws", len(laws), f"one per segment ({len(pieces)})")
    dwell = round(nonnegative_float("force_ramp_s", force_ramp_s) * timing.rate_hz)
    search = timing.touch_search_samples if dwell else 0
    laws = _with_dwells(pieces, laws, dwell, search)
    count = sum(len(law.s_m) - 1 for law in laws) + 1
    if count > MAX_SAMPLES:
        raise InvalidParameterError(
            "drawing",
            f"{count / timing.rate_hz:.1f} s at {timing.rate_hz:g} Hz",
            f"a path of at most {MAX_SAMPLES} samples (a shorter drawing, a lower rate)",
        )
    position = np.empty((count, 3))
    velocity = np.zeros((count, 3))
    acceleration = np.zeros((count, 3))
    pen_down = np.zeros(count, dtype=bool)
    stroke = np.full(count, -1, dtype=np.int64)
    row = 0
    piece_of = np.zeros(count, dtype=np.int64)
    along = np.zeros(count)
    for index, (piece, law) in enumerate(zip(pieces, laws, strict=True)):
        rows = slice(row, row + len(law.s_m))
        point, tangent, curvature = piece.at(law.s_m)
        position[rows] = point
        velocity[rows] = tangent * law.rate_m_s[:, None]
        acceleration[rows] = (
            tangent * law.acceleration_m_s2[:, None] + curvature * law.rate_m_s[:, None] ** 2
        )
        # The shared sample at rest between two pieces belongs to the pen-down one.
        inner = slice(row + 1, row + len(law.s_m) - 1) if not piece.pen_down else rows
        pen_down[inner] = piece.pen_down
        piece_of[rows] = index
        along[rows] = law.s_m
        stroke[inner] = piece.stroke
        row += len(law.s_m) - 1
    return PenPath(
        t_s=np.arange(count) / timing.rate_hz,
        position_in_world=position,
        velocity_in_world=velocity,
        acceleration_in_world=acceleration,
        rotation_in_world=board.pen_rotation(roll_rad),
        pen_down=pen_down,
        stroke=stroke,
        board=board,
        contact=_contact(stroke, dwell),
        roll_free=True,
        piece=piece_of,
        piece_s_m=along,
    )


def pause_samples(path: PenPath, pieces: Sequence[Segment]) -> list[int]:
    """The path's samples where the pen rests for the drawing's pauses, in order.

    Each is the sample at rest at the end of a pausing piece (``Segment.pause``): the
    first of the piece after it.
    """
    if path.piece is None:
        return []
    found = []
    for index, piece in enumerate(pieces):
        if piece.pause:
            rows = np.flatnonzero(path.piece == index + 1)
            found.append(int(rows[0]) if rows.size else len(path.t_s) - 1)
    return found


def force_ramp_s(pen_force_N: float) -> float:
    """How long the pen rests at a stroke's ends while a force of ``pen_force_N`` ramps [s]."""
    return max(FORCE_RAMP_S, FORCE_RAMP_S_PER_N * abs(pen_force_N))


def grid_count(piece: Segment, step_m: float) -> int:
    """Samples of a piece on its grid of at most ``step_m`` of arc length (``Segment.grid``)."""
    return len(piece.grid(step_m))


def geometric_path(
    board: Board,
    drawing: Drawing,
    timing: StrokeTiming,
    roll_rad: float,
    step_m: float,
    pieces: Sequence[Segment] | None = None,
) -> PenPath:
    """The whole drawing sampled every ``step_m`` of arc length (time is a mere index).

    Each piece is sampled on its grid (``Segment.grid``: at most ``step_m`` apart, closer
    where it bends tightly), the last sample shared with the next piece's first:
    a tracked joint path q(s) for the time laws and the start search.
    """
    pieces = segments(board, drawing, timing) if pieces is None else pieces
    laws = []
    for piece in pieces:
        s = piece.grid(step_m)
        laws.append(SegmentLaw(s, np.zeros_like(s), np.zeros_like(s)))
    return drawing_path(board, drawing, timing, roll_rad, laws, force_ramp_s=0.0, pieces=pieces)


def _with_dwells(
    pieces: Sequence[Segment], laws: Sequence[SegmentLaw], dwell: int, search: int = 0
) -> list[SegmentLaw]:
    """Each stroke's first piece starts, and its last ends, with ``dwell`` samples at rest.

    The first touch-down ends with ``search`` more (the pen at rest on the planned board,
    not yet pressed, while the force law goes on to find a board further than planned).
    """
    held = []
    searched = False
    for index, (piece, law) in enumerate(zip(pieces, laws, strict=True)):
        before = after = 0
        if piece.pen_down:
            first = index == 0 or not pieces[index - 1].pen_down
            last = index == len(pieces) - 1 or not pieces[index + 1].pen_down
            before, after = (dwell if first else 0), (dwell if last else 0)
        elif piece.touch and not searched:
            after, searched = search, True
        if before or after:
            law = SegmentLaw(
                np.pad(law.s_m, (before, after), mode="edge"),
                np.pad(law.rate_m_s, (before, after)),
                np.pad(law.acceleration_m_s2, (before, after)),
            )
        held.append(law)
    return held


def _contact(stroke: npt.NDArray[np.int64], dwell: int) -> FloatArray:
    """1 while drawing, 0 in the air, a linear ramp over the dwell at each stroke's ends."""
    contact = np.zeros(len(stroke))
    down = np.flatnonzero(stroke >= 0)
    if not down.size or dwell == 0:
        contact[down] = 1.0
        return contact
    breaks = np.flatnonzero(np.diff(down) > 1)
    starts = np.concatenate([[down[0]], down[breaks + 1]])
    ends = np.concatenate([down[breaks], [down[-1]]])
    for a, b in zip(starts, ends, strict=True):
        k = np.arange(a, b + 1)
        contact[a : b + 1] = np.clip(np.minimum(k - a, b - k) / dwell, 0.0, 1.0)
    return contact


def ramp_law(segment: Segment, acceleration_m_s2: float, rate_hz: float) -> SegmentLaw:
    """The constant-speed law of a segment, sampled at ``rate_hz``, held at rest at its end.

    Ramps: speed v h(u), h = 10u^3 - 15u^4 + 6u^5, u = t / tau, covering v tau / 2 each;
    the peak acceleration 15/8 v / tau is ``acceleration_m_s2``.
    """
    length = segment.length_m
    speed, tau = ramp_profile(segment.speed, length, acceleration_m_s2)
    total = 2.0 * tau + (length - speed * tau) / speed
    count = math.ceil(total * rate_hz - 1e-9) + 1
    t = np.minimum(np.arange(count) / rate_hz, total)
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
    s[-1], rate[-1], accel[-1] = length, 0.0, 0.0
    return SegmentLaw(np.clip(s, 0.0, length), rate, accel)


def ramp_profile(speed: float, length: float, acceleration: float) -> tuple[float, float]:
    """Cruise speed and ramp time: peak acceleration 15/8 v / tau = ``acceleration``."""
    tau = 15.0 / 8.0 * speed / acceleration
    if speed * tau > length:  # too short to reach the speed: ramp up, then straight down
        speed = math.sqrt(8.0 * acceleration * length / 15.0)
        tau = 15.0 / 8.0 * speed / acceleration
    return speed, tau
