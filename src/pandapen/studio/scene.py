"""The studio's 3-D scene: the arm with its own meshes, the floor, the board, the ink.

Everything is put in a viser scene (``server.scene``) and moved by name: ``ArmView``
poses the arm's meshes from a configuration (Pinocchio's placements of the same visual
model the animation uses, pen included); ``show_board`` draws the plate and its drag
handle; ``show_strokes`` the drawing where it will be drawn (pen-up moves fainter);
``show_ink`` the ink of a preview or a run so far; ``show_markers`` the placement map.
"""

from __future__ import annotations

import io
import itertools
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing import Board, Drawing
from pandapen.robot import PenModel
from pandapen.viz import visual_model

__all__ = [
    "ArmView",
    "board_from_pose",
    "board_pose",
    "marker_colour",
    "marker_radius_m",
    "show_board",
    "show_ink",
    "show_markers",
    "show_strokes",
]

PLATE_M = 0.004
"""The board plate's thickness as drawn [m]."""
INK_RGB = (31, 63, 191)
TRAVEL_RGB = (240, 150, 40)
PLAN_RGB = (70, 80, 120)


def _wxyz(rotation: FloatArray) -> FloatArray:
    from viser import transforms

    return np.asarray(transforms.SO3.from_matrix(np.asarray(rotation)).wxyz)


class ArmView:
    """The arm's meshes in the scene, posed by a configuration.

    Args:
        scene: The viser scene (``server.scene``).
        model: The pen model whose arm and pen are shown.
        name: The scene node under which the meshes go.
    """

    def __init__(self, scene: Any, model: PenModel, name: str = "/arm") -> None:
        import pinocchio as pin
        import trimesh

        self._pin = pin
        self._full = model.full
        self._visual = visual_model(model)
        self._data = self._full.createData()
        self._geometry_data = self._visual.createData()
        self._handles: list[Any] = []
        for obj in self._visual.geometryObjects:
            node = f"{name}/{obj.name}"
            if obj.meshPath:
                meshes = trimesh.load(obj.meshPath)
                buffer = io.BytesIO()
                meshes.export(buffer, file_type="glb")  # type: ignore[no-untyped-call]
                handle = scene.add_glb(node, buffer.getvalue(), scale=tuple(obj.meshScale))
            else:  # the pen (or a rod of the stick figure): a cylinder along z
                shape = obj.geometry
                colour = tuple(int(255 * c) for c in obj.meshColor[:3])
                handle = scene.add_cylinder(
                    node, radius=float(shape.radius), height=2.0 * float(shape.halfLength),
                    color=colour,
                )  # fmt: skip
            self._handles.append(handle)

    def show(self, q_rad: FloatArray) -> None:
        """Pose every mesh at the arm's configuration ``q_rad`` (seven joints) [rad]."""
        pin = self._pin
        q = np.asarray(q_rad, dtype=np.float64)
        pin.forwardKinematics(self._full, self._data, q)
        pin.updateGeometryPlacements(self._full, self._data, self._visual, self._geometry_data)
        for handle, placement in zip(self._handles, self._geometry_data.oMg, strict=True):
            handle.position = np.asarray(placement.translation)
            handle.wxyz = _wxyz(placement.rotation)


def board_pose(board: Board) -> tuple[FloatArray, FloatArray]:
    """The board's handle: at the middle of its top edge, its axes the board's (wxyz).

    The handle is off the drawing (which is centred on the origin), so that it hides
    none of it.
    """
    top = np.asarray(board.origin_in_world) + 0.5 * board.size_m[1] * board.up_in_world
    return top, _wxyz(board.rotation_in_world)


def board_from_pose(board: Board, position: Any, wxyz: Any) -> Board:
    """The board whose handle is at a pose (``board_pose``'s), its size kept."""
    from viser import transforms

    rotation = np.asarray(transforms.SO3(np.asarray(wxyz, dtype=np.float64)).as_matrix())
    origin = np.asarray(position, dtype=np.float64) - 0.5 * board.size_m[1] * rotation[:, 1]
    return Board(origin, rotation[:, 2], rotation[:, 1], board.size_m)


