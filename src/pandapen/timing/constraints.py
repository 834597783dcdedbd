"""TOPP-RA's constraints on a piece's grid, computed at once from the path's dynamics.

TOPP-RA asks each constraint for its coefficients at every gridpoint. Its own joint
torque constraint calls an inverse-dynamics function three times per gridpoint, and its
varying velocity constraint a function per gridpoint; here both are computed as arrays
beforehand, from one pass of the dynamics along the grid (``path_dynamics``), which also
gives the inertial torques of the time law found (``a sdd + b sd^2``) and the torque that
a bend's rate of change asks for (``bend_caps``).

Along a path q(s) driven at s' and s'', the torques are
``tau = M(q) q_s s'' + (M(q) q_ss + C(q, q_s) q_s) s'^2 + g(q) - J^T w = a s'' + b s'^2 + c``
(Pham and Pham 2018): with ``rnea(q, v, a) = M a + C(q, v) v + g``, a is
``rnea(q, 0, q_s) - g``, b is ``rnea(q, q_s, q_ss) - g`` and c is ``g - J^T w``.
"""

from __future__ import annotations

import functools
import sys
from dataclasses import dataclass
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import MissingDependencyError
from pandapen.robot.model import PenModel
from pandapen.robot.velocity_limits import velocity_bounds, velocity_envelope

__all__ = [
    "BEND_SHARE",
    "PathDynamics",
    "bend_caps",
    "path_dynamics",
    "toppra_package",
    "torque_constraint",
    "turning_constraint",
    "velocity_constraint",
]

BEND_SHARE = 0.5
"""Share of the (scaled) jerk and torque-rate limits a bend of the path may take at speed:
the rest is the time law's."""


@dataclass(frozen=True)
class PathDynamics:
    """The torques along a path q(s) as ``a s'' + b s'^2 + c`` at each gridpoint.

    Attributes:
        a: ``M(q) q_s``, (K, 7) [Nm per m/s^2].
        b: ``M(q) q_ss + C(q, q_s) q_s``, (K, 7) [Nm per (m/s)^2].
        c: ``g(q) - J^T w``, the static torques with the board's wrench, (K, 7) [Nm].
        gravity: ``g(q)``, (K, 7) [Nm].
    """

    a: FloatArray
    b: FloatArray
    c: FloatArray
    gravity: FloatArray


def path_dynamics(
    model: PenModel, q: FloatArray, q_s: FloatArray, q_ss: FloatArray, wrench: FloatArray
) -> PathDynamics:
    """The path's torque coefficients at each gridpoint (two RNEA passes and gravity).

    Args:
        model: The model (its full seven joints).
        q: Joint positions at the gridpoints, (K, 7) [rad].
        q_s: Their derivatives along s, (K, 7) [rad/m].
        q_ss: Their second derivatives along s, (K, 7) [rad/m^2].
        wrench: The board's wrench on the pen, (6,) [N, Nm]; zeros off the board.
    """
    import pinocchio as pin

    full, data, frame = model.full, model.full.createData(), model.full_pen_frame_id
    count = len(q)
    gravity, a, b = np.empty((count, 7)), np.empty((count, 7)), np.empty((count, 7))
    zero = np.zeros(7)
    for k in range(count):
        gravity[k] = pin.computeGeneralizedGravity(full, data, q[k])
        a[k] = pin.rnea(full, data, q[k], zero, q_s[k])
        b[k] = pin.rnea(full, data, q[k], q_s[k], q_ss[k])
    a -= gravity
    b -= gravity
    c = gravity.copy()
    if np.any(wrench):
        world = pin.LOCAL_WORLD_ALIGNED
        for k in range(count):
            c[k] -= pin.computeFrameJacobian(full, data, q[k], frame, world).T @ wrench
    return PathDynamics(a, b, c, gravity)


