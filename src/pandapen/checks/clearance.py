"""How far a configuration is from touching anything: the scene a motion planner asks.

The same bodies ``checks.collisions`` checks a trace against (the arm's convex collision
meshes, the pen's capsule, the floor, the board's plate, the SRDF's pairs), built once and
asked one configuration at a time: the smallest distance between any checked pair, and
the pen tip's height in front of the board wherever it is over the plate (the tip may
not go behind the surface off the strokes). A planner keeps every state it samples at
least a margin clear of both.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np

from pandapen._validation import FloatArray, finite_float
from pandapen.drawing.board import Board
from pandapen.robot.model import PenModel

__all__ = ["BOARD_THICKNESS_M", "DEFAULT_FLOOR_Z_M", "Obstacle", "Scene", "link_of"]

DEFAULT_FLOOR_Z_M = 0.0
"""The plane the robot stands on [m, world z]."""
BOARD_THICKNESS_M = 0.02
"""Thickness of the board plate behind its surface [m]."""
PEN_RADIUS_M = 0.006
PEN_CLEAR_OF_FLANGE_M = 0.01
PEN_TIP_FREE_M = 0.012
"""The pen's capsule starts this far beyond the flange and stops this far short of its
tip (radius included), so that the tip may touch the board and the mount is not a hit."""


@dataclass(frozen=True)
class Obstacle:
    """The closest pair of bodies at a configuration.

    Attributes:
        distance_m: Their distance [m]; zero or negative where they touch.
        pair: The two bodies' names (``("panda_link6_0", "board")``, ``("pen tip", "board")``).
    """

    distance_m: float
    pair: tuple[str, str]

    def describe(self) -> str:
        """In words: ``panda_link6_0 is 3.0 mm from board``."""
        if self.distance_m <= 0.0:
            depth = -self.distance_m * 1e3
            return f"{self.pair[0]} touches {self.pair[1]} ({depth:.1f} mm deep)"
        return f"{self.pair[0]} is {self.distance_m * 1e3:.1f} mm from {self.pair[1]}"


class Scene:
    """The arm, its pen, the floor and a board, ready to be asked for clearances.

    Args:
        model: The model (``urdf`` geometry); its locks do not matter.
        board: The board, or None for none.
        floor_z_m: Height of the floor [m].

    Raises:
        InvalidParameterError: If the model has no collision geometry.
    """

    def __init__(
        self, model: PenModel, board: Board | None, *, floor_z_m: float = DEFAULT_FLOOR_Z_M
    ) -> None:
        import pinocchio as pin

        floor = finite_float("floor_z", floor_z_m)
        geometry, names = _collision_model(model.pen_length_m, model.geometry)
        geometry = geometry.copy()
        coal = pin.coal if hasattr(pin, "coal") else __import__("coal")
        extra = _add_environment(pin, coal, geometry, board, floor)
        self.pairs = _pairs(geometry, names, extra)
        """(kind, a, b) of every pair checked: ``"self"``, ``"floor"`` or ``"board"``."""
        for _, a, b in self.pairs:
            geometry.addCollisionPair(pin.CollisionPair(a, b))
        self.labels = [obj.name for obj in geometry.geometryObjects]
        """Every body's name, the floor and the board included, by index."""
        self._pin: Any = pin
        self._model = model
        self._geometry = geometry
        self._data = model.full.createData()
        self._geometry_data = geometry.createData()
        self._board = board
        self.checks = 0
        """How many configurations were asked (a planner's effort)."""

    def closest(self, q_rad: FloatArray) -> Obstacle:
        """The closest pair at a full configuration, the pen tip's height included.

        Args:
            q_rad: Full configuration, (7,) [rad].

        Returns:
            The closest pair (the pen tip and the board where the tip is nearer the
            board's surface, over the plate, than any pair of bodies).
        """
        q = np.asarray(q_rad, dtype=np.float64)
        distances = self.distances_m(q)
        k = int(np.argmin(distances))
        _, a, b = self.pairs[k]
        found = Obstacle(float(distances[k]), (self.labels[a], self.labels[b]))
        if self._board is not None:
            tip = self._model.pen_tip_positions(q[None, :])
            uv, height = self._board.to_board(tip)
            width, tall = self._board.size_m
            over = abs(uv[0, 0]) <= 0.5 * width and abs(uv[0, 1]) <= 0.5 * tall
            if over and float(height[0]) < found.distance_m:
                found = Obstacle(float(height[0]), ("pen tip", "board"))
        return found

    def distances_m(self, q_rad: FloatArray) -> FloatArray:
        """Every pair's distance at a full configuration, in ``pairs``' order [m]."""
        self.checks += 1
        self._pin.computeDistances(
            self._model.full, self._data, self._geometry, self._geometry_data, q_rad
        )
        return np.array([r.min_distance for r in self._geometry_data.distanceResults])

    def clearance_m(self, q_rad: FloatArray) -> float:
        """The closest pair's distance at a full configuration [m] (see ``closest``)."""
        return self.closest(q_rad).distance_m


