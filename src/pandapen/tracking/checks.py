"""Checks that stop a trace rather than return a wrong one: reach, conditioning, error.

Shared by the square tracker (``square``) and the seven-joint one (``redundant``).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError, SingularityError, TrackingError
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import PenModel

__all__ = [
    "check_path_start",
    "check_reach",
    "check_tracking",
    "condition_bounds",
    "jacobian_singular_values",
]

ANCHOR_STRIDE = 16
"""Every how many samples ``check_tracking`` computes singular values exactly."""

CAUSE_CONDITION = 100.0
"""Below this condition number a pen off the path at a joint limit is the limit's doing."""

START_POSE_TOLERANCE = 1e-6
"""How far the path's first pose may be from the pen's pose at the start [m, rad]."""


def jacobian_singular_values(jacobian: FloatArray) -> FloatArray:
    """Singular values of a stack of m x n Jacobians (n >= m), largest first, (K, m).

    From the eigenvalues of J J^T (batched ``eigvalsh``, 40% cheaper than a batched SVD):
    the relative error of the smallest is about eps * cond^2, below 1e-9 for every
    condition number a trace accepts.
    """
    finite = np.isfinite(jacobian).all(axis=(1, 2))
    gram = np.matmul(jacobian, jacobian.transpose(0, 2, 1))
    gram[~finite] = 0.0
    eigenvalues = np.linalg.eigvalsh(gram)[:, ::-1]
    sigma = np.sqrt(np.clip(eigenvalues, 0.0, None))
    sigma[~finite] = np.nan  # a trace gone non-finite past a singularity
    return np.asarray(sigma, dtype=np.float64)


def condition_bounds(jacobian: FloatArray) -> FloatArray:
    """Upper bounds of the condition numbers of a stack of 6 x n Jacobians, (K,).

    Exact at the anchors, every ``ANCHOR_STRIDE``-th sample and the last; elsewhere
    from the nearest anchor a by Weyl's inequality, |sigma_i(J_k) - sigma_i(J_a)| <=
    ||J_k - J_a||_2 <= ||J_k - J_a||_F. NaN where a Jacobian is not finite; inf where
    the bound says nothing (the change reaches the smallest singular value).
    """
    count = len(jacobian)
    anchors = np.union1d(np.arange(0, count, ANCHOR_STRIDE), [count - 1])
    nearest = np.minimum(np.rint(np.arange(count) / ANCHOR_STRIDE) * ANCHOR_STRIDE, count - 1)
    nearest = nearest.astype(np.intp)
    sigma = np.empty((count, jacobian.shape[1]))
    sigma[anchors] = jacobian_singular_values(jacobian[anchors])
    sigma = sigma[nearest]
    change = jacobian - jacobian[nearest]
    with np.errstate(all="ignore"):
        distance = np.sqrt(np.einsum("kij,kij->k", change, change))
        low = sigma[:, -1] - distance
        bound = np.where(low > 0.0, (sigma[:, 0] + distance) / low, np.inf)
    bound[~np.isfinite(distance) | ~np.isfinite(sigma[:, 0])] = np.nan
    return np.asarray(bound, dtype=np.float64)


def check_path_start(
    model: PenModel, path: PenPath, q_start: FloatArray, *, axis_only: bool = False
) -> None:
    """Raise unless the path starts where the pen is at ``q_start``.

    ``axis_only``: only the pen's axis must be the path's (its roll is free).

    Raises:
        InvalidParameterError: If the pen tip is more than 1e-6 m or rad from the path's
            first pose.
    """
    position, rotation = model.pen_tip_pose(q_start)
    distance = float(np.linalg.norm(position - path.position_in_world[0]))
    desired = np.asarray(path.rotation_in_world)
    cosine = (np.trace(desired.T @ rotation) - 1.0) / 2.0
    if axis_only:
        cosine = float(desired[:, 2] @ rotation[:, 2])
    angle = float(np.arccos(np.clip(cosine, -1.0, 1.0)))
    if not (distance <= START_POSE_TOLERANCE and angle <= START_POSE_TOLERANCE):
        raise InvalidParameterError(
            "q_start",
            f"{distance:.3g} m and {angle:.3g} rad from the path's start",
            "a configuration with the pen at the path's first pose",
        )