def bend_caps(
    model: PenModel,
    q: FloatArray,
    s_grid: FloatArray,
    q_ss: FloatArray,
    dynamics: PathDynamics,
    jerk: FloatArray,
    speed_cap_m_s: float | FloatArray,
    torque_rate: FloatArray,
) -> FloatArray:
    """The pen's speed cap at each grid point, where the path's bend changes fast [m/s].

    At a speed v along the path the joints' acceleration q_ss v^2 changes at the rate
    q_sss v^3 (a tight corner's rounding passed at speed): a jerk, and through the mass
    matrix M a torque rate M q_sss v^3. Each is held within ``BEND_SHARE`` of the jerk and
    the torque rate given, v <= cbrt(share jerk / |q_sss|) and cbrt(share rate / |M |q_sss||),
    with q_sss the third derivative of the path's spline along s on the intervals either
    side of the point, the torques' rate of each side's signed q_sss (M x is
    ``rnea(q, 0, x) - g``).
    """
    import pinocchio as pin

    # q_sss on each interval (the cubic spline's is constant there), signed: the torques'
    # rate is M q_sss, whose joints' parts add or cancel by their signs.
    signed = np.diff(q_ss, axis=0) / np.maximum(np.diff(s_grid), 1e-12)[:, None]  # (K-1, 7)
    before, after = np.vstack([signed[:1], signed]), np.vstack([signed, signed[-1:]])
    third = np.maximum(np.abs(before), np.abs(after))  # (K, 7)
    full, data = model.full, model.full.createData()
    zero = np.zeros(7)

    def rate_of(side: FloatArray) -> FloatArray:
        torque = [pin.rnea(full, data, q[k], zero, side[k]) for k in range(len(q))]
        return np.asarray(np.abs(np.array(torque) - dynamics.gravity), dtype=np.float64)

    torque = np.maximum(rate_of(before), rate_of(after))
    tiny = 1e-300
    caps = np.minimum(
        np.cbrt(BEND_SHARE * jerk / np.maximum(third, tiny)).min(axis=1),
        np.cbrt(BEND_SHARE * torque_rate / np.maximum(torque, tiny)).min(axis=1),
    )
    return np.asarray(np.minimum(caps, speed_cap_m_s), dtype=np.float64)


TURN_SHARE = 0.5
"""Share of the jerk and torque-rate limits the pen's speeding up or slowing down in a
bend may take (``turning_constraint``)."""


def turning_constraint(
    model: PenModel,
    q: FloatArray,
    q_ss: FloatArray,
    dynamics: PathDynamics,
    caps: FloatArray,
    jerk: FloatArray,
    torque_rate: FloatArray,
) -> Any:
    """TOPP-RA's bound on the path acceleration where the path bends.

    Along q(s) the joints' jerk is ``q_sss v^3 + 3 q_ss v a + q_s j`` (v, a and j the
    path's speed, acceleration and jerk): in a bend, the pen speeding up or slowing down
    changes the joints' acceleration ``q_ss v^2`` at the rate ``3 q_ss v a``, and through
    the mass matrix the torques at ``3 M q_ss v a``. With v at most its cap there,
    ``|a| <= share jerk / (3 |q_ss| cap)`` and ``share rate / (3 |M q_ss| cap)`` keep
    each within ``TURN_SHARE`` of its limit (``bend_caps`` holds the first term, the
    smoothing the last).
    """
    import pinocchio as pin

    full, data = model.full, model.full.createData()
    zero = np.zeros(7)
    inertial = np.abs(
        np.array([pin.rnea(full, data, q[k], zero, q_ss[k]) for k in range(len(q))])
        - dynamics.gravity
    )
    speed = np.maximum(np.asarray(caps, dtype=np.float64), 1e-12)[:, None]
    tiny = 1e-300
    most = np.minimum(
        (TURN_SHARE * jerk / (3.0 * np.maximum(np.abs(q_ss), tiny) * speed)).min(axis=1),
        (TURN_SHARE * torque_rate / (3.0 * np.maximum(inertial, tiny) * speed)).min(axis=1),
    )
    most = np.minimum(most, 1e9)
    ubound = np.column_stack([-most, most])
    return _given()(len(q), (None, None, None, None, None, ubound, None))


