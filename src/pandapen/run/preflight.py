"""Before the arm moves: which arm is connected, and the approach from where it is.

The drawing folder holds the approach planned from the rest pose; the arm is rarely
exactly there. The approach is planned again from the measured configuration: a joint
motion to the point where the planned approach reaches the board's normal, then the
planned descent along it, checked like every move (``checks.move``: every joint limit,
the floor, the arm itself, the board's plate and the pen's tip). The whole run is then
one stream of references: this approach, the drawing, the planned retreat.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray, finite_vector
from pandapen.errors import InfeasibleError
from pandapen.io.planned import ROBOT_RATE_HZ, PlannedTrajectory
from pandapen.planning.approach import Move, first_feasible, joined_move
from pandapen.planning.pen_lines import departure
from pandapen.robot.limits import ROBOTS
from pandapen.robot.loading import load_model
from pandapen.robot.model import JOINT_NAMES, PenModel

__all__ = ["RunStream", "approach_from", "approach_onto", "connected_arm", "run_stream"]


def connected_arm(robot: Any) -> str | None:
    """The arm franky reports (``"panda"`` or ``"fr3"``), or None when it cannot tell.

    libfranka gives the robot's model as a URDF (``Robot.model_urdf``, libfranka 0.15 and
    later); its robot name says which arm it is. An older libfranka, or another name,
    leaves it unknown.
    """
    try:
        urdf = str(robot.model_urdf)
    except Exception:  # an older libfranka has no model to give
        return None
    found = re.search(r'<robot\s+name="([^"]+)"', urdf)
    name = found.group(1).lower() if found else ""
    return next((arm for arm in ROBOTS if name.startswith(arm)), None)


def approach_from(plan: PlannedTrajectory, q_now_rad: FloatArray, *, speed_factor: float) -> Move:
    """The approach from the arm's measured configuration, checked.

    Args:
        plan: The planned drawing, with its approach.
        q_now_rad: The arm's joints now [rad].
        speed_factor: Share of the joint limits the joint motion uses.

    Returns:
        The move (check ``move.feasible`` before running it).

    Raises:
        InfeasibleError: If the folder has no approach or board to plan from.
    """
    if plan.approach_q_rad is None or plan.board is None:
        raise InfeasibleError(
            "the drawing folder has no approach.csv or board: plan it again with pandapen draw"
        )
    q_now = finite_vector("q_now", q_now_rad, len(JOINT_NAMES))
    model = load_model(plan.pen_length_m, plan.pen_mass_kg, {}, robot=plan.robot)
    descent = plan.approach_q_rad[plan.approach_line_start :]
    return approach_onto(plan, model, q_now, descent, speed_factor=speed_factor)


def approach_onto(
    plan: PlannedTrajectory,
    model: PenModel,
    q_now: FloatArray,
    descent: FloatArray,
    *,
    speed_factor: float,
) -> Move:
    """From where the arm is to a descent onto the board: lifted, straight or planned.

    A pen on the board (a stop mid-stroke) first lifts along the normal; then the straight
    routes to the descent's top are tried, then the planner's way around what is in the
    way (``planning.approach.joined_move``).
    """
    board = plan.board
    if board is None:
        raise InfeasibleError("the drawing folder has no board: plan it again with pandapen draw")
    _, height = board.to_board(model.pen_tip_positions(descent[:1]))
    lift, touching = departure(model, q_now, board, hover_m=float(height[0]), rate_hz=ROBOT_RATE_HZ)
    return first_feasible(
        functools.partial(
            joined_move,
            "approach",
            model,
            lift,
            descent,
            board,
            speed_factor=speed_factor,
            rate_hz=ROBOT_RATE_HZ,
            floor_z_m=plan.floor_z_m,
            touching=touching,
            planned=planned,
        )
        for planned in (False, True)
    )


@dataclass(frozen=True)
class RunStream:
    """The whole run as one stream of 1 kHz references: approach, drawing, retreat.

    Attributes:
        q_rad: Joint references, (M, 7) [rad].
        phase: 0 on the approach, 1 on the drawing, 2 on the retreat, (M,).
        drawing_start: The stream's row of the drawing's first sample.
        contact_torque_Nm: The planned contact torque at each row, zero off the drawing,
            (M, 7) [Nm] (None when the plan has none).
        contact: The share of the pen's force at each row, zero off the drawing, (M,).
        plan_sample: The drawing's sample each row plays (-1 before the drawing, its last
            after it), (M,).
    """

    q_rad: FloatArray
    phase: FloatArray
    drawing_start: int
    contact_torque_Nm: FloatArray | None
    contact: FloatArray
    plan_sample: npt.NDArray[np.int64] | None = None


def run_stream(plan: PlannedTrajectory, approach: Move) -> RunStream:
    """The approach, the drawing and the planned retreat, joined where they meet at rest."""
    pieces = [approach.q_rad[:-1], plan.q_rad]
    phases = [np.zeros(len(approach.q_rad) - 1), np.ones(len(plan.q_rad))]
    if plan.retreat_q_rad is not None:
        pieces.append(plan.retreat_q_rad[1:])
        phases.append(np.full(len(plan.retreat_q_rad) - 1, 2.0))
    q = np.vstack(pieces)
    start = len(approach.q_rad) - 1
    rows = slice(start, start + len(plan.q_rad))
    contact = np.zeros(len(q))
    if plan.contact is not None:
        contact[rows] = plan.contact
    torque = None
    if plan.contact_torque_Nm is not None:
        torque = np.zeros_like(q)
        torque[rows] = plan.contact_torque_Nm
    sample = np.full(len(q), len(plan.q_rad) - 1, dtype=np.int64)
    sample[:start] = -1
    sample[rows] = np.arange(len(plan.q_rad))
    return RunStream(q, np.concatenate(phases), start, torque, contact, sample)
