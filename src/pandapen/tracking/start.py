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
from pandapen.robot.loading import load_model
from pandapen.robot.model import JOINT_NAMES, PenModel

__all__ = ["given_start", "pen_pose_target", "solve_start", "solve_starts"]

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
    (found,) = solve_starts(
        model, [guess_rad], position_in_world, [rotation_in_world],
        iterations=iterations, tolerance=tolerance,
    )  # fmt: skip
    return found


def solve_starts(
    model: PenModel,
    guesses_rad: Sequence[Sequence[float] | FloatArray],
    position_in_world: FloatArray,
    rotations_in_world: Sequence[FloatArray],
    *,
    iterations: int = 200,
    tolerance: float = 1e-11,
) -> list[FloatArray | None]:
    """``solve_start`` from many guesses at once, each towards its own orientation.

    Every iteration takes all the guesses still running a step each, their Newton
    systems solved as one stack; each guess gives what ``solve_start`` gives from it.

    Args:
        model: The model, joint 3 locked at the value wanted.
        guesses_rad: Full initial configurations [rad].
        position_in_world: Pen-tip position to reach, the same for all [m].
        rotations_in_world: Pen-tip orientation to reach, one per guess.
        iterations: Newton iterations at most.
        tolerance: Pose error accepted (norm of the 6-vector log) [m, rad].

    Returns:
        For each guess, the full configuration, or None where it did not converge.
    """
    import pinocchio as pin

    position = finite_vector("position_in_world", position_in_world, 3)
    if len(rotations_in_world) != len(guesses_rad):
        raise InvalidParameterError(
            "rotations_in_world", len(rotations_in_world), f"one per guess ({len(guesses_rad)})"
        )
    targets = [pin.SE3(_rotation(r), position) for r in rotations_in_world]
    reduced, frame = model.reduced, model.pen_frame_id
    data = reduced.createData()
    lower, upper = reduced.lowerPositionLimit, reduced.upperPositionLimit
    q = np.array(
        [
            np.clip(model.free(model.check_configuration(g, "guess")), lower, upper)
            for g in guesses_rad
        ]
    ).reshape(len(guesses_rad), reduced.nv)
    best = np.full(len(q), np.inf)
    found: list[FloatArray | None] = [None] * len(q)
    live = list(range(len(q)))
    damping = 1e-10 * np.eye(reduced.nv)
    for iteration in range(iterations):
        if not live:
            break
        offsets = []
        error = np.empty((len(live), 6))
        for i, g in enumerate(live):
            pin.framesForwardKinematics(reduced, data, q[g])
            offsets.append(data.oMf[frame].actInv(targets[g]))
            error[i] = pin.log6(offsets[-1]).vector
        norm = np.linalg.norm(error, axis=1)
        going = np.ones(len(live), dtype=bool)
        if iteration % STALL_ITERATIONS == 0:  # stalled (pinned at a limit): give up early
            going = ~(norm > STALL_RATIO * best[live])
            best[live] = norm
        reached = going & (norm < tolerance)
        for i in np.flatnonzero(reached).tolist():
            found[live[i]] = _full(model, q[live[i]])
        going &= ~reached
        if not going.any():
            break
        rows = np.flatnonzero(going).tolist()
        jacobian = np.array(
            [
                pin.Jlog6(offsets[i].inverse())
                @ pin.computeFrameJacobian(reduced, data, q[live[i]], frame, pin.LOCAL)
                for i in rows
            ]
        )
        transposed = np.swapaxes(jacobian, 1, 2)
        step = np.linalg.solve(transposed @ jacobian + damping, transposed @ error[rows, :, None])
        live = [live[i] for i in rows]
        q[live] = np.clip(q[live] + step[:, :, 0], lower, upper)
    return found


def _rotation(rotation_in_world: FloatArray) -> FloatArray:
    """A pen orientation to reach, checked to be a rotation."""
    rotation = np.asarray(rotation_in_world, dtype=np.float64)
    if rotation.shape != (3, 3) or not np.isfinite(rotation).all():
        raise InvalidParameterError(
            "rotation_in_world", np.shape(rotation), "a finite 3x3 rotation"
        )
    if not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-9) or np.linalg.det(rotation) < 0:
        raise InvalidParameterError(
            "rotation_in_world", "not a rotation", "an orthonormal 3x3 rotation"
        )
    return rotation


def _full(model: PenModel, q_free: FloatArray) -> FloatArray:
    """The full configuration of the free joints' values, the locked ones at theirs."""
    full = model.seed_start()
    for name, value in model.locked_joints:
        full[JOINT_NAMES.index(name)] = value
    full[list(model.free_indices)] = q_free
    return full
