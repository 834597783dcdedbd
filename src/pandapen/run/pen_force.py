"""The pen-force law: the planned push on a board that is not quite where it was planned.

One law, stepped at the controller's rate by ``simulate`` (and meant for ``execute``'s
torque loop): stiff in the board's plane, soft along its normal, the force as
feed-forward, and a slow loop on the measured contact force.

- **In the air** the pen follows the plan, but never nearer the board than ``clearance_m`` above the
  board's surface as last measured (``surface_m``, along the normal from the planned
  board): on a board nearer than planned, the pen lifts from where the board is rather
  than pushing through it.
- **Touch-down**: while the pen comes down (the plan's contact still 0), a force above
  ``touch_N`` means the board is there: the law switches to contact and ramps its force.
- **In contact** the reference along the normal follows the pen's measured height (no
  stiffness along the normal: the push is the feed-forward's), and the feed-forward is
  the planned force plus an integral of its error (``gain_per_s``), so that the median
  force is the planned one whatever the pen sinks or floats. A pen the plan presses but
  that touches nothing (the board further than planned) is pushed towards it by the
  planned force until it touches.
- **Safe lift**: where the force leaves its band (above ``band_ratio`` times the planned),
  the integral is reset and nothing pushes: free along the normal, the pen yields to the
  board until the force is back in the band.

``offset_along_normal_m`` is what the controller adds to the plan's tip along the normal
(positive away from the board).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from pandapen.drawing.board import Board

__all__ = ["RAISE_RATIO", "ForceController", "PenForceLaw", "PenForceState", "misplaced_board"]

RAISE_RATIO = 4.0
"""The reference moves away from the board this many times faster than towards it."""


@dataclass(frozen=True)
class PenForceLaw:
    """The law's constants.

    Attributes:
        touch_N: A force above this is the board [N].
        gain_per_s: Integral gain of the force error, per second [1/s].
        band_ratio: Above this times the planned force the integral is reset.
        clearance_m: In the air the pen stays at least this far off the board's surface
            as last measured [m].
        search_m_s: Where the plan presses and the pen touches nothing, the reference goes
            towards the board at this speed [m/s].
        offset_rate_m_s: The fastest the reference's offset from the plan changes [m/s].
        guard_m: Before the board is first found, the pen comes down from this height
            above the planned board at ``landing_m_s`` at most [m].
        landing_m_s: The speed of that first landing [m/s].
        max_search_m: The search goes at most this far beyond the planned board [m]
            (no board there: the pen waits there, pressing on nothing).
    """

    touch_N: float = 0.5
    gain_per_s: float = 20.0
    band_ratio: float = 3.0
    clearance_m: float = 1e-3
    search_m_s: float = 0.05
    offset_rate_m_s: float = 0.05
    guard_m: float = 0.006
    max_search_m: float = 0.01
    landing_m_s: float = 0.05


@dataclass
class PenForceState:
    """The law's state while it runs.

    Attributes:
        law: The constants.
        surface_m: The board's surface along the normal from the planned one, as last
            measured [m] (positive: nearer the robot); None before the first touch.
        in_contact: Whether the pen is on the board.
        correction_N: The integral of the force error [N].
        offset_m: The reference's offset from the plan along the normal [m].
        reference_m: The reference's height above the planned board [m].
    """

    law: PenForceLaw = field(default_factory=PenForceLaw)
    surface_m: float | None = None
    in_contact: bool = False
    correction_N: float = 0.0
    offset_m: float = 0.0
    reference_m: float = math.inf

    def step(
        self,
        planned_share: float,
        planned_force_N: float,
        height_m: float,
        planned_height_m: float,
        measured_N: float,
        dt_s: float,
    ) -> tuple[float, bool]:
        """One step: the force to feed forward [N], and whether the normal is left free.

        When it is not, the reference is the plan's moved ``offset_m`` along the normal.

        Args:
            planned_share: The plan's share of the pen force now (0 in the air, 1 drawing).
            planned_force_N: The planned force [N].
            height_m: The pen tip's measured height above the planned board [m].
            planned_height_m: The plan's height there [m].
            measured_N: The measured contact force [N].
            dt_s: The step [s].
        """
        law = self.law
        self.in_contact = measured_N > law.touch_N
        if self.in_contact:
            self.surface_m = height_m
        if planned_share <= 0.0:
            # In the air: the plan, moved along the normal to the surface last measured
            # (the pen lands where the board is and hops clear of it); touching the board
            # where the plan is in the air, it is held ``clearance_m`` clear of it.
            self.correction_N = 0.0
            shift = 0.0 if self.surface_m is None else self.surface_m
            if self.in_contact:
                shift = max(shift, height_m - planned_height_m + law.clearance_m)
            if self.surface_m is None and planned_height_m < law.guard_m:
                # The first landing, the board not found yet: come down slowly from the
                # guard height, so that it is met softly wherever it is.
                lowest = self.reference_m - law.landing_m_s * dt_s
                shift = max(shift, lowest - planned_height_m)
            self._toward(shift, dt_s)
            self.reference_m = planned_height_m + self.offset_m
            return 0.0, False
        wanted = planned_share * planned_force_N
        if not self.in_contact:
            # Pressed by the plan, touching nothing: go and find the board.
            self.correction_N = 0.0
            self.offset_m = min(self.offset_m, height_m - planned_height_m)
            self.offset_m = max(self.offset_m - law.search_m_s * dt_s, -law.max_search_m)
            self.reference_m = planned_height_m + self.offset_m
            return wanted, False
        self.offset_m = height_m - planned_height_m  # free along the normal: it is where it is
        self.reference_m = height_m
        if measured_N > law.band_ratio * max(planned_force_N, 1e-9):
            # Out of its band (an impact, a bump): no push at all, free along the normal,
            # so that the board pushes the pen back (a safe lift) until the force is back.
            self.correction_N = 0.0
            return 0.0, True
        else:
            self.correction_N += law.gain_per_s * (wanted - measured_N) * dt_s
            self.correction_N = max(-wanted, min(self.correction_N, wanted))
        return wanted + self.correction_N, True

    def _toward(self, goal_m: float, dt_s: float) -> None:
        """The offset towards ``goal_m``, away from the board ``RAISE_RATIO`` times faster."""
        step = self.law.offset_rate_m_s * dt_s
        self.offset_m += max(-step, min(goal_m - self.offset_m, RAISE_RATIO * step))


def misplaced_board(board: Board, offset_m: float, tilt_deg: float) -> Board:
    """A board moved ``offset_m`` along its normal and tilted ``tilt_deg`` about its right.

    The move is towards the robot for a positive offset [m]; the tilt turns the normal
    towards the up axis [deg], about the right axis through the origin. ``board`` itself
    when neither.
    """
    if offset_m == 0.0 and tilt_deg == 0.0:
        return board
    angle = math.radians(tilt_deg)
    normal, up = board.normal_in_world, board.up_in_world
    return Board(
        board.origin_in_world + offset_m * normal,
        math.cos(angle) * normal + math.sin(angle) * up,
        -math.sin(angle) * normal + math.cos(angle) * up,
        board.size_m,
    )


class ForceController:
    """The law as a controller's step: joints measured in, reference offset and torque out.

    For ``execute``: at each control cycle of the drawing, the measured joints and the
    external force the arm estimates give the offset to add to the planned joints (the
    pen's offset along the normal through the position Jacobian's pseudo-inverse) and the
    torque to feed forward (the law's force, -J^T n f).

    Args:
        model: The model the drawing was planned with.
        board: The planned board.
        q_plan_rad: The drawing's planned joints, (N, 7) [rad].
        contact: The plan's share of the force at each sample, (N,).
        pen_force_N: The planned force [N].
        law: The law's constants.
        dt_s: The control period [s].
    """

    def __init__(
        self,
        model: Any,
        board: Board,
        q_plan_rad: Any,
        contact: Any,
        pen_force_N: float,
        law: PenForceLaw | None = None,
        dt_s: float = 1e-3,
    ) -> None:
        import numpy as np

        self.model, self.board, self.q_plan = model, board, np.asarray(q_plan_rad)
        self.contact, self.force_N, self.dt = np.asarray(contact), float(pen_force_N), dt_s
        self.state = PenForceState(law or PenForceLaw())
        tips = model.pen_tip_positions(self.q_plan)
        self.planned_height = (tips - board.origin_in_world) @ board.normal_in_world
        self.data = model.full.createData()
        self.touching = 0
        self.deepest_m = 0.0

    def __call__(self, k: int, q_measured: Any, external_force_in_world: Any) -> tuple[Any, Any]:
        """The reference's joint offset and the feed-forward torque at the plan's sample k."""
        import numpy as np
        import pinocchio as pin

        model, n = self.model, self.board.normal_in_world
        full, data, frame = model.full, self.data, model.full_pen_frame_id
        q = np.asarray(q_measured, dtype=np.float64)
        pin.framesForwardKinematics(full, data, q)
        height = float(n @ (data.oMf[frame].translation - self.board.origin_in_world))
        measured = max(float(n @ np.asarray(external_force_in_world)[:3]), 0.0)
        force, free = self.state.step(
            float(self.contact[k]), self.force_N, height, float(self.planned_height[k]),
            measured, self.dt,
        )  # fmt: skip
        self.touching += int(self.state.in_contact)
        offset = (height - float(self.planned_height[k])) if free else self.state.offset_m
        self.deepest_m = min(self.deepest_m, offset)
        jacobian = pin.computeFrameJacobian(
            full, data, self.q_plan[k], frame, pin.LOCAL_WORLD_ALIGNED
        )
        dq = np.linalg.pinv(jacobian[:3]) @ (offset * n)
        return dq, -force * (jacobian[:3].T @ n)