def show_board(scene: Any, board: Board) -> Any:
    """The board's drag handle (move and turn it) and its plate, behind its plane.

    What is drawn on the board goes under the handle (``show_strokes``), in board
    coordinates: it moves with it in the page while it is dragged.

    Returns:
        The handle (``TransformControlsHandle``).
    """
    origin, wxyz = board_pose(board)
    width, height = board.size_m
    handle = scene.add_transform_controls(
        "/board", scale=0.2, line_width=3.0, position=origin, wxyz=wxyz
    )
    scene.add_frame("/board/face", show_axes=False, position=(0.0, -0.5 * height, 0.0))
    scene.add_box(
        "/board/face/plate", color=(246, 246, 240), dimensions=(width, height, PLATE_M),
        position=(0.0, 0.0, -0.5 * PLATE_M), opacity=0.85,
    )  # fmt: skip
    return handle


def show_strokes(scene: Any, drawing: Drawing) -> None:
    """The drawing on the board where it will be drawn, its pen-up moves fainter."""
    segments = [np.stack([s[:-1], s[1:]], axis=1) for s in drawing.strokes if len(s) > 1]
    strokes = drawing.strokes
    jumps = [np.stack([a[-1], b[0]]) for a, b in itertools.pairwise(strokes)]
    for name, pieces, colour, width in (
        ("/board/face/strokes", segments, PLAN_RGB, 2.5),
        ("/board/face/travel", jumps, TRAVEL_RGB, 1.0),
    ):
        if not pieces:
            scene.remove_by_name(name)
            continue
        flat = np.asarray(np.concatenate(pieces) if name.endswith("strokes") else pieces)
        local = np.concatenate([flat, np.full((*flat.shape[:2], 1), 0.5e-3)], axis=2)
        scene.add_line_segments(
            name, local, colors=colour, thickness=width, thickness_units="screen"
        )


def show_ink(scene: Any, tip_in_world: FloatArray, pen_down: FloatArray, board: Board) -> None:
    """The ink so far: the pen tip's path while it is down, on the board."""
    tip = np.asarray(tip_in_world, dtype=np.float64)
    down = np.asarray(pen_down, dtype=bool)
    both = down[:-1] & down[1:]
    if len(tip) < 2 or not both.any():
        scene.remove_by_name("/ink")
        return
    lift = 1.0e-3 * np.asarray(board.normal_in_world)
    pairs = np.stack([tip[:-1][both], tip[1:][both]], axis=1) + lift
    scene.add_line_segments("/ink", pairs, colors=INK_RGB, thickness=4.0, thickness_units="screen")


def marker_colour(row: Any) -> tuple[int, int, int]:
    """A placement row's colour: green feasible, red not, yellow reached, grey not."""
    if row.planned:
        return (40, 170, 60) if row.feasible else (210, 50, 40)
    if row.screened:
        return (230, 190, 40)
    return (170, 170, 170)


def marker_radius_m(row: Any) -> float:
    """A placement row's sphere: larger the more margin its joints keep [m]."""
    margin = row.worst_margin_rad
    share = float(np.clip(margin / 1.0, 0.0, 1.0)) if np.isfinite(margin) else 0.0
    return 0.006 + 0.01 * share


def show_markers(scene: Any, rows: list[Any]) -> list[Any]:
    """The placement map: one sphere per board tried, coloured by its outcome.

    Returns:
        The spheres' handles (clickable), in the order of ``rows``.
    """
    scene.remove_by_name("/place")
    return [
        scene.add_icosphere(
            f"/place/{k:03d}", radius=marker_radius_m(row), color=marker_colour(row),
            position=np.asarray(row.candidate.origin_in_world), subdivisions=2,
        )
        for k, row in enumerate(rows)
    ]  # fmt: skip
