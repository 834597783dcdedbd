"""A self-contained HTML animation of the arm drawing, with Pinocchio's Meshcat visualizer.

The Panda's own meshes (example-robot-data's ``panda_description``) follow the traced
joint trajectory; a stick at the flange is the pen, a thin plate is the board, and the
ink trail appears on the board as the pen passes. meshcat records the scene and the
animation and writes one HTML file that embeds its viewer (three.js) and every mesh:
it plays from disk, offline, with play/pause and a time slider under "Open Controls".
The seed's D-H model has no meshes of its own (its frames are not the URDF's links): it
is drawn as a stick figure, one rod per link.

meshcat is an optional dependency: ``pip install 'pandapen[viz]'``.
"""

from __future__ import annotations

import base64
import contextlib
import io
import re
from itertools import pairwise
from pathlib import Path
from typing import Any

import numpy as np

from pandapen._validation import FloatArray, positive_int
from pandapen.errors import InvalidParameterError, MissingDependencyError
from pandapen.io.export import atomic_path
from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace
from pandapen.viz.geometry import visual_model

__all__ = ["BACKGROUND_RGB", "animate_trace", "require_viewer"]

BACKGROUND_RGB = (0.80, 0.84, 0.90)
"""The page's uniform background colour (the Panda's links are white)."""

_TRAIL_RADIUS_M = 0.003
_TRAIL_SEGMENTS = 240


def require_viewer() -> None:
    """Check that the optional viewer is installed, before any work is done.

    Raises:
        MissingDependencyError: If meshcat is not installed.
    """
    import importlib.util

    try:
        found = importlib.util.find_spec("meshcat") is not None
    except (ImportError, ValueError):  # a broken or stubbed-out meshcat
        found = False
    if not found:
        raise MissingDependencyError("meshcat", "viz", "the HTML animation")


def animate_trace(
    model: PenModel, trace: Trace, path: Path | str, *, max_frames: int = 300
) -> Path:
    """Write an HTML page that plays the arm drawing the traced circle.

    Args:
        model: The model the trace was made with.
        trace: The traced circle.
        path: Destination HTML file, written atomically.
        max_frames: Frames at most: the trace is subsampled to fit, and the frame rate
            set so that the animation plays in the trace's period.

    Returns:
        The path written.

    Raises:
        MissingDependencyError: If meshcat is not installed.
        InvalidParameterError: If ``max_frames`` is not a whole number >= 2.
    """
    frame_budget = positive_int("max_frames", max_frames)
    if frame_budget < 2:
        raise InvalidParameterError("max_frames", max_frames, "a whole number >= 2")
    try:
        import meshcat
        import meshcat.animation
        import meshcat.geometry as geometry
        from pinocchio.visualize import MeshcatVisualizer
    except ImportError as exc:
        raise MissingDependencyError("meshcat", "viz", "the HTML animation") from exc
    import pinocchio as pin

    full = model.full
    visual = visual_model(model)
    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its server's URL
        viewer = meshcat.Visualizer()
    try:
        visualizer = MeshcatVisualizer(full, visual, visual)
        visualizer.initViewer(viewer=viewer, open=False)
        visualizer.loadViewerModel(rootNodeName="panda")
        _stage(viewer, geometry, trace)
        trail, drawn_at = _trail(viewer, geometry, trace)

        # One keyframe per frame number, so that keyframe times are distinct.
        count = min(frame_budget, len(trace.q_rad))
        samples = np.linspace(0, len(trace.q_rad) - 1, count).round().astype(int)
        framerate = (count - 1) / trace.path.duration_s  # plays in real time
        animation = meshcat.animation.Animation(default_framerate=framerate)
        data, geometry_data = full.createData(), visual.createData()
        names = [
            visualizer.getViewerNodeName(obj, pin.GeometryType.VISUAL)
            for obj in visual.geometryObjects
        ]
        for index, k in enumerate(samples):
            pin.forwardKinematics(full, data, trace.q_rad[k])
            pin.updateGeometryPlacements(full, data, visual, geometry_data)
            with animation.at_frame(viewer, index) as frame:
                for name, placement in zip(names, geometry_data.oMg, strict=True):
                    frame[name].set_transform(placement.homogeneous)
                # Every segment's visibility at every frame: meshcat's tracks do not
                # hold a boolean between sparse keyframes (seen in the browser).
                for node, sample in zip(trail, drawn_at, strict=True):
                    frame[node].set_property("visible", "boolean", bool(k >= sample))
        viewer.set_animation(animation, play=True, repetitions=1000)
        html = _in_order(viewer.static_html())
    finally:
        _stop(viewer)
    target = Path(path)
    with atomic_path(target) as temporary:
        temporary.write_text(html, encoding="utf-8")
    return target


_COMMAND = re.compile(
    r'fetch\("data:application/octet-binary;base64,([A-Za-z0-9+/=]*)"\)\s*'
    r"\.then\(res => res\.arrayBuffer\(\)\)\s*"
    r"\.then\(buffer => viewer\.handle_command_bytearray\(new Uint8Array\(buffer\)\)\);"
)


