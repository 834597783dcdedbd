"""A MuJoCo replay against its plan: the pen's force while drawing, contact, deviations."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.run.simulation import SimulationResult

__all__ = ["ContactSummary", "contact_summary"]


@dataclass(frozen=True)
class ContactSummary:
    """How the simulated pen met the board, against the plan.

    Attributes:
        force_median_N: Median normal force while the plan draws (full force) [N].
        force_min_N: Smallest such force [N].
        force_max_N: Largest such force [N].
        planned_force_N: The plan's force while drawing [N].
        drawing_contact_share: Share of the drawing samples with the pen touching.
        travel_free_share: Share of the pen-up samples with the pen off the board.
        max_tip_deviation_m: Largest distance of the tip from the plan's [m].
        max_joint_deviation_rad: Largest joint error against the plan [rad].
        ink_in_plane_max_m: Largest distance, in the board's plane, of the pen tip from
            the plan's while the plan draws [m].
        force_peak_N: Largest force of the whole replay, landings and lifts included [N].
    """

    force_median_N: float
    force_min_N: float
    force_max_N: float
    planned_force_N: float
    drawing_contact_share: float
    travel_free_share: float
    max_tip_deviation_m: float
    max_joint_deviation_rad: float
    ink_in_plane_max_m: float = 0.0
    force_peak_N: float = 0.0


def contact_summary(
    result: SimulationResult,
    planned_q_rad: FloatArray,
    planned_tip_in_world: FloatArray,
    contact: FloatArray,
    pen_force_N: float,
    board: Board | None = None,
    touch_band_m: float = 0.0,
) -> ContactSummary:
    """Compare a replay with its plan.

    Args:
        result: The replay.
        planned_q_rad: The plan's joints, (N + 1, 7) [rad].
        planned_tip_in_world: The plan's pen tip, (N + 1, 3) [m].
        contact: The plan's share of the pen force at each sample (1 while drawing).
        pen_force_N: The plan's force [N].
        board: The planned board, for the ink's error in its plane (0 without).
        touch_band_m: The plan's touch-down band [m]: the pen-up samples within it of
            the planned board (touch-downs, meant to meet the board) are not travel.
    """
    drawing = np.asarray(contact) >= 1.0
    travel = np.asarray(contact) <= 0.0
    if board is not None and touch_band_m > 0.0:
        height = (np.asarray(planned_tip_in_world) - board.origin_in_world) @ board.normal_in_world
        travel &= height > touch_band_m + 1e-6
    force = result.contact_force_N
    drawn = force[drawing] if drawing.any() else np.zeros(1)
    return ContactSummary(
        force_median_N=float(np.median(drawn)),
        force_min_N=float(drawn.min()),
        force_max_N=float(drawn.max()),
        planned_force_N=float(pen_force_N),
        drawing_contact_share=float(np.mean(drawn > 0.0)),
        travel_free_share=float(np.mean(force[travel] <= 0.0)) if travel.any() else 1.0,
        max_tip_deviation_m=float(
            np.linalg.norm(result.pen_tip_in_world - planned_tip_in_world, axis=1).max()
        ),
        max_joint_deviation_rad=float(np.abs(result.q_rad - planned_q_rad).max()),
        ink_in_plane_max_m=_in_plane(result, planned_tip_in_world, drawing, board),
        force_peak_N=float(force.max()) if force.size else 0.0,
    )


def _in_plane(
    result: SimulationResult, planned: FloatArray, drawing: Any, board: Board | None
) -> float:
    """The largest in-plane distance of the drawn tip from the plan's [m]."""
    if board is None or not np.any(drawing):
        return 0.0
    measured, _ = board.to_board(result.pen_tip_in_world[drawing])
    wanted, _ = board.to_board(np.asarray(planned)[drawing])
    return float(np.linalg.norm(measured - wanted, axis=1).max())
