"""The pen's path: sampled pen-tip poses with the pen state. Every task becomes one."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.path.circle_spec import Circle

__all__ = ["PenPath"]


@dataclass(frozen=True)
class PenPath:
    """What the pen tip must do: a pose at every sample, and whether it is on the board.

    Every drawing is one of these, the seed's circle included. Samples are uniform in
    time, N + 1 of them from t = 0. Tracking, torques, the limit checks, the figures, the
    tables and the animation all take a path of this one type.

    Attributes:
        t_s: Sample times, (N + 1,), uniform [s].
        position_in_world: Desired pen-tip position, (N + 1, 3) [m].
        velocity_in_world: Desired pen-tip velocity, (N + 1, 3) [m/s].
        acceleration_in_world: Desired pen-tip acceleration, (N + 1, 3) [m/s^2].
        rotation_in_world: Desired pen-tip orientation, held along the path (3, 3).
        pen_down: Whether the pen is on the board at each sample, (N + 1,).
        stroke: Index of the stroke being drawn, -1 while the pen travels, (N + 1,).
        board: The board drawn on.
        contact: Share of the pen's force on the board at each sample, (N + 1,): 1 while
            drawing, 0 in the air, ramping while the pen rests on the board at each
            stroke's start and end (the force builds up before the pen moves).
        circle: The circle the path draws, for the seed's circle (None for a drawing).
        roll_free: Whether the pen's roll about its own axis is free (a drawing's pen is
            round: only the tip and the axis are asked for, the roll is the tracker's to
            choose); ``rotation_in_world`` then gives the axis and the start's roll.
        piece: The piece of the drawing (``segments``) each sample belongs to, the
            sample shared by two pieces the later's, (N + 1,) (None for the circle).
        piece_s_m: The arc length along its piece at each sample, (N + 1,) [m] (None
            for the circle).
    """

    t_s: FloatArray
    position_in_world: FloatArray
    velocity_in_world: FloatArray
    acceleration_in_world: FloatArray
    rotation_in_world: FloatArray
    pen_down: npt.NDArray[np.bool_]
    stroke: npt.NDArray[np.int64]
    board: Board
    contact: FloatArray
    circle: Circle | None = None
    roll_free: bool = False
    piece: npt.NDArray[np.int64] | None = None
    piece_s_m: FloatArray | None = None

    @property
    def dt_s(self) -> float:
        """Sample period [s]."""
        return float((self.t_s[-1] - self.t_s[0]) / max(len(self.t_s) - 1, 1))

    @property
    def duration_s(self) -> float:
        """Time from the first sample to the last [s]."""
        return float(self.t_s[-1] - self.t_s[0])

    @property
    def samples(self) -> int:
        """Number of samples N + 1."""
        return len(self.t_s)

    @property
    def stroke_count(self) -> int:
        """Number of strokes drawn."""
        return int(self.stroke.max()) + 1 if self.stroke.size else 0

    def __repr__(self) -> str:
        return (
            f"{type(self).__name__}({self.samples} samples over {self.duration_s:g} s, "
            f"{self.stroke_count} strokes, pen down {self.pen_down.mean():.0%} of the time)"
        )
