"""Where to probe a board, and the board that the points felt on it make.

``probe_points`` spreads the probes over the drawing's area on the guessed board (its
corners pulled in, and its centre); ``fit_board`` fits a plane through the points felt
(least squares: the SVD of the centred points), checks they lie on it, and makes the
located board: the guess's origin moved along the guess's normal onto the plane, the
plane's normal (towards the robot, as the guess's), the guess's up laid into the plane.
"""

from __future__ import annotations

import math

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.errors import ProbeError
from pandapen.io.board_file import BoardRecord

__all__ = ["FLATNESS_M", "LOCATED_UNCERTAINTY_M", "fit_board", "probe_points"]

FLATNESS_M = 1e-3
"""A point further than this from the plane through all of them means a warped board, a
point probed off the board, or a slipped probe [m]."""
LOCATED_UNCERTAINTY_M = 1e-3
"""How sure a located board is along its normal [m]: its largest residual, at least this."""


def probe_points(
    guess: Board, area_m: tuple[float, float], count: int = 5, inset: float = 0.8
) -> FloatArray:
    """Points to probe on the guessed board, in its coordinates (right, up) [m], (count, 2).

    Four near the corners of the drawing's area (``inset`` of the way out from its centre)
    and, with five, its centre; three make a triangle, more a ring around the centre; the
    area is clipped to the board.

    Raises:
        ProbeError: If fewer than 3 or more than 9 points are asked for.
    """
    if not 3 <= count <= 9:
        raise ProbeError("points", count, "3 to 9", f"probe 3 to 9 points, not {count}")
    width = min(area_m[0], guess.size_m[0]) / 2.0 * inset
    height = min(area_m[1], guess.size_m[1]) / 2.0 * inset
    if count == 3:
        return np.array([(-width, -height), (width, -height), (0.0, height)])
    if count in (4, 5):
        corners = [(-width, -height), (width, -height), (width, height), (-width, height)]
        return np.array(corners + [(0.0, 0.0)] * (count - 4))
    angles = np.linspace(0.0, 2.0 * math.pi, count - 1, endpoint=False)
    ring = np.column_stack([width * np.cos(angles), height * np.sin(angles)])
    return np.vstack([ring, [(0.0, 0.0)]])


def fit_board(points_in_world: FloatArray, guess: Board, source: str = "located") -> BoardRecord:
    """The board through the points felt, against its guess.

    Args:
        points_in_world: The pen tip where it felt the board, (n, 3) [m], n >= 3.
        guess: The board the probes were aimed at (its size, up and side are kept).
        source: ``"located"`` or ``"guided"``.

    Returns:
        The board, its residuals, its offset along the guess's normal and its tilt from it.

    Raises:
        ProbeError: If fewer than 3 points, points on a line, or a point further than
            ``FLATNESS_M`` from the plane.
    """
    points = np.asarray(points_in_world, dtype=np.float64).reshape(-1, 3)
    if len(points) < 3:
        raise ProbeError("points", len(points), "3 or more", "a plane needs 3 points or more")
    centre = points.mean(axis=0)
    _, sigma, vt = np.linalg.svd(points - centre)
    if sigma[1] < 1e-3 * max(sigma[0], 1e-12) or sigma[1] < 1e-4:
        raise ProbeError(
            "points", float(sigma[1]), "points spread over an area",
            "the points felt lie on a line: they do not make a plane",
        )  # fmt: skip
    normal = vt[2] if float(vt[2] @ guess.normal_in_world) >= 0.0 else -vt[2]
    residuals = (points - centre) @ normal
    worst = float(np.abs(residuals).max())
    if worst > FLATNESS_M:
        k = int(np.argmax(np.abs(residuals)))
        raise ProbeError(
            "flatness", worst, f"at most {FLATNESS_M * 1e3:g} mm from one plane",
            f"the points felt are not on one plane: point {k + 1} is {worst * 1e3:.2f} mm "
            f"from the plane through them all (at most {FLATNESS_M * 1e3:g} mm): a warped "
            "board, a probe off the board, or one that slipped",
        )  # fmt: skip
    along = float(normal @ (centre - guess.origin_in_world)) / float(normal @ guess.normal_in_world)
    origin = guess.origin_in_world + along * guess.normal_in_world
    up = guess.up_in_world - float(guess.up_in_world @ normal) * normal
    board = Board(origin, normal, up, guess.size_m)
    tilt = math.degrees(math.acos(min(1.0, float(normal @ guess.normal_in_world))))
    return BoardRecord(
        board, source, max(LOCATED_UNCERTAINTY_M, worst), points, residuals, along, tilt
    )
