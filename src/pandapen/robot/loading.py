"""Loading the Panda (or the FR3) with its pen: the URDF into Pinocchio, joints locked.

``load_model`` builds a ``PenModel``: the real arm's URDF (or the seed's D-H table), the
pen's tip frame and inertia at the flange, an FR3's published limits and inertias, and
the locked joints' reduced model.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from pandapen._validation import nonnegative_float, positive_float
from pandapen.errors import InvalidParameterError
from pandapen.robot.model import (
    DEFAULT_PEN_LENGTH_M,
    FLANGE_FRAME,
    GEOMETRIES,
    JOINT_NAMES,
    MAX_PEN_LENGTH_M,
    MAX_PEN_MASS_KG,
    PEN_FRAME,
    SEED_START,
    URDF_JOINT_NAMES,
    PenModel,
)

__all__ = ["load_model"]


def load_model(
    pen_length_m: float = DEFAULT_PEN_LENGTH_M,
    pen_mass_kg: float = 0.0,
    locked_joints: Mapping[str, float] | None = None,
    geometry: str = "urdf",
    dh_offset_m: float | None = None,
    robot: str = "panda",
) -> PenModel:
    """Load the Panda (or the FR3) with its pen into Pinocchio.

    Args:
        pen_length_m: Pen length from the flange (``panda_link8``) to the tip [m]; the
            seed's d7 is 0.107 m + ``pen_length_m``.
        pen_mass_kg: Pen mass [kg], modelled as a uniform rod on the flange's z axis.
        locked_joints: Joints to lock and their values [rad], by name ``q1`` ... ``q7``.
            Defaults to ``{"q3": 0.0}``, the seed's choice, which leaves a square 6x6
            pen-tip Jacobian.
        geometry: ``"urdf"`` (default): the real arm's URDF from example-robot-data.
            ``"seed-dh"``: the seed's D-H table, massless, in the seed's joint convention.
        dh_offset_m: For ``"seed-dh"`` only, the table's a3 [m]: the seed's rounded
            0.088 m by default; the Panda's 0.0825 m reproduces the URDF's geometry.
        robot: ``"panda"`` (default) or ``"fr3"``: the Franka Research 3 has the Panda's
            kinematic chain with its own link inertias (from the FR3 URDF franky-sim ships,
            the ``robot`` extra) and published limits (``published_limits("fr3")``).

    Returns:
        The loaded model.

    Raises:
        InvalidParameterError: If a parameter is out of range or a joint name is unknown.
    """
    import pinocchio as pin

    from pandapen.robot.seed_dh import (
        SEED_DH_JOINT_NAMES,
        SEED_DH_OFFSET_M,
        SEED_DH_START,
        build_seed_dh_model,
    )
    from pandapen_urdf import urdf_path

    if geometry not in GEOMETRIES:
        raise InvalidParameterError("geometry", geometry, " or ".join(GEOMETRIES))
    length = positive_float("pen_length_m", pen_length_m)
    if length > MAX_PEN_LENGTH_M:
        raise InvalidParameterError("pen_length_m", length, f"0 < L <= {MAX_PEN_LENGTH_M} [m]")
    mass = nonnegative_float("pen_mass_kg", pen_mass_kg)
    if mass > MAX_PEN_MASS_KG:
        raise InvalidParameterError(
            "pen_mass_kg", mass, f"0 to {MAX_PEN_MASS_KG} kg (the Panda's payload)"
        )
    if locked_joints is not None and not isinstance(locked_joints, Mapping):
        raise InvalidParameterError(
            "locked_joints", type(locked_joints).__name__, "a mapping like {'q3': 0.0} [rad]"
        )
    locks = dict({"q3": 0.0} if locked_joints is None else locked_joints)

    if geometry == "urdf" and dh_offset_m is not None:
        raise InvalidParameterError("dh_offset_m", dh_offset_m, "None for the urdf geometry")
    offset = positive_float("dh_offset_m", SEED_DH_OFFSET_M if dh_offset_m is None else dh_offset_m)

    full = pin.buildModelFromUrdf(str(urdf_path()))
    if robot != "panda":
        from pandapen.robot.fr3 import set_fr3_inertias
        from pandapen.robot.limits import published_limits

        limits = published_limits(robot)
        if geometry != "urdf":
            raise InvalidParameterError("robot", robot, "panda for the seed's D-H table")
        full.lowerPositionLimit[:] = limits.q_min_rad
        full.upperPositionLimit[:] = limits.q_max_rad
        full.velocityLimit[:] = limits.qd_max_rad_s
        full.effortLimit[:] = limits.tau_max_Nm
        set_fr3_inertias(full)
    if geometry == "urdf":
        _set_pen(pin, full, length, mass)
        start, joint_names = SEED_START, URDF_JOINT_NAMES
    else:
        if mass > 0.0:
            raise InvalidParameterError("pen_mass_kg", mass, "0 for seed-dh (it has no masses)")
        full = build_seed_dh_model(pin, full, length, offset)
        start, joint_names = SEED_DH_START, SEED_DH_JOINT_NAMES

    lock_ids: list[int] = []
    reference = np.array(start, dtype=np.float64)
    for name, value in sorted(locks.items()):
        if name not in JOINT_NAMES:
            raise InvalidParameterError("locked joint", name, f"one of {', '.join(JOINT_NAMES)}")
        index = JOINT_NAMES.index(name)
        lower, upper = full.lowerPositionLimit[index], full.upperPositionLimit[index]
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise InvalidParameterError(f"{name} lock value", value, "a number [rad]") from None
        if not (math.isfinite(number) and lower <= number <= upper):
            raise InvalidParameterError(f"{name} lock value", value, f"[{lower}, {upper}] rad")
        reference[index] = number
        lock_ids.append(full.getJointId(joint_names[index]))
    reduced = pin.buildReducedModel(full, lock_ids, reference) if lock_ids else full.copy()

    free = tuple(i for i, name in enumerate(JOINT_NAMES) if name not in locks)
    return PenModel(
        geometry=geometry,
        start=tuple(float(v) for v in start),
        has_inertia=geometry == "urdf",
        full=full,
        reduced=reduced,
        pen_length_m=length,
        pen_mass_kg=mass,
        locked_joints=tuple((name, float(reference[JOINT_NAMES.index(name)])) for name in locks),
        free_joint_names=tuple(JOINT_NAMES[i] for i in free),
        free_indices=free,
        pen_frame_id=reduced.getFrameId(PEN_FRAME),
        full_pen_frame_id=full.getFrameId(PEN_FRAME),
        robot=robot,
    )


def _set_pen(pin: Any, model: Any, length_m: float, mass_kg: float) -> None:
    """Place the pen tip ``length_m`` beyond the flange and add the pen's inertia."""
    flange = model.frames[model.getFrameId(FLANGE_FRAME)]
    tip_in_joint = flange.placement * pin.SE3(np.eye(3), np.array([0.0, 0.0, length_m]))
    for name in ("pen_joint", PEN_FRAME):
        model.frames[model.getFrameId(name)].placement = tip_in_joint
    if mass_kg > 0.0:
        # Uniform rod along z from the flange to the tip: centre at half length.
        rod = np.diag([length_m**2 / 12.0, length_m**2 / 12.0, 0.0]) * mass_kg
        centre = flange.placement * pin.SE3(np.eye(3), np.array([0.0, 0.0, length_m / 2]))
        model.appendBodyToJoint(flange.parentJoint, pin.Inertia(mass_kg, np.zeros(3), rod), centre)
