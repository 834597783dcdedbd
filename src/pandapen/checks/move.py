"""A motion off the task checked like the task: the moves to, from and back to a drawing.

A move between a rest pose and the drawing is a joint trajectory, not a traced pen path:
it is checked against every joint limit from rest to rest (position, velocity with an
FR3's envelope, acceleration, jerk, and the full dynamics' torque and torque rate with
the pen in the air) and every collision (the floor, the arm itself, the board's plate,
and the pen's tip, which must stay in front of the board wherever it is over it).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray
from pandapen.checks.collisions import DEFAULT_FLOOR_Z_M, CollisionReport, check_configurations
from pandapen.checks.limits import LimitViolation, joint_limit_violations
from pandapen.checks.motion import JointMotion, rest_to_rest
from pandapen.drawing.board import Board
from pandapen.robot.model import JOINT_NAMES, PenModel

__all__ = ["MoveReport", "check_move", "full_dynamics"]


@dataclass(frozen=True)
class MoveReport:
    """Every limit and collision along a move.

    Attributes:
        motion: The move from rest to rest.
        violations: Every joint limit broken, in joint order.
        collisions: The clearances (None for a model without collision geometry).
        robot: The arm whose limits were checked (``"Panda"``, ``"FR3"``).
    """

    motion: JointMotion
    violations: tuple[LimitViolation, ...]
    collisions: CollisionReport | None
    robot: str

    @property
    def feasible(self) -> bool:
        """True when no limit is broken and nothing collides."""
        return not self.violations and (self.collisions is None or self.collisions.ok)

    @property
    def first_failure(self) -> str | None:
        """What fails first, in words (a collision names the pair and the distance)."""
        first = self._first()
        return None if first is None else first[1]

    @property
    def first_failure_kind(self) -> str | None:
        """What kind of check fails first (as ``FeasibilityReport.first_failure_kind``)."""
        first = self._first()
        return None if first is None else first[0]

    def _first(self) -> tuple[str, str] | None:
        events = [(v.first_time_s, 0, v.quantity, v.describe()) for v in self.violations]
        if self.collisions is not None and self.collisions.first_collision is not None:
            hit = self.collisions.first_collision
            kind, depth = f"{hit.kind} collision", f"{-hit.distance_m * 1e3:.1f} mm deep"
            events.append((hit.time_s, 1, kind, f"{kind}: {hit.describe()} ({depth})"))
        if not events:
            return None
        _, _, kind, words = min(events)
        return kind, words


def full_dynamics(model: PenModel, t_s: FloatArray, q_rad: FloatArray) -> FloatArray:
    """Joint torques of the full dynamics along a sampled motion, the pen in the air [Nm].

    Pinocchio's ``rnea`` at each sample with the velocity and acceleration of central
    differences (one-sided at the ends), (K, 7).
    """
    import pinocchio as pin

    q = np.asarray(q_rad, dtype=np.float64)
    if len(q) < 3:
        zero = np.zeros_like(q)
        velocity, acceleration = zero, zero
    else:
        dt = float(t_s[1] - t_s[0])
        velocity = np.gradient(q, dt, axis=0)
        acceleration = np.gradient(velocity, dt, axis=0)
    data = model.full.createData()
    return np.array(
        [
            pin.rnea(model.full, data, qk, qdk, qddk)
            for qk, qdk, qddk in zip(q, velocity, acceleration, strict=True)
        ]
    )


def check_move(
    model: PenModel,
    t_s: FloatArray,
    q_rad: FloatArray,
    board: Board | None,
    *,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
    touching: npt.NDArray[np.bool_] | None = None,
) -> MoveReport:
    """Check a move, sampled uniformly and at rest at both ends, against everything.

    Args:
        model: The model of the arm and pen (its locks do not matter: a move may turn
            any joint).
        t_s: Sample times, uniform, (K,) [s].
        q_rad: Full configurations, (K, 7) [rad].
        board: The board near which it moves (None: no board).
        floor_z_m: Height of the floor [m].
        touching: Samples where the pen's tip is on the board by plan (a lift off it
            after a stop mid-stroke), (K,); none by default.

    Returns:
        The report.
    """
    motion = rest_to_rest(t_s, q_rad)
    full = full_dynamics(model, t_s, motion.q_rad) if model.has_inertia else None
    violations = joint_limit_violations(model, motion, full)
    order = {name: j for j, name in enumerate(JOINT_NAMES)}
    violations = tuple(sorted(violations, key=lambda v: (order[v.joint], v.first_time_s)))
    collisions = None
    if model.geometry == "urdf":
        collisions = check_configurations(
            model, t_s, motion.q_rad, board, floor_z_m=floor_z_m, touching=touching
        )
    return MoveReport(
        motion,
        violations,
        collisions,
        {"panda": "Panda", "fr3": "FR3"}.get(model.robot, model.robot),
    )
