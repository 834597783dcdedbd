"""The arm's visual geometry: the URDF's meshes and the pen, or the seed's stick figure.

The pictures that show the arm in 3-D (the HTML animation, the studio's scene) take their
bodies from here, so that every view shows the arm the planner checks: its links, and
the pen at the flange as long as the model's.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.robot.model import PenModel

__all__ = ["PEN_RADIUS_M", "visual_model"]

PEN_RADIUS_M = 0.006
"""The pen's radius as drawn [m]."""
_ROD_RADIUS_M = 0.02


def visual_model(model: PenModel) -> Any:
    """The arm's visual geometry: URDF meshes and a pen, or a stick figure for seed-dh.

    Returns:
        A Pinocchio ``GeometryModel`` on ``model.full``.
    """
    import pinocchio as pin

    coal = _coal()
    if model.geometry == "urdf":
        from pandapen_urdf import mesh_package_dir, urdf_path

        visual = pin.buildGeomFromUrdf(
            model.full,
            str(urdf_path()),
            pin.GeometryType.VISUAL,
            package_dirs=[str(mesh_package_dir())],
        )
        frame = model.full.frames[model.full_pen_frame_id]
        flange = model.full.frames[model.full.getFrameId("panda_link8")].placement
        _rod(
            pin,
            coal,
            visual,
            "pen",
            frame.parentJoint,
            flange.translation,
            frame.placement.translation,
            PEN_RADIUS_M,
            (0.1, 0.1, 0.1, 1.0),
        )
        return visual
    visual = pin.GeometryModel()
    full = model.full
    for joint in range(1, full.njoints):
        children = [j for j in range(1, full.njoints) if full.parents[j] == joint]
        ends = [full.jointPlacements[j].translation for j in children]
        if joint == full.njoints - 1:
            ends.append(full.frames[model.full_pen_frame_id].placement.translation)
        for end in ends:
            _rod(
                pin,
                coal,
                visual,
                f"link{joint}",
                joint,
                np.zeros(3),
                end,
                _ROD_RADIUS_M,
                (0.95, 0.55, 0.1, 1.0),
            )
    return visual


def _rod(
    pin: Any,
    coal: Any,
    visual: Any,
    name: str,
    joint: int,
    start: FloatArray,
    end: FloatArray,
    radius: float,
    color: tuple[float, float, float, float],
) -> None:
    """Add a cylinder from ``start`` to ``end`` (in the joint's frame) to ``visual``."""
    axis = np.asarray(end, dtype=np.float64) - np.asarray(start, dtype=np.float64)
    length = float(np.linalg.norm(axis))
    if length < 1e-9:
        return
    rotation = pin.Quaternion.FromTwoVectors(np.array([0.0, 0.0, 1.0]), axis / length)
    placement = pin.SE3(rotation.matrix(), 0.5 * (np.asarray(start) + np.asarray(end)))
    obj = pin.GeometryObject(
        f"{name}_{visual.ngeoms}", joint, placement, coal.Cylinder(radius, length)
    )
    obj.meshColor = np.array(color)
    visual.addGeometryObject(obj)


def _coal() -> Any:
    try:
        import coal
    except ImportError:  # Pinocchio 3 before coal was renamed
        import hppfcl as coal
    return coal
