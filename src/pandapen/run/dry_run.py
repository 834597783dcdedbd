"""A rehearsal: the whole drawing with the pen a height above the board, checked again.

Every planned sample's pen tip is moved ``height_m`` along the board's normal, its
orientation kept: each sample's joints are the planned ones corrected by least-norm
Newton steps (the world-aligned pen Jacobian's pseudo-inverse, all seven joints) until
the tip is within 1e-9 m of its raised place, so the motion is the plan's, shifted, as
smooth as it was. The approach's descent is raised likewise; the retreat is planned
again from the raised end (``planning.approach.plan_retreat``). The pen never touches the
board, so nothing presses. The raised drawing is then checked like any (``check_move``:
every joint limit at 1 kHz, the floor, the arm itself and the board).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from pandapen._validation import FloatArray, positive_float
from pandapen.checks.move import check_move
from pandapen.errors import InfeasibleError, TrackingError
from pandapen.io.planned import ROBOT_RATE_HZ, PlannedTrajectory
from pandapen.planning.approach import READY_POSE_RAD, plan_retreat
from pandapen.robot.loading import load_model
from pandapen.robot.model import PenModel

__all__ = ["raised_plan"]

TOLERANCE_M = 1e-9
"""How close each raised sample's tip is to its place [m]."""
ITERATIONS = 8
"""Newton steps per sample at most."""


def _raise(model: PenModel, q_rad: FloatArray, offset: FloatArray) -> FloatArray:
    """The joints that put the pen tip ``offset`` away from where ``q_rad`` put it."""
    import pinocchio as pin

    full, data, frame = model.full, model.full.createData(), model.full_pen_frame_id
    out = np.empty_like(q_rad)
    q = q_rad[0].copy()
    for k, planned in enumerate(q_rad):
        pin.framesForwardKinematics(full, data, planned)
        goal = data.oMf[frame].translation + offset
        rotation = data.oMf[frame].rotation.copy()
        q = planned + (q - q_rad[k - 1] if k else 0.0)  # the last correction, carried on
        for _ in range(ITERATIONS):
            pin.framesForwardKinematics(full, data, q)
            placement = data.oMf[frame]
            error = np.concatenate(
                [goal - placement.translation, pin.log3(rotation @ placement.rotation.T)]
            )
            if np.abs(error).max() < TOLERANCE_M:
                break
            jacobian = pin.computeFrameJacobian(full, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
            q = q + np.linalg.lstsq(jacobian, error, rcond=None)[0]
        else:
            raise TrackingError(
                k / ROBOT_RATE_HZ, k, float(np.linalg.norm(error[:3])),
                "the pen cannot be raised there",
            )  # fmt: skip
        out[k] = q
    return out


def raised_plan(plan: PlannedTrajectory, height_m: float) -> PlannedTrajectory:
    """The plan with the pen ``height_m`` above the board everywhere, checked again.

    Raises:
        InfeasibleError: If the folder has no board, or the raised drawing breaks a limit
            or collides (the first check that fails is named).
        TrackingError: If a sample cannot be raised.
    """
    height = positive_float("dry_run", height_m)
    if plan.board is None:
        raise InfeasibleError("the drawing folder has no board: plan it again with draw")
    board = plan.board
    model = load_model(plan.pen_length_m, plan.pen_mass_kg, {}, robot=plan.robot)
    offset = height * board.normal_in_world
    q = _raise(model, plan.q_rad, offset)
    t = np.arange(len(q)) / ROBOT_RATE_HZ
    report = check_move(model, t, q, board, floor_z_m=plan.floor_z_m)
    if not report.feasible:
        raise InfeasibleError(f"nothing moved: the raised drawing: {report.first_failure}")
    approach = plan.approach_q_rad
    if approach is not None:  # its descent along the normal, raised (execute plans the rest)
        approach = _raise(model, approach[plan.approach_line_start :], offset)
    retreat = None
    if plan.retreat_q_rad is not None:
        _, above = board.to_board(model.pen_tip_positions(q[-1:]))
        move = plan_retreat(
            model, q[-1], READY_POSE_RAD, board, lift_m=float(above[0]),
            hover_m=max(0.05, float(above[0])), rate_hz=ROBOT_RATE_HZ,
            floor_z_m=plan.floor_z_m,
        )  # fmt: skip
        if not move.feasible:
            raise InfeasibleError(f"nothing moved: the raised drawing's {move.first_failure}")
        retreat = move.q_rad
    return dataclasses.replace(
        plan,
        q_rad=q,
        contact=np.zeros(len(q)),
        contact_torque_Nm=None,
        approach_q_rad=approach,
        approach_line_start=0,
        retreat_q_rad=retreat,
        tip_in_world=None if plan.tip_in_world is None else plan.tip_in_world + offset,
        pen_force_N=0.0,
    )
