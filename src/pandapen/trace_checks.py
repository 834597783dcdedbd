"""Checks that stop a trace rather than return a wrong one: reach, conditioning, error.

Shared by the square tracker (``tracking``) and the seven-joint one (``redundant``).
"""

from __future__ import annotations

import numpy as np

from pandapen._checks import FloatArray
from pandapen.errors import InvalidParameterError, SingularityError, TrackingError
from pandapen.model import PenModel
from pandapen.path import PenPath

__all__ = ["check_path_start", "check_reach", "check_tracking", "jacobian_singular_values"]

START_POSE_TOLERANCE = 1e-6
"""How far the path's first pose may be from the pen's pose at the start [m, rad]."""


def jacobian_singular_values(jacobian: FloatArray) -> FloatArray:
    """Singular values of a stack of 6 x n Jacobians (n >= 6), largest first, (K, 6).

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


def check_path_start(model: PenModel, path: PenPath, q_start: FloatArray) -> None:
    """Raise unless the path starts where the pen is at ``q_start``.

    Raises:
        InvalidParameterError: If the pen tip is more than 1e-6 m or rad from the path's
            first pose.
    """
    position, rotation = model.pen_tip_pose(q_start)
    distance = float(np.linalg.norm(position - path.position_in_world[0]))
    cosine = (np.trace(np.asarray(path.rotation_in_world).T @ rotation) - 1.0) / 2.0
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
) -> None:
    """Raise at the first sample where the Jacobian is near-singular or the pen is off.

    The condition number is bounded first by ||J||_F ||J^-1||_F (at least cond(J), at
    most 6 cond(J)), from one batched inverse; only the samples that this bound does not
    clear get an exact SVD.
    """
    with np.errstate(all="ignore"):
        if jacobian.shape[1] != jacobian.shape[2]:  # redundant: no inverse, exact values
            sigma = jacobian_singular_values(jacobian)
            bound = sigma[:, 0] / sigma[:, -1]
        else:
            try:
                inverse = np.linalg.inv(jacobian)
            except np.linalg.LinAlgError:  # an exactly singular sample: check each exactly
                inverse = np.full_like(jacobian, np.inf)
            bound = np.linalg.norm(jacobian, axis=(1, 2)) * np.linalg.norm(inverse, axis=(1, 2))
    off_path = np.flatnonzero(~(position_error <= tolerance))
    first_off = int(off_path[0]) if off_path.size else len(position_error)
    for k in map(int, np.flatnonzero(~(bound <= max_condition))):
        if k >= first_off:
            break
        sigma = jacobian_singular_values(jacobian[k : k + 1])[0]
        with np.errstate(divide="ignore", invalid="ignore"):
            condition = float(sigma[0] / sigma[-1])
        if not condition <= max_condition:
            error = float(position_error[k])
            raise SingularityError(
                float(path.t_s[k]), k, error, float(sigma[-1]), condition, max_condition
            )
    if first_off == len(position_error):
        return
    k = first_off
    time_s, error = float(path.t_s[k]), float(position_error[k])
    sigma = jacobian_singular_values(jacobian[k : k + 1])[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        condition = float(sigma[0] / sigma[-1])
    if closed_loop:
        reason = (
            f"the pen is {error:.3g} (m or rad) off the path (more than {tolerance:.3g}) where "
            f"the Jacobian's condition number is {condition:.3g}: the path runs into a "
            "singular configuration (too large, or out of reach from this start)"
        )
    else:
        reason = (
            f"the open-loop pen drifted {error:.3g} m off the path (more than "
            f"{tolerance:.3g} m); use the closed-loop tracker or more steps"
        )
    raise TrackingError(time_s, k, error, reason)
