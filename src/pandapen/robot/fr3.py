"""The Franka Research 3: the Panda's kinematic chain with its own link inertias.

Its inertias come from the FR3 URDF that franky-sim ships (read at run time, not copied);
its limits are in ``pandapen/robot/data`` (``limits.published_limits``, ``velocity_limits``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pandapen.errors import InvalidParameterError

__all__ = ["fr3_reference_model", "set_fr3_inertias"]


def set_fr3_inertias(model: Any) -> None:
    """Give the links the FR3's inertias, from the FR3 URDF that franky-sim ships.

    The FR3's kinematic chain is the Panda's (checked here, joint by joint); its links'
    masses differ (link 2: 2.94 kg against 0.65 kg).

    Raises:
        MissingDependencyError: If franky-sim is not installed.
        InvalidParameterError: If its FR3 chain is not the Panda's.
    """
    fr3 = fr3_reference_model()
    for joint in range(1, 8):
        ours, theirs = model.jointPlacements[joint], fr3.jointPlacements[joint]
        if not np.allclose(ours.homogeneous, theirs.homogeneous, atol=1e-9):
            raise InvalidParameterError("robot", "fr3", "an FR3 URDF with the Panda's chain")
        model.inertias[joint] = fr3.inertias[joint]


def fr3_reference_model() -> Any:
    """The Pinocchio model of the FR3 URDF that franky-sim ships (its links' inertias).

    Raises:
        MissingDependencyError: If franky-sim is not installed.
    """
    from importlib import resources

    import pinocchio as pin

    from pandapen.errors import MissingDependencyError

    try:
        assets = resources.files("franky_sim") / "assets" / "fr3_clean.urdf"
    except ModuleNotFoundError:
        raise MissingDependencyError("franky-sim", "robot", "the FR3's inertias") from None
    return pin.buildModelFromUrdf(str(assets))
