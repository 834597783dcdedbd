"""The Plan: a traced, checkable motion, what a command computes, as one value."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from pandapen.checks.binding import BindingShares
from pandapen.checks.collisions import DEFAULT_FLOOR_Z_M
from pandapen.checks.feasibility import FeasibilityReport, check_feasibility
from pandapen.checks.statics import TorqueProfile, Wrench, torque_profile
from pandapen.drawing.board import Board
from pandapen.drawing.drawing import Drawing
from pandapen.path.pen_path import PenPath
from pandapen.path.stroke_timing import StrokeTiming
from pandapen.planning.approach import Move
from pandapen.planning.start_search import StartChoice
from pandapen.robot.model import PenModel
from pandapen.timing.optimal import OptimalTiming
from pandapen.tracking.conditioning import DEFAULT_HALT_CONDITION, DEFAULT_SLOWDOWN_CONDITION
from pandapen.tracking.trace import Trace

__all__ = ["Plan"]


@dataclass(frozen=True)
class Plan:
    """A traced, checkable motion: what a command computes, as one value.

    Attributes:
        model: The model the trace was made with (joint 3 locked where the start has it,
            or free with ``free_joint3``).
        trace: The traced path.
        start: How ``start="auto"`` chose the start (None for a given start).
        wrench: The board's wrench on the pen while it is down.
        drawing: The drawing (None for the circle).
        timing: The drawing's lift, speeds and sampling as used (None for the circle).
        optimal: The time-optimal law's durations (None for the constant law).
        requested: The timing asked for, when the optimal law had to slow down below its
            speed factor to keep every joint rate limit (``timing`` has the one used).
        floor_z_m: Height of the floor for the collision checks [m].
        slowdown_condition: Condition number where the slow-down band starts.
        halt_condition: Condition number beyond which the motion is infeasible.
        approach: The checked move from the rest pose to the drawing's start (None when
            not planned: the circle, or ``from_rad=None``).
        retreat: The checked move from the drawing's end back to the rest pose.
        pen_force_N: How hard the pen presses while down [N] (None for the circle, whose
            ``wrench`` is given whole).
    """

    model: PenModel
    trace: Trace
    start: StartChoice | None
    wrench: Wrench
    drawing: Drawing | None = None
    timing: StrokeTiming | None = None
    optimal: OptimalTiming | None = None
    requested: StrokeTiming | None = None
    floor_z_m: float = DEFAULT_FLOOR_Z_M
    slowdown_condition: float = DEFAULT_SLOWDOWN_CONDITION
    halt_condition: float = DEFAULT_HALT_CONDITION
    approach: Move | None = None
    retreat: Move | None = None
    pen_force_N: float | None = None

    @property
    def path(self) -> PenPath:
        """The pen path traced."""
        return self.trace.path

    @property
    def board(self) -> Board:
        """The board drawn on."""
        return self.trace.path.board

    @cached_property
    def torques(self) -> TorqueProfile:
        """Quasi-static torques tau = g - J^T F along the trace, F following the pen."""
        return torque_profile(self.model, self.trace, self.wrench)

    @cached_property
    def feasibility(self) -> FeasibilityReport:
        """Every joint limit and the conditioning along the motion (``check_feasibility``)."""
        return check_feasibility(
            self.model,
            self.trace,
            self.wrench,
            slowdown_condition=self.slowdown_condition,
            halt_condition=self.halt_condition,
            floor_z_m=self.floor_z_m,
        )

    @cached_property
    def binding(self) -> BindingShares | None:
        """Which limit binds the drawing for what share of its moving time.

        The pen's speed of its cap (``pen_speed_m_s`` on the strokes; off them the travel
        speed, or Franka's Cartesian limit times the speed factor for the optimal law),
        the joints' rates (of their limits times the speed factor, for the optimal law)
        and torques of their limits. None for the circle.
        """
        from pandapen.checks.binding import binding_shares
        from pandapen.timing.optimal import speed_cap_m_s

        timing = self.timing
        if timing is None:
            return None
        report = self.feasibility
        off = speed_cap_m_s(False, timing) if self.optimal is not None else timing.travel_speed_m_s
        path = self.path
        cap = np.where(path.pen_down, timing.pen_speed_m_s, off)
        speed = np.linalg.norm(path.velocity_in_world, axis=1)
        torques = None if report.torques is None else report.torques.full_dynamics_Nm
        k = timing.speed_factor if self.optimal is not None else 1.0
        return binding_shares(self.model, report.motion, torques, speed, cap, k)

    @property
    def moves(self) -> tuple[Move, ...]:
        """The approach and the retreat, those planned."""
        return tuple(move for move in (self.approach, self.retreat) if move is not None)

    @property
    def feasible(self) -> bool:
        """Whether the drawing and the moves to and from it hold every limit."""
        return self.feasibility.feasible and all(move.feasible for move in self.moves)

    @property
    def first_failure(self) -> str | None:
        """What fails first: the approach, then the drawing, then the retreat (or None)."""
        drawing = self.feasibility.first_failure
        failures = [
            self.approach.first_failure if self.approach is not None else None,
            None if drawing is None else f"drawing: {drawing}" if self.moves else drawing,
            self.retreat.first_failure if self.retreat is not None else None,
        ]
        return next((failure for failure in failures if failure is not None), None)

    @property
    def first_failure_kind(self) -> str | None:
        """What kind of check fails first (``FeasibilityReport.first_failure_kind``)."""
        kinds = [
            None if self.approach is None else self.approach.report.first_failure_kind,
            self.feasibility.first_failure_kind,
            None if self.retreat is None else self.retreat.report.first_failure_kind,
        ]
        return next((kind for kind in kinds if kind is not None), None)

    def __repr__(self) -> str:
        what = "circle" if self.drawing is None else repr(self.drawing)
        return f"Plan({what}, {self.trace!r})"