@cache
def _collision_model(pen_length_m: float, geometry: str) -> tuple[Any, tuple[str, ...]]:
    """The arm's collision geometry with the pen, and the SRDF-filtered link names."""
    import pinocchio as pin

    from pandapen.errors import InvalidParameterError
    from pandapen.robot.loading import load_model
    from pandapen_urdf import mesh_package_dir, urdf_path

    if geometry != "urdf":
        raise InvalidParameterError("model", geometry, "urdf for collision checks")
    full = load_model(pen_length_m, 0.0, {}, geometry).full
    collision = pin.buildGeomFromUrdf(
        full, str(urdf_path()), pin.GeometryType.COLLISION, package_dirs=[str(mesh_package_dir())]
    )
    for obj in collision.geometryObjects:
        obj.geometry.buildConvexRepresentation(False)
        obj.geometry = obj.geometry.convex
    coal = pin.coal if hasattr(pin, "coal") else __import__("coal")
    flange = full.frames[full.getFrameId("panda_link8")]
    start = PEN_CLEAR_OF_FLANGE_M + PEN_RADIUS_M
    length = pen_length_m - PEN_TIP_FREE_M - PEN_RADIUS_M - start
    if length > 0.0:
        placement = flange.placement * pin.SE3(np.eye(3), np.array([0, 0, start + length / 2]))
        pen = pin.GeometryObject(
            "pen", flange.parentJoint, placement, coal.Capsule(PEN_RADIUS_M, length)
        )
        pen.parentFrame = full.getFrameId("panda_link8")
        collision.addGeometryObject(pen)
    return collision, tuple(obj.name for obj in collision.geometryObjects)


def _add_environment(
    pin: Any, coal: Any, geometry: Any, plate: Board | None, floor: float
) -> dict[str, int]:
    """The floor and the board plate as fixed bodies; their indices by kind."""
    added = {}
    floor_object = pin.GeometryObject(
        "floor", 0, pin.SE3.Identity(), coal.Halfspace(np.array([0.0, 0.0, 1.0]), floor)
    )
    added["floor"] = geometry.addGeometryObject(floor_object)
    if plate is not None:
        width, height = plate.size_m
        centre = plate.origin_in_world - 0.5 * BOARD_THICKNESS_M * plate.normal_in_world
        placement = pin.SE3(plate.rotation_in_world, centre)
        box = coal.Box(width, height, BOARD_THICKNESS_M)
        added["board"] = geometry.addGeometryObject(pin.GeometryObject("board", 0, placement, box))
    return added


def _pairs(
    geometry: Any, names: tuple[str, ...], extra: dict[str, int]
) -> list[tuple[str, int, int]]:
    """(kind, a, b) for every pair to check."""
    disabled = _disabled_pairs()
    links = list(range(len(names)))
    pairs: list[tuple[str, int, int]] = []
    for i in links:
        for j in links:
            if j <= i:
                continue
            a, b = link_of(names[i]), link_of(names[j])
            if (a, b) in disabled or (b, a) in disabled or a == b:
                continue
            if "pen" in (a, b) and {a, b} & {"panda_link7", "panda_link6"}:
                continue  # the pen is mounted on the flange of link 7, beside link 6
            pairs.append(("self", i, j))
    for i in links:
        if link_of(names[i]) != "panda_link0":  # the base stands on the floor
            pairs.append(("floor", i, extra["floor"]))
        if "board" in extra:
            pairs.append(("board", i, extra["board"]))
    return pairs


def link_of(name: str) -> str:
    """``panda_link5_0`` (a geometry's name) -> ``panda_link5``."""
    return name if name == "pen" else name.rsplit("_", 1)[0]


@cache
def _disabled_pairs() -> frozenset[tuple[str, str]]:
    """The SRDF's disabled collision pairs of the Panda (example-robot-data)."""
    import re

    from pandapen_urdf import mesh_package_dir

    srdf = mesh_package_dir() / "example-robot-data" / "robots" / "panda_description" / "srdf"
    text = (srdf / "panda.srdf").read_text()
    found = re.findall(r'<disable_collisions\s+link1="([^"]+)"\s+link2="([^"]+)"', text)
    return frozenset((a, b) for a, b in found)
