"""The board's push on the pen, from the joint torques: the seed's statics read backwards.

The seed's quasi-static torques are tau = g(q) - J^T(q) F, with F the board's wrench on
the pen. Read backwards, the measured torques give the push: F = -(J^T)^+ (tau - g(q)),
the least-squares solution through the tip's LOCAL_WORLD_ALIGNED position Jacobian (the
seven torques against three unknowns; no moment at a pen's point). The joints' friction
and the sensors' offsets add a bias of a few newtons: a probe takes the push at the hover
pose as its baseline and looks for the change.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.robot.model import PenModel

__all__ = ["PushEstimator"]


class PushEstimator:
    """The board's push on the pen from measured joints and torques, each control cycle.

    Args:
        model: The arm and pen.
    """

    def __init__(self, model: PenModel) -> None:
        self.model = model
        self.data: Any = model.full.createData()

    def force_in_world(self, q_rad: FloatArray, tau_Nm: FloatArray) -> FloatArray:
        """The force the board puts on the pen tip, (3,) [N, world]."""
        import pinocchio as pin

        model, data = self.model.full, self.data
        q = np.asarray(q_rad, dtype=np.float64)
        gravity = pin.computeGeneralizedGravity(model, data, q)
        jacobian = pin.computeFrameJacobian(
            model, data, q, self.model.full_pen_frame_id, pin.LOCAL_WORLD_ALIGNED
        )[:3]
        solution, *_ = np.linalg.lstsq(jacobian.T, -(np.asarray(tau_Nm) - gravity), rcond=None)
        return np.asarray(solution, dtype=np.float64)
