"""Quasi-static joint torques: tau = g(q) - J(q)^T F while the board pushes on the pen."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray, finite_vector
from pandapen.checks.dynamics import dynamic_torques
from pandapen.errors import InvalidParameterError
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.trace import Trace

__all__ = ["TorqueProfile", "Wrench", "quasi_static_torques", "torque_profile"]


@dataclass(frozen=True, init=False)
class Wrench:
    """The wrench the board applies to the pen, at the pen tip, in world axes.

    The seed's F = [-5, 0, 0, 0, 0, 0]: the pen presses the board (+x) and the board
    pushes back on the pen with -5 N along x.

    Attributes:
        force_in_world_N: Force on the pen [N], shape (3,).
        moment_in_world_Nm: Moment on the pen about its tip [Nm], shape (3,).
    """

    force_in_world_N: FloatArray
    moment_in_world_Nm: FloatArray

    def __init__(
        self,
        force_in_world_N: Sequence[float] | FloatArray = (-5.0, 0.0, 0.0),
        moment_in_world_Nm: Sequence[float] | FloatArray = (0.0, 0.0, 0.0),
    ) -> None:
        """Validate and store the wrench.

        Raises:
            InvalidParameterError: If either part is not three finite numbers.
        """
        object.__setattr__(self, "force_in_world_N", finite_vector("force", force_in_world_N, 3))
        object.__setattr__(
            self, "moment_in_world_Nm", finite_vector("moment", moment_in_world_Nm, 3)
        )

    @property
    def vector(self) -> FloatArray:
        """The wrench as [fx, fy, fz, mx, my, mz], Pinocchio's (linear, angular) order."""
        return np.concatenate([self.force_in_world_N, self.moment_in_world_Nm])


@dataclass(frozen=True)
class TorqueProfile:
    """Quasi-static joint torques along a trajectory, one row per sample.

    ``tau_Nm = gravity_Nm + contact_Nm`` where ``contact_Nm = -J^T F``, F the board's
    wrench while the pen is down and zero while it is up. Columns are the
    seven joints ``q1 ... q7``; a locked joint's column is the torque its brake or motor
    must hold. ``dynamic_Nm`` is what the quasi-static assumption leaves out, so the full
    inverse dynamics is ``tau_Nm + dynamic_Nm``.

    Attributes:
        t_s: Sample times [s].
        q_rad: Full arm configuration at each sample [rad].
        wrench: The wrench the board applies to the pen while it is down.
        wrench_in_world: The wrench at each sample, (N + 1, 6) [N, Nm]: ``wrench``
            times the path's ``contact`` (1 while drawing, 0 where the pen is up).
        joint_names: ``q1`` ... ``q7``.
        tau_Nm: Joint torques the motors apply [Nm].
        gravity_Nm: Gravity part g(q) [Nm].
        contact_Nm: Contact part -J(q)^T F [Nm].
        dynamic_Nm: Inertial torques M(q) q'' + C(q, q') q' along the path [Nm].
    """

    t_s: FloatArray
    q_rad: FloatArray
    wrench: Wrench
    wrench_in_world: FloatArray
    joint_names: tuple[str, ...]
    tau_Nm: FloatArray
    gravity_Nm: FloatArray
    contact_Nm: FloatArray
    dynamic_Nm: FloatArray

    @property
    def full_dynamics_Nm(self) -> FloatArray:
        """Torques of the full inverse dynamics, tau + M q'' + C q' [Nm]."""
        return self.tau_Nm + self.dynamic_Nm

    @property
    def max_dynamic_torque_Nm(self) -> float:
        """Largest |M q'' + C q'| over joints and samples [Nm]."""
        return float(np.abs(self.dynamic_Nm).max())


def quasi_static_torques(
    model: PenModel, q_rad: Sequence[float] | FloatArray, wrench: Wrench | None = None
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Quasi-static torques at one configuration of the seven-joint arm.

    From M qdd + C qd + g = tau + J^T F with qd = qdd = 0: tau = g(q) - J^T F, with g
    from Pinocchio's ``computeGeneralizedGravity`` and J the pen-tip Jacobian in world
    axes at the tip (``LOCAL_WORLD_ALIGNED``), the frame F is given in.

    Args:
        model: The Panda-with-pen model.
        q_rad: Full configuration [rad], shape (7,).
        wrench: Wrench on the pen; defaults to the seed's F = [-5, 0, 0, 0, 0, 0].

    Returns:
        ``(tau, gravity, contact)`` [Nm], each of shape (7,).
    """
    q = finite_vector("q", q_rad, len(JOINT_NAMES))
    profile = _torques(model, q[None, :], (wrench or Wrench()).vector[None, :])
    return profile[0][0], profile[1][0], profile[2][0]


def torque_profile(model: PenModel, trace: Trace, wrench: Wrench | None = None) -> TorqueProfile:
    """Quasi-static torques at every sample of a trace, and the inertial part they omit.

    The board's wrench acts in proportion to the path's ``contact``: fully while the pen
    draws (everywhere on the circle), ramping while it rests on the board at a stroke's
    start and end, zero where the pen is up.

    Args:
        model: The model the trace was made with.
        trace: The traced trajectory.
        wrench: Wrench on the pen while it is down; defaults to the seed's
            F = [-5, 0, 0, 0, 0, 0].

    Returns:
        The torque profile, one row per trace sample.

    Raises:
        InvalidParameterError: If the model has no masses (``seed-dh``), the wrench is
            not a ``Wrench``, or the trace is not one of ``model``.
    """
    wrench = wrench or Wrench()
    if not isinstance(wrench, Wrench):
        raise InvalidParameterError("wrench", type(wrench).__name__, "a pandapen.Wrench")
    model.check_trace(trace)
    rows = trace.path.contact[:, None] * wrench.vector[None, :]
    tau, gravity, contact = _torques(model, trace.q_rad, rows)
    return TorqueProfile(
        t_s=trace.t_s,
        q_rad=trace.q_rad,
        wrench=wrench,
        wrench_in_world=rows,
        joint_names=JOINT_NAMES,
        tau_Nm=tau,
        gravity_Nm=gravity,
        contact_Nm=contact,
        dynamic_Nm=dynamic_torques(model, trace),
    )


def _torques(
    model: PenModel, q_rad: FloatArray, wrench_rows: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Gravity and contact torques of the full model at each row of ``q_rad``.

    ``wrench_rows`` holds the wrench [fx, fy, fz, mx, my, mz] at each row.
    """
    import pinocchio as pin

    if not model.has_inertia:
        raise InvalidParameterError(
            "model", model.geometry, "urdf for torques (the seed's D-H table gives no masses)"
        )

    full, frame = model.full, model.full_pen_frame_id
    data = full.createData()
    gravity = np.empty_like(q_rad)
    contact = np.empty_like(q_rad)
    for k, (q, f) in enumerate(zip(q_rad, wrench_rows, strict=True)):
        gravity[k] = pin.computeGeneralizedGravity(full, data, q)
        contact[k] = -(
            pin.computeFrameJacobian(full, data, q, frame, pin.LOCAL_WORLD_ALIGNED).T @ f
        )
    return gravity + contact, gravity, contact
