"""board.json: a board where it was found, how, and how sure that is.

``pandapen locate`` writes it from the points the pen felt; ``--board FILE`` on draw,
place, check, simulate and execute reads it. It holds the board (origin, normal, up,
size, in the world [m]), where it came from (``"located"``, ``"guided"`` or
``"typed"``), its uncertainty along the normal [m] (the touch-down band a plan on it
needs), and, for a located board, the points felt and their residuals from the plane.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.errors import InfeasibleError, InvalidParameterError

__all__ = ["BOARD_SOURCES", "BoardRecord", "board_file_text", "read_board_file"]

BOARD_SOURCES = ("located", "guided", "typed")
"""Where a board file's board came from."""
FORMAT = "pandapen board 1"
"""The ``format`` a board file carries."""


@dataclass(frozen=True)
class BoardRecord:
    """A board with where it came from.

    Attributes:
        board: The board.
        source: ``"located"`` (felt by ``locate``), ``"guided"`` (points the pen was moved
            onto by hand) or ``"typed"``.
        uncertainty_m: How far along its normal the real board may be from it [m].
        points_in_world: The points felt, (n, 3) [m] (none for a typed board).
        residuals_m: Each point's distance from the fitted plane, (n,) [m].
        offset_m: How far the board is from the guess it was located from, along the
            guess's normal at its origin [m] (positive: nearer the robot); None if typed.
        tilt_deg: The angle between its normal and the guess's [deg]; None if typed.
    """

    board: Board
    source: str = "typed"
    uncertainty_m: float = 0.005
    points_in_world: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    residuals_m: FloatArray = field(default_factory=lambda: np.zeros(0))
    offset_m: float | None = None
    tilt_deg: float | None = None

    def __post_init__(self) -> None:
        if self.source not in BOARD_SOURCES:
            raise InvalidParameterError("board source", self.source, ", ".join(BOARD_SOURCES))
        if not (math.isfinite(self.uncertainty_m) and 0.0 <= self.uncertainty_m <= 0.05):
            raise InvalidParameterError("board uncertainty", self.uncertainty_m, "0 to 0.05 [m]")

    def as_dict(self) -> dict[str, Any]:
        """The record as board.json holds it."""
        board = self.board
        return {
            "format": FORMAT,
            "origin": [float(v) for v in board.origin_in_world],
            "normal": [float(v) for v in board.normal_in_world],
            "up": [float(v) for v in board.up_in_world],
            "size": [float(v) for v in board.size_m],
            "source": self.source,
            "uncertainty_m": float(self.uncertainty_m),
            "points": [[float(v) for v in p] for p in np.asarray(self.points_in_world)],
            "residuals_m": [float(v) for v in np.asarray(self.residuals_m)],
            "offset_m": self.offset_m,
            "tilt_deg": self.tilt_deg,
        }


def board_file_text(record: BoardRecord) -> str:
    """board.json's text for ``record``."""
    return json.dumps(record.as_dict(), indent=2) + "\n"


def read_board_file(path: Path | str) -> BoardRecord:
    """Read a board file.

    Raises:
        InvalidParameterError: If the file cannot be read or is not a board file (the
            message names the field).
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError) as exc:
        raise InvalidParameterError(
            "--board", str(path), f"a readable board file ({exc})"
        ) from None
    except json.JSONDecodeError as exc:
        raise InvalidParameterError("--board", str(path), f"JSON ({exc.msg})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise InvalidParameterError("--board", str(path), f'a board file ("format": "{FORMAT}")')

    def vector(name: str, count: int) -> list[float]:
        value = data.get(name)
        if (
            not isinstance(value, list)
            or len(value) != count
            or not all(isinstance(v, int | float) and math.isfinite(v) for v in value)
        ):
            raise InvalidParameterError(f"--board {name}", value, f"{count} finite numbers")
        return [float(v) for v in value]

    board = Board(
        vector("origin", 3), vector("normal", 3), vector("up", 3), tuple(vector("size", 2))
    )
    points = np.asarray(data.get("points") or np.zeros((0, 3)), dtype=np.float64).reshape(-1, 3)
    residuals = np.asarray(data.get("residuals_m") or np.zeros(0), dtype=np.float64).reshape(-1)

    def optional(name: str) -> float | None:
        value = data.get(name)
        if value is None:
            return None
        if not isinstance(value, int | float) or not math.isfinite(value):
            raise InvalidParameterError(f"--board {name}", value, "a finite number or null")
        return float(value)

    uncertainty = optional("uncertainty_m")
    return BoardRecord(
        board,
        str(data.get("source", "typed")),
        0.005 if uncertainty is None else uncertainty,
        points,
        residuals,
        optional("offset_m"),
        optional("tilt_deg"),
    )


TILT_TOLERANCE_DEG = 0.5
"""A plan's board turned more than this from a board file's is another board [deg]."""


def board_difference(planned: Board, found: Board) -> tuple[float, float]:
    """How far ``found`` is from ``planned``, and turned from it.

    Returns:
        The distance along ``planned``'s normal through its origin to ``found``'s plane
        [m] (positive: nearer the robot), and the angle between their normals [deg].
    """
    normal = planned.normal_in_world
    denominator = float(found.normal_in_world @ normal)
    along = float(found.normal_in_world @ (found.origin_in_world - planned.origin_in_world))
    offset = along / denominator if abs(denominator) > 1e-9 else math.inf
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, denominator))))
    return offset, tilt


def check_planned_board(planned: Board, record: BoardRecord, path: Path | str) -> None:
    """Refuse a plan made on another board than the file's.

    Raises:
        InfeasibleError: If the plan's board is further from the file's than its
            uncertainty along the normal, or turned more than ``TILT_TOLERANCE_DEG``.
    """
    offset, tilt = board_difference(planned, record.board)
    if abs(offset) > record.uncertainty_m + 1e-9 or tilt > TILT_TOLERANCE_DEG:
        raise InfeasibleError(
            f"the drawing was planned on a board {offset * 1e3:+.1f} mm along its normal and "
            f"{tilt:.2f} deg from the one in {path} (it may be {record.uncertainty_m * 1e3:g} "
            f"mm off, {TILT_TOLERANCE_DEG:g} deg): plan it again with draw --board {path}"
        )
