"""An independent reading of URDF files in plain numpy, for the tests.

Parses links, joints and inertials with xml.etree and computes link poses by chaining
joint origins (xyz, rpy) and axis rotations, without Pinocchio.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np


def floats(text: str | None, default: str = "0 0 0") -> np.ndarray:
    return np.array([float(v) for v in (text or default).split()])


@dataclass
class Joint:
    name: str
    kind: str
    parent: str
    child: str
    xyz: np.ndarray
    rpy: np.ndarray
    axis: np.ndarray
    limit: dict[str, float]


@dataclass
class Inertial:
    mass: float
    xyz: np.ndarray
    rpy: np.ndarray
    inertia: dict[str, float]


Parsed = tuple[dict[str, Joint], dict[str, Inertial]]


def parse(path: Path) -> Parsed:
    root = ET.parse(path).getroot()
    joints: dict[str, Joint] = {}
    for j in root.findall("joint"):
        origin = j.find("origin")
        axis = j.find("axis")
        limit = j.find("limit")
        joints[j.attrib["name"]] = Joint(
            name=j.attrib["name"],
            kind=j.attrib["type"],
            parent=j.find("parent").attrib["link"],  # type: ignore[union-attr]
            child=j.find("child").attrib["link"],  # type: ignore[union-attr]
            xyz=floats(origin.get("xyz") if origin is not None else None),
            rpy=floats(origin.get("rpy") if origin is not None else None),
            axis=floats(axis.get("xyz") if axis is not None else None, "1 0 0"),
            limit={k: float(v) for k, v in (limit.attrib if limit is not None else {}).items()},
        )
    inertials: dict[str, Inertial] = {}
    for link in root.findall("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        origin = inertial.find("origin")
        inertials[link.attrib["name"]] = Inertial(
            mass=float(inertial.find("mass").attrib["value"]),  # type: ignore[union-attr]
            xyz=floats(origin.get("xyz") if origin is not None else None),
            rpy=floats(origin.get("rpy") if origin is not None else None),
            inertia={
                k: float(v)
                for k, v in inertial.find("inertia").attrib.items()  # type: ignore[union-attr]
            },
        )
    return joints, inertials


def rotation_rpy(rpy: np.ndarray) -> np.ndarray:
    roll, pitch, yaw = rpy
    cr, sr, cp, sp, cy, sy = (
        np.cos(roll),
        np.sin(roll),
        np.cos(pitch),
        np.sin(pitch),
        np.cos(yaw),
        np.sin(yaw),
    )
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return np.asarray(rz @ ry @ rx)


def rotation_axis(axis: np.ndarray, angle: float) -> np.ndarray:
    k = axis / np.linalg.norm(axis)
    skew = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.asarray(np.eye(3) + np.sin(angle) * skew + (1 - np.cos(angle)) * skew @ skew)


def homogeneous(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = rotation
    t[:3, 3] = translation
    return t


def link_poses(
    joints: dict[str, Joint], q: dict[str, float], root: str = "panda_link0"
) -> dict[str, np.ndarray]:
    """World pose (4x4) of every link, the joint values ``q`` by joint name [rad]."""
    poses = {root: np.eye(4)}
    pending = list(joints.values())
    while pending:
        progress = False
        for joint in list(pending):
            if joint.parent not in poses:
                continue
            motion = np.eye(4)
            if joint.kind == "revolute":
                motion = homogeneous(rotation_axis(joint.axis, q.get(joint.name, 0.0)), np.zeros(3))
            origin = homogeneous(rotation_rpy(joint.rpy), joint.xyz)
            poses[joint.child] = poses[joint.parent] @ origin @ motion
            pending.remove(joint)
            progress = True
        if not progress:
            raise ValueError(f"joints not connected to {root}: {[j.name for j in pending]}")
    return poses
