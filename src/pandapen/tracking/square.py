"""Resolved-rate tracking of a pen path with the square 6x6 pen-tip Jacobian (one joint locked)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from pandapen._validation import FloatArray, positive_float
from pandapen.errors import InvalidParameterError
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.checks import check_path_start, check_reach, check_tracking
from pandapen.tracking.trace import Trace

__all__ = [
    "CORRECTED_ERROR",
    "CORRECTION_ITERATIONS",
    "CORRECTION_TOLERANCE",
    "DEFAULT_MAX_CONDITION_NUMBER",
    "DEFAULT_MAX_POSITION_ERROR_M",
    "track_square",
]

DEFAULT_MAX_CONDITION_NUMBER = 1.0e3
"""Largest condition number of the pen-tip Jacobian accepted along a path."""

DEFAULT_MAX_POSITION_ERROR_M = 1.0e-3
"""Largest pen-tip position error accepted along an open-loop path [m]."""

CORRECTION_TOLERANCE = 1e-10
"""Newton corrections stop once the pose error's norm (position and rotation together,
so each of them) is below this [m, rad]."""

CORRECTED_ERROR = 1e-9
"""Largest pose error a closed-loop sample may keep after its corrections [m, rad]."""

CORRECTION_ITERATIONS = 4
"""Newton corrections at most per sample."""


def track_square(
    model: PenModel,
    path: PenPath,
    *,
    q_start: Sequence[float] | FloatArray | None = None,
    closed_loop: bool = True,
    correct: bool = True,
    max_position_error_m: float = DEFAULT_MAX_POSITION_ERROR_M,
    max_condition_number: float = DEFAULT_MAX_CONDITION_NUMBER,
) -> Trace:
    """Follow a pen path by resolved-rate control, q_{k+1} = q_k + J^-1 dx_k.

    J is the pen tip's 6x6 frame Jacobian in world axes at the tip
    (``LOCAL_WORLD_ALIGNED``), dx_k the pen-tip motion asked of step k: position and
    orientation (the path's, held).

    Open loop (the seed), dx_k = v_des(t_k) dt. Closed loop (default), each step aims at
    the next desired pose, dx_k = x_des(t_{k+1}) - x_des(t_k) + e_k + c_k, where e_k is
    the pose error (position difference and ``log3`` of the rotation error) and
    c_k = sum_{j<=k} e_j cancels the one-step linearisation residual (proportional and
    integral feedback, gains 1/dt and 1/dt^2). Then each sample is corrected onto the
    path by Newton steps q += J^-1 e (CLIK) until its error is below 1e-10 m and rad;
    the trace stops with an error at a sample where they do not converge to 1e-9.

    Args:
        model: The Panda-with-pen model; exactly one joint locked (square Jacobian).
        path: The pen path; its first pose must be the pen's pose at ``q_start``.
        q_start: Full start configuration [rad]; defaults to the seed's start pose.
        closed_loop: Use pose feedback and correction (True) or pure integration (False).
        correct: With ``closed_loop``, correct each sample onto the path (False: the
            feedback alone, a quick coarse trace within ``max_position_error_m``).
        max_position_error_m: Largest position error accepted at any sample without the
            correction [m] (with it, 1e-9 m).
        max_condition_number: Largest Jacobian condition number accepted at any sample.

    Returns:
        The trace, every sample checked against the bounds.

    Raises:
        InvalidParameterError: If a parameter is out of range, or the path does not
            start at the pen's pose at ``q_start``.
        SingularityError: If the Jacobian becomes near-singular along the path.
        TrackingError: If the pen leaves the path.
    """
    import eigenpy
    import pinocchio as pin

    tolerance = positive_float("max_position_error_m", max_position_error_m)
    max_condition = positive_float("max_condition_number", max_condition_number)
    reduced = model.reduced
    if reduced.nv != 6:
        raise InvalidParameterError(
            "locked_joints", dict(model.locked_joints), "exactly one locked joint (6x6 Jacobian)"
        )
    q_full = model.check_configuration(model.seed_start() if q_start is None else q_start)
    check_path_start(model, path, q_full)
    check_reach(model, path)
    q = model.free(q_full).copy()

    data = reduced.createData()
    frame = model.pen_frame_id
    world_aligned = pin.LOCAL_WORLD_ALIGNED
    pin.framesForwardKinematics(reduced, data, q)
    rotation_des = np.asarray(path.rotation_in_world, dtype=np.float64)

    n, dt = path.samples - 1, path.dt_s
    x_des, v_des = path.position_in_world, path.velocity_in_world
    step_des = np.zeros((n + 1, 6))
    step_des[:-1, :3] = np.diff(x_des, axis=0) if closed_loop else v_des[:-1] * dt
    step_des[-1, :3] = v_des[-1] * dt  # the rate at the end, as a step (not taken)
    q_out = np.empty((n + 1, 6))
    dq_out = np.empty((n + 1, 6))
    error = np.empty((n + 1, 6))
    jacobian = np.empty((n + 1, 6, 6))
    # Eigen's partial-pivoting LU (eigenpy, Pinocchio's own binding) solves a 6x6 system
    # in about a third of numpy.linalg.solve's time, most of which is Python overhead.
    lu = eigenpy.PartialPivLU(6)

    compensation = np.zeros(6)
    if closed_loop and n > 0:
        # Warm start: the residual of a trial first step, so sample 1 is near the path too.
        lu.compute(pin.computeFrameJacobian(reduced, data, q, frame, world_aligned))
        pin.framesForwardKinematics(reduced, data, q + lu.solve(step_des[0]))
        reached = data.oMf[frame]
        compensation[:3] = x_des[1] - reached.translation
        compensation[3:] = pin.log3(rotation_des @ reached.rotation.T)

    log3, jacobian_of = pin.log3, pin.computeFrameJacobian
    # computeFrameJacobian updates the frame's placement: this reference follows it.
    placement = data.oMf[frame]
    factor, solve, rotation_error = lu.compute, lu.solve, rotation_des.dot
    corrected = closed_loop and correct
    converged = CORRECTION_TOLERANCE**2  # on |e|^2: one dot product, no reduction
    with np.errstate(all="ignore"):
        for k in range(n + 1):
            # Measure sample k: the Jacobian, the pen-tip pose and its error.
            jac = jacobian_of(reduced, data, q, frame, world_aligned)
            e = error[k]
            e[:3] = x_des[k] - placement.translation
            e[3:] = log3(rotation_error(placement.rotation.T))
            if closed_loop:
                compensation += e  # what the predictor step missed: the integral's input
                if corrected and e.dot(e) > converged:
                    q, jac = _correct(model, data, lu, q, jac, e, x_des[k], rotation_des)
                rhs = step_des[k] + e + compensation
            else:
                rhs = step_des[k]
            factor(jac)
            jacobian[k] = jac
            q_out[k] = q
            dq = solve(rhs)
            if not corrected:  # (corrected: the steps taken, from the samples below)
                dq_out[k] = dq
            q = q + dq
        dq_out[-1] = solve(step_des[-1])  # the rate at t = T as a step, not taken
    # The pen tip reached, back from e = x_des - tip: exact (Sterbenz) while they are close.
    tip = x_des - error[:, :3]

    position_error = np.linalg.norm(error[:, :3], axis=1)
    orientation_error = np.linalg.norm(error[:, 3:], axis=1)
    if corrected:
        # Both within 1e-9 (m and rad), checked as one: the larger at each sample.
        off = np.maximum(position_error, orientation_error)
        check_tracking(path, True, jacobian, off, min(tolerance, CORRECTED_ERROR), max_condition)
        dq_out[:-1] = np.diff(q_out, axis=0)  # the steps taken, corrections included
    else:
        check_tracking(path, closed_loop, jacobian, position_error, tolerance, max_condition)

    q_rad = np.repeat(q_full[None, :], n + 1, axis=0)
    q_rad[:, list(model.free_indices)] = q_out
    qd_rad_s = np.zeros_like(q_rad)
    qd_rad_s[:, list(model.free_indices)] = dq_out / dt
    return Trace(
        path=path,
        closed_loop=closed_loop,
        joint_names=JOINT_NAMES,
        free_indices=model.free_indices,
        q_rad=q_rad,
        qd_rad_s=qd_rad_s,
        pen_tip_in_world=tip,
        position_error_m=position_error,
        orientation_error_rad=orientation_error,
        jacobian=jacobian,
    )


def _correct(
    model: PenModel,
    data: Any,
    lu: Any,
    q: FloatArray,
    jac: FloatArray,
    e: FloatArray,
    position_des: FloatArray,
    rotation_des: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Newton steps q += J^-1 e onto the desired pose, ``e`` updated in place.

    ``lu`` is the tracker's LU (refactored here), ``data`` its Pinocchio data.

    Returns:
        The corrected configuration [rad] and its Jacobian (``data`` holds its pose).
    """
    import pinocchio as pin

    reduced, frame = model.reduced, model.pen_frame_id
    converged = CORRECTION_TOLERANCE**2
    for _ in range(CORRECTION_ITERATIONS):
        lu.compute(jac)
        q = q + lu.solve(e)
        jac = pin.computeFrameJacobian(reduced, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        placement = data.oMf[frame]
        e[:3] = position_des - placement.translation
        e[3:] = pin.log3(rotation_des.dot(placement.rotation.T))
        if not e.dot(e) > converged:
            break
    return q, jac
