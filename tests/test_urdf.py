"""The shipped URDF is example-robot-data's Panda arm, unchanged, plus the pen frame."""

from __future__ import annotations

from importlib import metadata
from pathlib import Path

import numpy as np
import pytest

from pandapen_urdf import urdf_path
from urdf_reference import Parsed, parse

ARM_LINKS = [f"panda_link{i}" for i in range(9)]
ARM_JOINTS = [f"panda_joint{i}" for i in range(1, 9)]


def example_robot_data_urdf() -> Path:
    """example-robot-data's panda.urdf, found through the installed distribution's files."""
    files = metadata.files("example-robot-data") or []
    matches = [f for f in files if str(f).endswith("panda_description/urdf/panda.urdf")]
    assert matches, "example-robot-data's panda_description/urdf/panda.urdf is not installed"
    return Path(str(matches[0].locate()))


@pytest.fixture(scope="module")
def ours() -> Parsed:
    return parse(urdf_path())


@pytest.fixture(scope="module")
def theirs() -> Parsed:
    return parse(example_robot_data_urdf())


@pytest.mark.parametrize("name", ARM_JOINTS)
def test_arm_joints_match_example_robot_data(name: str, ours: Parsed, theirs: Parsed) -> None:
    a, b = ours[0][name], theirs[0][name]
    assert (a.kind, a.parent, a.child) == (b.kind, b.parent, b.child)
    np.testing.assert_array_equal(a.xyz, b.xyz)
    np.testing.assert_array_equal(a.rpy, b.rpy)
    np.testing.assert_array_equal(a.axis, b.axis)
    assert a.limit == b.limit


@pytest.mark.parametrize("name", ARM_LINKS)
def test_arm_inertials_match_example_robot_data(name: str, ours: Parsed, theirs: Parsed) -> None:
    a, b = ours[1][name], theirs[1][name]
    assert a.mass == b.mass
    np.testing.assert_array_equal(a.xyz, b.xyz)
    np.testing.assert_array_equal(a.rpy, b.rpy)
    assert a.inertia == b.inertia


def test_hand_and_fingers_are_removed(ours: Parsed) -> None:
    joints, inertials = ours
    assert set(joints) == {*ARM_JOINTS, "pen_joint"}
    assert set(inertials) == set(ARM_LINKS)


def test_pen_tip_is_a_tenth_of_a_metre_beyond_the_flange_along_z(ours: Parsed) -> None:
    pen = ours[0]["pen_joint"]
    assert (pen.kind, pen.parent, pen.child) == ("fixed", "panda_link8", "pen_tip")
    np.testing.assert_array_equal(pen.xyz, [0.0, 0.0, 0.1])
    np.testing.assert_array_equal(pen.rpy, [0.0, 0.0, 0.0])
    flange = ours[0]["panda_joint8"]
    assert flange.xyz[2] + pen.xyz[2] == pytest.approx(0.207, abs=1e-12)  # the seed's d7


def test_meshes_are_referenced_from_example_robot_data_not_copied() -> None:
    text = urdf_path().read_text()
    assert "package://example-robot-data/robots/panda_description/meshes/" in text
    assert not (urdf_path().parent / "meshes").exists()
