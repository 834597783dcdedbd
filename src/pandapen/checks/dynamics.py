"""What the quasi-static assumption leaves out: the inertial torques M(q) q'' + C(q, q') q'.

The seed assumes q' ~ 0 and q'' ~ 0. Along a traced circle both are known: they are the
trajectory's own rates, here second-order central differences of the samples (one-sided
at the ends, so the start and stop of the seed's constant-speed law, a velocity jump,
are not part of them: ``checks.motion.joint_motion`` reports those). Pinocchio's ``rnea`` at
(q, q', q'') minus g(q) gives the inertial term on the full seven-joint model.
"""

from __future__ import annotations

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError
from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace

__all__ = ["dynamic_torques", "trajectory_rates"]


def trajectory_rates(model: PenModel, trace: Trace) -> tuple[FloatArray, FloatArray]:
    """Joint velocity and acceleration along the path, by central differences.

    Args:
        model: The model the trace was made with.
        trace: The trace.

    Returns:
        ``(qd, qdd)``: (N + 1, 7) arrays [rad/s], [rad/s^2].

    Raises:
        InvalidParameterError: If the trace is not one of ``model`` (its joints).
    """
    model.check_trace(trace)
    dt = trace.path.dt_s
    if trace.q_rad.shape[0] < 3:
        zero = np.zeros_like(trace.q_rad)
        return zero, zero
    velocity = np.gradient(trace.q_rad, dt, axis=0, edge_order=2)
    acceleration = np.gradient(velocity, dt, axis=0, edge_order=2)
    return velocity, acceleration


def dynamic_torques(model: PenModel, trace: Trace) -> FloatArray:
    """The inertial torques M(q) q'' + C(q, q') q' at every sample of a trace.

    Args:
        model: The model the trace was made with (it needs masses).
        trace: The traced circle.

    Returns:
        (N + 1, 7) [Nm]: what tau = g - J^T F leaves out; the full inverse dynamics is
        the quasi-static torque plus this.

    Raises:
        InvalidParameterError: If the model has no masses (``seed-dh``), or the trace
            is not one of it.
    """
    import pinocchio as pin

    if not model.has_inertia:
        raise InvalidParameterError(
            "model", model.geometry, "urdf for torques (the seed's D-H table gives no masses)"
        )
    full = model.full
    data = full.createData()
    velocity, acceleration = trajectory_rates(model, trace)
    inertial = np.empty_like(trace.q_rad)
    for k, (q, qd, qdd) in enumerate(zip(trace.q_rad, velocity, acceleration, strict=True)):
        inertial[k] = pin.rnea(full, data, q, qd, qdd) - pin.computeGeneralizedGravity(
            full, data, q
        )
    return inertial