def _in_order(html: str) -> str:
    """Make the page start the animation only once every object of the scene exists.

    meshcat's page fetches each command from a data URL and runs it when its fetch
    resolves: the short animation command can run before a long mesh command and bind
    to an object that does not exist yet, which then never moves. Here the scene's
    commands run as they arrive, as before, and the animation's after all of them.
    """
    payloads = _COMMAND.findall(html)
    first = _COMMAND.search(html)
    if first is None:
        return html
    animation = [p for p in payloads if b"set_animation" in base64.b64decode(p)]
    scene = [p for p in payloads if p not in animation]

    def listed(items: list[str]) -> str:
        return "[" + ",".join(f'"{item}"' for item in items) + "]"

    script = (
        "(() => {\n"
        '  const load = (c) => fetch("data:application/octet-binary;base64," + c)\n'
        "    .then((response) => response.arrayBuffer());\n"
        "  const run = (buffer) => viewer.handle_command_bytearray(new Uint8Array(buffer));\n"
        f"  const scene = {listed(scene)};\n"
        f"  const animation = {listed(animation)};\n"
        "  Promise.all(scene.map((c) => load(c).then(run)))\n"
        "    .then(() => Promise.all(animation.map(load)))\n"
        "    .then((buffers) => buffers.forEach(run));\n"
        "})();"
    )
    body = _COMMAND.sub("", html[first.start() :])
    return html[: first.start()] + script + body


def _stage(viewer: Any, geometry: Any, trace: Trace) -> None:
    """A plain background (the links are white), the board, a camera on arm and board."""
    viewer["/Grid"].set_property("visible", False)
    viewer["/Axes"].set_property("visible", False)
    viewer["/Background"].set_property("top_color", list(BACKGROUND_RGB))
    viewer["/Background"].set_property("bottom_color", list(BACKGROUND_RGB))
    board = trace.path.board
    width, height = board.size_m
    plate = geometry.Box([width, height, 0.004])
    viewer["board"].set_object(plate, geometry.MeshLambertMaterial(color=0xC8B99A, opacity=0.6))
    placement = np.eye(4)
    placement[:3, :3] = board.rotation_in_world  # box axes: right, up, normal
    placement[:3, 3] = board.origin_in_world - 0.004 * board.normal_in_world  # behind the ink
    viewer["board"].set_transform(placement)
    # The camera looks at the world origin: shift the scene so that the point looked at,
    # between the arm's base and the board, is there.
    origin = board.origin_in_world
    target = np.array([0.5 * origin[0], 0.5 * origin[1], 0.6 * origin[2]])
    viewer.set_transform(_translation(-target))
    # The camera's node is y-up: (x, y, z) there is (x, z, -y) in the world.
    offset = np.array([0.6, -0.85, 0.25])
    viewer["/Cameras/default/rotated/<object>"].set_property(
        "position", [offset[0], offset[2], -offset[1]]
    )


def _trail(viewer: Any, geometry: Any, trace: Trace) -> tuple[list[str], list[int]]:
    """The ink: short rods along the pen tip's path while it is down, hidden until drawn.

    Returns:
        The rods' node names, and for each the sample from which it is shown.
    """
    tip, down, stroke = trace.pen_tip_in_world, trace.path.pen_down, trace.path.stroke
    ends = np.unique(np.linspace(0, len(tip) - 1, _TRAIL_SEGMENTS + 1).round().astype(int))
    nodes: list[str] = []
    shown_from: list[int] = []
    material = geometry.MeshLambertMaterial(color=0x1F3FBF)
    for a, b in pairwise(ends.tolist()):
        inked = np.flatnonzero(down[a : b + 1]) + a  # the samples of this arc on the board
        if inked.size < 2 or stroke[inked[0]] != stroke[inked[-1]]:
            continue
        start, end = tip[inked[0]], tip[inked[-1]]
        axis = end - start
        length = float(np.linalg.norm(axis))
        node = f"trail/{len(nodes):03d}"
        nodes.append(node)
        shown_from.append(int(inked[-1]))
        viewer[node].set_object(geometry.Cylinder(max(length, 1e-4), _TRAIL_RADIUS_M), material)
        viewer[node].set_transform(_along(axis, 0.5 * (start + end)))
        viewer[node].set_property("visible", False)
    return nodes, shown_from


def _along(axis: FloatArray, centre: FloatArray) -> FloatArray:
    """A transform whose y axis (meshcat's cylinder axis) points along ``axis``."""
    norm = float(np.linalg.norm(axis))
    y = axis / norm if norm > 0 else np.array([0.0, 1.0, 0.0])
    helper = np.array([1.0, 0.0, 0.0]) if abs(y[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    x = np.cross(y, helper)
    x /= np.linalg.norm(x)
    z = np.cross(x, y)
    transform = np.eye(4)
    transform[:3, :3] = np.column_stack([x, y, z])
    transform[:3, 3] = centre
    return transform


def _translation(offset: FloatArray) -> FloatArray:
    transform = np.eye(4)
    transform[:3, 3] = offset
    return transform


def _stop(viewer: Any) -> None:
    """Stop the meshcat server process the viewer started."""
    process = getattr(viewer.window, "server_proc", None)
    if process is not None:
        process.kill()
        process.wait()
