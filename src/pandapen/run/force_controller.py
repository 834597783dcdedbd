"""The pen-force law as a controller's step, for ``execute``; the joints' offset along the normal.

``ForceController`` steps ``pen_force.PenForceState`` at each control cycle of the drawing
from the measured joints and the arm's estimate of the external force; the offset it
adds to the planned joints moves the pen along the board's normal
(``offset_along_normal``, which ``simulate`` uses too).
"""

from __future__ import annotations

from typing import Any

from pandapen.drawing.board import Board
from pandapen.run.pen_force import PenForceLaw, PenForceState

__all__ = ["ForceController", "offset_along_normal"]


def offset_along_normal(
    model: Any,
    data: Any,
    q_plan_rad: Any,
    normal_in_world: Any,
    offset_m: float,
    direction_rad: Any,
) -> Any:
    """Joints near ``q_plan_rad`` with the pen tip ``offset_m`` along the normal [rad].

    A step along ``direction_rad`` (the joints' change per metre along the normal, from the
    position Jacobian's pseudo-inverse), then one more from where that lands (forward
    kinematics): a millimetres' offset through one linear step misses by tens of
    micrometres, which a stiff joint controller turns into tens of newtons on the board.

    Args:
        model: The ``PenModel``.
        data: Pinocchio data of its ``full`` model (overwritten).
        q_plan_rad: The plan's joints [rad].
        normal_in_world: The board's normal.
        offset_m: The offset along it [m] (positive: away from the board).
        direction_rad: Joints per metre along the normal, (7,) [rad/m].
    """
    import numpy as np
    import pinocchio as pin

    q = np.asarray(q_plan_rad, dtype=np.float64)
    pin.framesForwardKinematics(model.full, data, q)
    start = np.array(data.oMf[model.full_pen_frame_id].translation)
    moved = q + np.asarray(direction_rad) * offset_m
    pin.framesForwardKinematics(model.full, data, moved)
    reached = float(
        np.asarray(normal_in_world) @ (data.oMf[model.full_pen_frame_id].translation - start)
    )
    return moved + np.asarray(direction_rad) * (offset_m - reached)


class ForceController:
    """The law as a controller's step: joints measured in, reference offset and torque out.

    For ``execute``: at each control cycle of the drawing, the measured joints and the
    external force the arm estimates give the offset to add to the planned joints (the
    pen's offset along the normal, ``offset_along_normal``) and the torque to feed
    forward (the law's force, -J^T n f).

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
        relative = data.oMf[frame].translation - self.board.origin_in_world
        height = float(n @ relative)
        along = (
            float(self.board.right_in_world @ relative),
            float(self.board.up_in_world @ relative),
        )
        measured = max(float(n @ np.asarray(external_force_in_world)[:3]), 0.0)
        force, free = self.state.step(
            float(self.contact[k]), self.force_N, height, float(self.planned_height[k]),
            measured, self.dt, along,
        )  # fmt: skip
        self.touching += int(self.state.in_contact)
        offset = (height - float(self.planned_height[k])) if free else self.state.offset_m
        self.deepest_m = min(self.deepest_m, offset)
        jacobian = pin.computeFrameJacobian(
            full, data, self.q_plan[k], frame, pin.LOCAL_WORLD_ALIGNED
        )
        direction = np.linalg.pinv(jacobian[:3]) @ n
        push = -force * (jacobian[:3].T @ n)
        if offset == 0.0:
            return np.zeros(7), push
        moved = offset_along_normal(model, data, self.q_plan[k], n, offset, direction)
        return moved - self.q_plan[k], push