def velocity_constraint(
    model: PenModel, q: FloatArray, q_s: FloatArray, velocity: FloatArray, caps: FloatArray
) -> Any:
    """TOPP-RA's joint velocity constraint on the grid: bounds on x = s'^2.

    Each joint keeps within the scaled limits (an FR3's at its position, where its
    limits depend on it): q_s s' within [lower, upper] for s' >= 0, so s' is at most
    upper / q_s where q_s > 0 and lower / q_s where q_s < 0; and s' at most ``caps``.

    Args:
        model: The model (its robot's velocity envelope).
        q: Joint positions at the gridpoints, (K, 7) [rad].
        q_s: Their derivatives along s, (K, 7) [rad/m].
        velocity: The scaled joint velocity limits, (7,) [rad/s].
        caps: The pen's speed cap at each gridpoint, (K,) [m/s].
    """
    if velocity_envelope(model.robot) is None:
        lower, upper = np.tile(-velocity, (len(q), 1)), np.tile(velocity, (len(q), 1))
    else:
        lower, upper = velocity_bounds(model, q, velocity)
    with np.errstate(divide="ignore", invalid="ignore"):
        top = np.where(q_s > 0.0, upper / q_s, np.where(q_s < 0.0, lower / q_s, np.inf))
    fastest = np.minimum(top.min(axis=1), np.asarray(caps, dtype=np.float64))
    xbound = np.column_stack([np.zeros(len(q)), fastest**2])
    return _given()(len(q), (None, None, None, None, None, None, xbound))


def torque_constraint(dynamics: PathDynamics, effort: FloatArray) -> Any:
    """TOPP-RA's joint torque constraint on the grid: ``|a u + b x + c| <= effort``."""
    joints = len(effort)
    rows = np.vstack([np.eye(joints), -np.eye(joints)])
    bound = np.concatenate([effort, effort])
    constraint = _given()(
        len(dynamics.a), (dynamics.a, dynamics.b, dynamics.c, rows, bound, None, None)
    )
    constraint.identical = True  # the same F and g at every gridpoint
    return constraint


def toppra_package() -> Any:
    """toppra, imported without pyplot.

    toppra imports ``matplotlib.pyplot`` at load for its debugging plots, which pandapen
    never draws: a third of a second of each planning process. While toppra loads, an
    empty module stands in for pyplot (when nothing imported the real one yet), and is
    taken out again, so that a later ``import matplotlib.pyplot`` gets the real module.

    Raises:
        MissingDependencyError: If toppra (the timing extra) is not installed.
    """
    if "toppra.algorithm" in sys.modules:
        return sys.modules["toppra"]
    import types

    stand_in = None
    if "matplotlib.pyplot" not in sys.modules:
        stand_in = types.ModuleType("matplotlib.pyplot", "toppra's debugging plots: unused")
        sys.modules["matplotlib.pyplot"] = stand_in
    try:
        import toppra
        import toppra.algorithm
        import toppra.constraint
    except ImportError:
        raise MissingDependencyError("toppra", "timing", "the time-optimal law") from None
    finally:
        if stand_in is not None and sys.modules.get("matplotlib.pyplot") is stand_in:
            del sys.modules["matplotlib.pyplot"]
    return toppra


@functools.cache
def _given() -> Any:
    """Toppra's linear constraint class whose coefficients are given on its grid."""
    base = toppra_package().constraint.LinearConstraint

    class Given(base):  # type: ignore[misc, valid-type]
        """A linear constraint whose coefficients on the grid were computed beforehand."""

        def __init__(self, points: int, params: tuple[Any, ...]) -> None:
            super().__init__()
            self.points, self.params = points, params
            self.dof = 8  # the path's: seven joints and s

        def compute_constraint_params(self, path: Any, gridpoints: Any, *_: Any) -> Any:
            if len(gridpoints) != self.points:  # not the grid they were computed on
                raise ValueError(f"{len(gridpoints)} gridpoints, not {self.points}")
            return self.params

    return Given
