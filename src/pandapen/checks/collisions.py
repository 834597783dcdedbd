"""Nothing collides: the floor, the arm itself and the board, along a trace.

The arm's collision geometry is the URDF's (example-robot-data's Panda collision meshes,
as their convex hulls) plus the pen, a capsule from just beyond the flange to short of its
tip. Self-collision pairs are every pair of links except the SRDF's disabled ones (the
Panda's adjacent and never-touching links) and the pen against the link it is mounted on.
Distances come from Pinocchio's collision API (``computeDistances`` over the pairs, coal
underneath). The floor is the plane
z = ``floor_z_m`` (every link but the base, which stands on it, and the pen stay above
it); the board is a plate of the board's size with a thickness behind its surface that
no link and no part of the pen but its tip may touch.

Samples are checked wherever the arm has moved by more than ``step_rad`` (on any joint)
since the last checked one, and at the first and last sample.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np

from pandapen._validation import FloatArray, finite_float, positive_float
from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace

__all__ = ["DEFAULT_FLOOR_Z_M", "Clearance", "CollisionReport", "check_collisions"]

DEFAULT_FLOOR_Z_M = 0.0
"""The plane the robot stands on [m, world z]."""
BOARD_THICKNESS_M = 0.02
"""Thickness of the board plate behind its surface [m]."""
PEN_RADIUS_M = 0.006
PEN_CLEAR_OF_FLANGE_M = 0.01
PEN_TIP_FREE_M = 0.012
"""The pen's capsule starts this far beyond the flange and stops this far short of its
tip (radius included), so that the tip may touch the board and the mount is not a hit."""
DEFAULT_STEP_RAD = 0.01
TIE_M = 1e-6
"""Distances this close count as equal: the earliest of them is reported [m]."""


@dataclass(frozen=True)
class Clearance:
    """The smallest distance found for one kind of check, and where.

    Attributes:
        kind: ``"floor"``, ``"self"`` or ``"board"``.
        distance_m: Smallest distance over the checked samples [m]; negative: penetration.
        pair: The two bodies (``("panda_link5", "floor")``).
        time_s: When [s].
    """

    kind: str
    distance_m: float
    pair: tuple[str, str]
    time_s: float

    def describe(self) -> str:
        """One sentence for the user."""
        verb = "collides with" if self.distance_m <= 0.0 else "comes within"
        gap = "" if self.distance_m <= 0.0 else f" {self.distance_m * 1e3:.1f} mm of"
        return f"{self.pair[0]} {verb}{gap} {self.pair[1]} at t = {self.time_s:.3f} s"


@dataclass(frozen=True)
class CollisionReport:
    """Clearances along a trace, and the first collision.

    Attributes:
        clearances: The closest approach for each kind of check.
        first_collision: The earliest sample where something touches (None if nothing).
        checked_samples: How many samples were checked.
    """

    clearances: tuple[Clearance, ...]
    first_collision: Clearance | None
    checked_samples: int

    @property
    def ok(self) -> bool:
        """Whether nothing collides."""
        return self.first_collision is None


def check_collisions(
    model: PenModel,
    trace: Trace,
    *,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
    board: bool = True,
    step_rad: float = DEFAULT_STEP_RAD,
) -> CollisionReport:
    """Check the floor, self-collisions and the board along a trace.

    Args:
        model: The model the trace was made with (``urdf`` geometry).
        trace: The trace.
        floor_z_m: Height of the floor [m].
        board: Whether to check the trace's board (the plate of its size).
        step_rad: Largest joint motion between two checked samples [rad].

    Returns:
        The report.

    Raises:
        InvalidParameterError: If a parameter is out of range or the trace is not one
            of ``model``.
    """
    import pinocchio as pin

    model.check_trace(trace)
    floor = finite_float("floor_z", floor_z_m)
    step = positive_float("collision_step", step_rad)
    geometry, names = _collision_model(model.pen_length_m, model.geometry)
    geometry = geometry.copy()
    coal = pin.coal if hasattr(pin, "coal") else __import__("coal")
    extra = _add_environment(pin, coal, geometry, trace, floor, board)
    pairs = _pairs(geometry, names, extra)
    for _, a, b in pairs:
        geometry.addCollisionPair(pin.CollisionPair(a, b))
    data, geometry_data = model.full.createData(), geometry.createData()
    samples = _samples(trace.q_rad, step)
    closest: dict[str, list[Clearance]] = {}  # per kind, the closest pair at each sample
    first: Clearance | None = None
    labels = [obj.name for obj in geometry.geometryObjects]  # the floor and board included
    for k in samples:
        # All pairs at once in Pinocchio's C++ loop (coal's distance per pair).
        pin.computeDistances(model.full, data, geometry, geometry_data, trace.q_rad[k])
        here: dict[str, tuple[float, int, int]] = {}
        for (kind, a, b), result in zip(pairs, geometry_data.distanceResults, strict=True):
            distance = float(result.min_distance)
            if kind not in here or distance < here[kind][0]:
                here[kind] = (distance, a, b)
        at_k = [
            Clearance(kind, distance, (labels[a], labels[b]), float(trace.t_s[k]))
            for kind, (distance, a, b) in here.items()
        ]
        for clearance in at_k:
            closest.setdefault(clearance.kind, []).append(clearance)
        touching = [c for c in at_k if c.distance_m <= 0.0]
        if first is None and touching:
            first = min(touching, key=lambda c: c.distance_m)  # the deepest, at the earliest
    found = {kind: _earliest_smallest(values) for kind, values in closest.items()}
    order = {"floor": 0, "self": 1, "board": 2}
    clearances = tuple(sorted(found.values(), key=lambda c: order[c.kind]))
    return CollisionReport(clearances, first, len(samples))


def _earliest_smallest(clearances: list[Clearance]) -> Clearance:
    """The earliest clearance within ``TIE_M`` of the smallest (ties are common: a lift)."""
    smallest = min(c.distance_m for c in clearances)
    return next(c for c in clearances if c.distance_m <= smallest + TIE_M)


def _samples(q: FloatArray, step: float) -> list[int]:
    """The first and last samples, and every one the arm has moved ``step`` away from."""
    chosen = [0]
    for k in range(1, len(q)):
        if np.abs(q[k] - q[chosen[-1]]).max() >= step:
            chosen.append(k)
    if chosen[-1] != len(q) - 1:
        chosen.append(len(q) - 1)
    return chosen


@cache
def _collision_model(pen_length_m: float, geometry: str) -> tuple[Any, tuple[str, ...]]:
    """The arm's collision geometry with the pen, and the SRDF-filtered link names."""
    import pinocchio as pin

    from pandapen.errors import InvalidParameterError
    from pandapen.robot.model import load_model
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
    pin: Any, coal: Any, geometry: Any, trace: Trace, floor: float, board: bool
) -> dict[str, int]:
    """The floor and the board plate as fixed bodies; their indices by kind."""
    added = {}
    floor_object = pin.GeometryObject(
        "floor", 0, pin.SE3.Identity(), coal.Halfspace(np.array([0.0, 0.0, 1.0]), floor)
    )
    added["floor"] = geometry.addGeometryObject(floor_object)
    if board:
        plate = trace.path.board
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
            a, b = _link(names[i]), _link(names[j])
            if (a, b) in disabled or (b, a) in disabled or a == b:
                continue
            if "pen" in (a, b) and {a, b} & {"panda_link7", "panda_link6"}:
                continue  # the pen is mounted on the flange of link 7, beside link 6
            pairs.append(("self", i, j))
    for i in links:
        if _link(names[i]) != "panda_link0":  # the base stands on the floor
            pairs.append(("floor", i, extra["floor"]))
        if "board" in extra:
            pairs.append(("board", i, extra["board"]))
    return pairs


def _link(name: str) -> str:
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