def check_reach(model: PenModel, path: PenPath) -> None:
    """Raise if a desired point lies beyond an upper bound of the arm's reach.

    The bound is the sum of the distances between consecutive joint origins from joint 2
    (the shoulder, on joint 1's axis) to the pen tip: no configuration reaches farther.
    """
    full = model.full
    shoulder = np.array(full.jointPlacements[1].translation) + np.array(
        full.jointPlacements[2].translation
    )
    reach = sum(float(np.linalg.norm(full.jointPlacements[j].translation)) for j in range(3, 8))
    reach += float(np.linalg.norm(full.frames[model.full_pen_frame_id].placement.translation))
    distance = np.linalg.norm(path.position_in_world - shoulder, axis=1)
    beyond = np.flatnonzero(distance > reach)
    if beyond.size:
        k = int(beyond[0])
        raise TrackingError(
            float(path.t_s[k]),
            k,
            float("nan"),
            f"the path passes {distance[k]:.3f} m from the shoulder, beyond the arm's "
            f"reach of {reach:.3f} m",
        )


def check_tracking(
    path: PenPath,
    closed_loop: bool,
    jacobian: FloatArray,
    position_error: FloatArray,
    tolerance: float,
    max_condition: float,
    *,
    joints_at_bounds: npt.NDArray[np.bool_] | None = None,
) -> None:
    """Raise at the first sample where the Jacobian is near-singular or the pen is off.

    ``joints_at_bounds`` (K, 7) says where a joint sits at a position limit: where the
    pen leaves the path there, that is the cause named (not a singularity).

    The condition number is bounded first by ``condition_bounds``, from exact singular
    values at every ``ANCHOR_STRIDE``-th sample: with d = ||J_k - J_a||_F from the
    nearest such anchor a, cond(J_k) <= (sigma_max(J_a) + d) / (sigma_min(J_a) - d).
    Only the samples that this bound does not clear get exact singular values.
    """
    bound = condition_bounds(jacobian)
    off_path = np.flatnonzero(~(position_error <= tolerance))
    first_off = int(off_path[0]) if off_path.size else len(position_error)
    unclear = np.flatnonzero(~(bound[:first_off] <= max_condition))
    if unclear.size:  # exact values where the bound does not clear the sample
        sigma = jacobian_singular_values(jacobian[unclear])
        with np.errstate(divide="ignore", invalid="ignore"):
            condition = sigma[:, 0] / sigma[:, -1]
        broken = np.flatnonzero(~(condition <= max_condition))
        if broken.size:
            k, i = int(unclear[broken[0]]), int(broken[0])
            raise SingularityError(
                float(path.t_s[k]),
                k,
                float(position_error[k]),
                float(sigma[i, -1]),
                float(condition[i]),
                max_condition,
            )
    if first_off == len(position_error):
        return
    k = first_off
    time_s, error = float(path.t_s[k]), float(position_error[k])
    sigma_k = jacobian_singular_values(jacobian[k : k + 1])[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        condition_k = float(sigma_k[0] / sigma_k[-1])
    at_bound = [] if joints_at_bounds is None else list(np.flatnonzero(joints_at_bounds[k]))
    if closed_loop and at_bound and condition_k < CAUSE_CONDITION:
        names = ", ".join(f"q{j + 1}" for j in at_bound)
        reason = (
            f"the pen is {error:.3g} (m or rad) off the path (more than {tolerance:.3g}) with "
            f"{names} at its position limit (condition number {condition_k:.3g}): the path "
            "cannot be followed within the joint limits from this start"
        )
    elif closed_loop:
        reason = (
            f"the pen is {error:.3g} (m or rad) off the path (more than {tolerance:.3g}) where "
            f"the Jacobian's condition number is {condition_k:.3g}: the path runs into a "
            "singular configuration (too large, or out of reach from this start)"
        )
    else:
        reason = (
            f"the open-loop pen drifted {error:.3g} m off the path (more than "
            f"{tolerance:.3g} m); use the closed-loop tracker or more steps"
        )
    raise TrackingError(time_s, k, error, reason)
