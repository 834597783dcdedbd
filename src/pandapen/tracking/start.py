"""Where the arm starts: the pen pose the task fixes, and the inverse kinematics to reach it.

The task fixes the pen's pose at the start (for the seed's circle, S with the pen along
+x); the arm configuration that reaches it does not. ``solve_start`` finds one with the
locked joints at their values; ``planning.start_search`` picks among them.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from pandapen._validation import FloatArray, finite_vector
from pandapen.errors import InvalidParameterError
from pandapen.robot.model import JOINT_NAMES, PenModel, load_model

__all__ = ["given_start", "pen_pose_target", "solve_start"]

_Q3 = JOINT_NAMES.index("q3")
START_TOLERANCE_M = 5e-3
"""A given start may miss S by this much; it is then refined onto S [m]."""
START_TOLERANCE_RAD = 0.05
"""... and the pen's orientation by this much [rad]."""
STALL_ITERATIONS = 25
STALL_RATIO = 0.5
"""The inverse kinematics gives up when 25 iterations do not halve the pose error."""


def pen_pose_target(model: PenModel) -> tuple[FloatArray, FloatArray]:
    """The pen pose the task fixes: the one the seed's start pose (q3 = 0) gives.

    Args:
        model: The model; its geometry and pen decide the pose, whatever its locks.

    Returns:
        ``(position [m], rotation)`` of the pen tip in the world.
    """
    import pinocchio as pin

    data = model.full.createData()
    pin.framesForwardKinematics(model.full, data, np.array(model.start, dtype=np.float64))
    placement = data.oMf[model.full_pen_frame_id]
    return placement.translation.copy(), placement.rotation.copy()


def given_start(
    q_rad: Sequence[float] | FloatArray,
    *,
    pen_length_m: float = 0.1,
    pen_mass_kg: float = 0.0,
    geometry: str = "urdf",
    robot: str = "panda",
) -> tuple[PenModel, FloatArray]:
    """Accept a user's start configuration if it puts the pen at the seed's pen pose.

    Joint 3 is locked at the value given. A configuration within 5 mm and 0.05 rad of
    the pose (rounded numbers, say) is refined onto it by inverse kinematics.

    Args:
        q_rad: Full start configuration [rad].
        pen_length_m: Pen length [m].
        pen_mass_kg: Pen mass [kg].
        geometry: ``"urdf"`` or ``"seed-dh"``.
        robot: ``"panda"`` or ``"fr3"``.

    Returns:
        The model with joint 3 locked at ``q_rad[2]``, and the refined configuration.

    Raises:
        InvalidParameterError: If ``q_rad`` is malformed, q3 is outside its range, or the
            pen is not at the pose (the message says how far off it is).
    """
    q = finite_vector("start", q_rad, len(JOINT_NAMES))
    model = load_model(pen_length_m, pen_mass_kg, {"q3": float(q[_Q3])}, geometry, robot=robot)
    position, rotation = pen_pose_target(model)
    reached, orientation = model.pen_tip_pose(q)
    distance = float(np.linalg.norm(reached - position))
    cosine = (np.trace(rotation.T @ orientation) - 1.0) / 2.0
    angle = float(np.arccos(np.clip(cosine, -1.0, 1.0)))
    refined = None
    if distance <= START_TOLERANCE_M and angle <= START_TOLERANCE_RAD:
        refined = solve_start(model, q, position, rotation)
    if refined is None:
        target = ", ".join(f"{v:.4f}" for v in position)
        raise InvalidParameterError(
            "--start",
            ",".join(f"{v:g}" for v in q),
            f"a configuration with the pen tip at S = ({target}) m pointing along +x; "
            f"this one puts it {distance:.3g} m and {angle:.3g} rad away",
        )
    return model, refined


def solve_start(
    model: PenModel,
    guess_rad: Sequence[float] | FloatArray,
    position_in_world: FloatArray,
    rotation_in_world: FloatArray,
    *,
    iterations: int = 200,
    tolerance: float = 1e-11,
) -> FloatArray | None:
    """Inverse kinematics of the pen pose with the model's locked joints at their values.

    Damped Newton steps on the frame error ``log6(oMf^-1 oMdes)`` with the local frame
    Jacobian, clamped to the position limits.

    Args:
        model: The model, joint 3 locked at the value wanted.
        guess_rad: Full initial configuration [rad].
        position_in_world: Pen-tip position to reach [m].
        rotation_in_world: Pen-tip orientation to reach.
        iterations: Newton iterations at most.
        tolerance: Pose error accepted (norm of the 6-vector log) [m, rad].

    Returns:
        The full configuration, or None if the iterations did not converge.
    """
    import pinocchio as pin

    position = finite_vector("position_in_world", position_in_world, 3)
    rotation = np.asarray(rotation_in_world, dtype=np.float64)
    if rotation.shape != (3, 3) or not np.isfinite(rotation).all():
        raise InvalidParameterError(
            "rotation_in_world", np.shape(rotation), "a finite 3x3 rotation"
        )
    if not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-9) or np.linalg.det(rotation) < 0:
        raise InvalidParameterError(
            "rotation_in_world", "not a rotation", "an orthonormal 3x3 rotation"
        )
    reduced, frame = model.reduced, model.pen_frame_id
    data = reduced.createData()
    target = pin.SE3(rotation, position)
    lower, upper = reduced.lowerPositionLimit, reduced.upperPositionLimit
    q = np.clip(model.free(model.check_configuration(guess_rad, "guess")), lower, upper)
    best = np.inf
    for iteration in range(iterations):
        pin.framesForwardKinematics(reduced, data, q)
        offset = data.oMf[frame].actInv(target)
        error = pin.log6(offset).vector
        norm = float(np.linalg.norm(error))
        if iteration % STALL_ITERATIONS == 0:  # stalled (pinned at a limit): give up early
            if norm > STALL_RATIO * best:
                return None
            best = norm
        if norm < tolerance:
            full = model.seed_start()
            for name, value in model.locked_joints:
                full[JOINT_NAMES.index(name)] = value
            full[list(model.free_indices)] = q
            return full
        jacobian = pin.computeFrameJacobian(reduced, data, q, frame, pin.LOCAL)
        jacobian = pin.Jlog6(offset.inverse()) @ jacobian
        step = np.linalg.solve(jacobian.T @ jacobian + 1e-10 * np.eye(len(q)), jacobian.T @ error)
        q = np.clip(q + step, lower, upper)
    return None
