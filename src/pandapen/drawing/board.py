"""The board the pen draws on: a plane placed anywhere in front of the arm.

Board coordinates (u, v) [m] are measured from the board's origin along its ``right``
and ``up`` axes. ``normal`` points from the board towards the robot, and
``right = up x normal`` is the right of someone standing at the robot, facing the board,
so a drawing laid out in (u, v) reads on the board as it does on a screen.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray, finite_vector, positive_float
from pandapen.errors import InvalidParameterError

__all__ = ["SEED_BOARD_ORIGIN", "Board", "BoardFit", "board_from_points"]

SEED_BOARD_ORIGIN = (0.6735, 0.0, 0.7195)
"""The seed circle's centre on the URDF's board plane x = S_x [m, world]."""

_PARALLEL_TOLERANCE = 1e-6
MIN_TOUCHED_EXTENT_M = 0.01
"""Touched points spread less than this one way do not say how large the board is [m]."""


@dataclass(frozen=True, init=False)
class Board:
    """A flat board: its origin, its normal towards the robot, its up axis and its size.

    Attributes:
        origin_in_world: Board origin [m], where drawings are centred.
        normal_in_world: Unit normal, from the board towards the robot.
        up_in_world: Unit up axis of the drawing, perpendicular to the normal.
        right_in_world: Unit right axis, ``up x normal``.
        size_m: Width and height of the board around its origin [m], for the figures,
            the animation and collision checks.
    """

    origin_in_world: FloatArray
    normal_in_world: FloatArray
    up_in_world: FloatArray
    right_in_world: FloatArray
    size_m: tuple[float, float]

    def __init__(
        self,
        origin_in_world: Sequence[float] | FloatArray = SEED_BOARD_ORIGIN,
        normal_in_world: Sequence[float] | FloatArray = (-1.0, 0.0, 0.0),
        up_in_world: Sequence[float] | FloatArray = (0.0, 0.0, 1.0),
        size_m: Sequence[float] = (0.6, 0.4),
    ) -> None:
        """Validate the board; ``up`` is made perpendicular to ``normal``.

        Raises:
            InvalidParameterError: If a vector is not three finite numbers, the normal is
                zero, ``up`` is parallel to the normal, or a size is not positive.
        """
        origin = finite_vector("board_origin", origin_in_world, 3)
        normal = finite_vector("board_normal", normal_in_world, 3)
        up = finite_vector("board_up", up_in_world, 3)
        length = float(np.linalg.norm(normal))
        if not length > 0.0:
            raise InvalidParameterError("board_normal", _listed(normal), "a non-zero vector")
        normal = normal / length
        up_length = float(np.linalg.norm(up))
        if not up_length > 0.0:
            raise InvalidParameterError("board_up", _listed(up), "a non-zero vector")
        up = up - float(up @ normal) * normal
        if not float(np.linalg.norm(up)) > _PARALLEL_TOLERANCE * up_length:
            raise InvalidParameterError(
                "board_up", _listed(up_in_world), "a direction not parallel to the board normal"
            )
        up = up / np.linalg.norm(up)
        if len(size_m) != 2:
            raise InvalidParameterError("board_size", tuple(size_m), "two numbers W,H [m]")
        size = (positive_float("board_width", size_m[0]), positive_float("board_height", size_m[1]))
        right = np.cross(up, normal)
        for name, value in (
            ("origin_in_world", origin),
            ("normal_in_world", normal),
            ("up_in_world", up),
            ("right_in_world", right),
        ):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "size_m", size)

    @property
    def rotation_in_world(self) -> FloatArray:
        """The board frame's axes as columns (right, up, normal) in world axes."""
        return np.column_stack([self.right_in_world, self.up_in_world, self.normal_in_world])

    def to_world(self, uv_m: FloatArray, height_m: float | FloatArray = 0.0) -> FloatArray:
        """World points of board coordinates, ``height_m`` off the board along the normal.

        Args:
            uv_m: Board coordinates, shape (..., 2) [m].
            height_m: Distance from the board towards the robot [m].

        Returns:
            World points, shape (..., 3) [m].
        """
        uv = np.asarray(uv_m, dtype=np.float64)
        height = np.asarray(height_m, dtype=np.float64)[..., None]
        return np.asarray(
            self.origin_in_world
            + uv[..., :1] * self.right_in_world
            + uv[..., 1:2] * self.up_in_world
            + height * self.normal_in_world,
            dtype=np.float64,
        )

    def to_board(self, points_in_world: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Board coordinates of world points, and their height above the board.

        Args:
            points_in_world: Points, shape (..., 3) [m].

        Returns:
            ``(uv [m], height [m])``: (..., 2) and (...,), height along the normal.
        """
        offset = np.asarray(points_in_world, dtype=np.float64) - self.origin_in_world
        uv = np.stack([offset @ self.right_in_world, offset @ self.up_in_world], axis=-1)
        return uv, np.asarray(offset @ self.normal_in_world, dtype=np.float64)

    def pen_rotation(self, roll_rad: float = 0.0) -> FloatArray:
        """The pen-tip orientation that points the pen into the board.

        The pen's z axis is ``-normal``. At roll 0 its x axis is the board's up and its y
        axis the board's right (on the seed's board: the seed's start orientation); a roll
        turns the pen about its own axis.

        Args:
            roll_rad: Rotation of the pen about its axis [rad].

        Returns:
            The 3x3 rotation, pen axes as columns in world axes.
        """
        cos, sin = math.cos(roll_rad), math.sin(roll_rad)
        x_axis = cos * self.up_in_world + sin * self.right_in_world
        y_axis = -sin * self.up_in_world + cos * self.right_in_world
        return np.column_stack([x_axis, y_axis, -self.normal_in_world])

    def __repr__(self) -> str:
        return (
            f"Board(origin={_listed(self.origin_in_world)} m, "
            f"normal={_listed(self.normal_in_world)}, up={_listed(self.up_in_world)}, "
            f"size={self.size_m[0]:g} x {self.size_m[1]:g} m)"
        )


@dataclass(frozen=True)
class BoardFit:
    """A board fitted to points touched with the pen.

    Attributes:
        board: The fitted board (origin at the centre of the touched points' bounding
            rectangle, right along the first two).
        residual_m: Largest distance of a point from the fitted plane [m].
        rms_residual_m: Root-mean-square distance of the points from the plane [m].
        points: How many points were fitted.
    """

    board: Board
    residual_m: float
    rms_residual_m: float
    points: int


def board_from_points(
    points_in_world: Sequence[Sequence[float]] | FloatArray,
    size_m: Sequence[float] | None = None,
) -> BoardFit:
    """Fit a board to three or more points touched with the pen on it.

    The second point lies along board-right from the first, the others anywhere on the
    board above that line (they decide which side of it is up, and so the normal, towards
    the robot). Three points define the plane; more are fitted by least squares (the
    plane through their centroid normal to the smallest singular vector). The board's
    origin, where a drawing is centred, is the centre of the touched points' bounding
    rectangle in the plane; the plate spans that rectangle (touch the board's corners),
    or ``size_m`` around its centre.

    Args:
        points_in_world: Points, shape (n, 3), n >= 3 [m].
        size_m: Board width and height [m]; the touched points' extent by default.

    Returns:
        The board and the fit's residuals.

    Raises:
        InvalidParameterError: If there are fewer than three finite points, the first two
            coincide, or the points are collinear.
    """
    points = np.asarray(points_in_world, dtype=np.float64)
    if points.ndim != 2 or points.shape[1] != 3 or points.shape[0] < 3:
        raise InvalidParameterError(
            "board_points", np.shape(points), "at least three points X,Y,Z [m]"
        )
    if not np.isfinite(points).all():
        raise InvalidParameterError("board_points", "non-finite", "finite coordinates [m]")
    centroid = points.mean(axis=0)
    spread = points - centroid
    _, singular, axes = np.linalg.svd(spread)
    scale = max(float(singular[0]), 1e-300)
    if singular[0] <= 1e-9 or singular[1] <= 1e-6 * scale:
        raise InvalidParameterError(
            "board_points", "collinear", "points that span a plane (not all on one line)"
        )
    normal = axes[2]
    right = points[1] - points[0]
    right -= float(right @ normal) * normal
    if not float(np.linalg.norm(right)) > 1e-9:
        raise InvalidParameterError(
            "board_points", "first two coincide", "a second point apart from the first"
        )
    right /= np.linalg.norm(right)
    # Up is the side of the first-second line where the other points lie.
    above = float(np.mean((points[2:] - points[0]) @ np.cross(normal, right)))
    if above < 0.0:
        normal = -normal
    up = np.cross(normal, right)
    on_plane = points - np.outer(spread @ normal, normal)
    u, v = on_plane @ right, on_plane @ up
    centre = 0.5 * (u.min() + u.max()) * right + 0.5 * (v.min() + v.max()) * up
    origin = centre + float(centroid @ normal) * normal
    extent = (float(np.ptp(u)), float(np.ptp(v)))
    if size_m is None:
        if min(extent) < MIN_TOUCHED_EXTENT_M:
            raise InvalidParameterError(
                "board_points",
                f"{extent[0] * 1e3:.0f} x {extent[1] * 1e3:.0f} mm apart",
                f"points at least {MIN_TOUCHED_EXTENT_M * 1e3:g} mm apart both ways (the "
                "board's corners), or the board's size",
            )
        size_m = extent
    distance = spread @ normal
    return BoardFit(
        Board(origin, normal, up, size_m),
        float(np.abs(distance).max()),
        float(np.sqrt(np.mean(distance**2))),
        len(points),
    )


def _listed(vector: FloatArray | Sequence[float]) -> str:
    return "(" + ", ".join(f"{float(v):.4g}" for v in vector) + ")"
