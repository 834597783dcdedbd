"""The seed's two jobs as a plain script: the yardstick for ``pandapen trace``'s speed.

Resolved rate with the 6x6 pen-tip Jacobian (Pinocchio, joint 3 locked), the quasi-static
torques tau = g - J^T F along the circle, two pyplot figures and two CSV files, with no
checks, no feedback and no report: what a student's script for the homework does.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pinocchio as pin

from pandapen_urdf import urdf_path


def main(out: Path) -> None:
    full = pin.buildModelFromUrdf(str(urdf_path()))
    q0 = np.array([0.0, 0.0, 0.0, -np.pi / 2, 0.0, np.pi, 0.0])
    reduced = pin.buildReducedModel(full, [full.getJointId("panda_joint3")], q0)
    frame, full_frame = reduced.getFrameId("pen_tip"), full.getFrameId("pen_tip")
    data, full_data = reduced.createData(), full.createData()
    q = np.delete(q0, 2)
    steps, period, radius = 1000, 5.0, 0.1
    dt = period / steps
    t = np.linspace(0.0, period, steps + 1)
    rows, tips = [], []
    for k in range(steps + 1):
        jacobian = pin.computeFrameJacobian(reduced, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
        tips.append(data.oMf[frame].translation.copy())
        rows.append(np.insert(q, 2, 0.0))
        theta = np.pi / 2 + 2.0 * np.pi * t[k] / period
        velocity = radius * 2.0 * np.pi / period * np.array([0.0, -np.sin(theta), np.cos(theta)])
        q = q + np.linalg.solve(jacobian, np.concatenate([velocity, np.zeros(3)])) * dt
    joints = np.array(rows)
    force = np.array([-5.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    torques = []
    for qk in joints:
        gravity = pin.computeGeneralizedGravity(full, full_data, qk)
        jac = pin.computeFrameJacobian(full, full_data, qk, full_frame, pin.LOCAL_WORLD_ALIGNED)
        torques.append(gravity - jac.T @ force)
    out.mkdir(parents=True, exist_ok=True)
    np.savetxt(out / "trace.csv", np.column_stack([t, joints, np.array(tips)]), delimiter=",")
    np.savetxt(out / "torques.csv", np.column_stack([t, np.array(torques)]), delimiter=",")
    figure, axes = plt.subplots(3, 4, figsize=(15, 9.5))
    axes[0, 0].plot(*np.array(tips)[:, 1:].T)
    for j in range(7):
        axes[1 + j // 4, j % 4].plot(t, joints[:, j])
    figure.savefig(out / "trace.png", dpi=110)
    figure, axes = plt.subplots(2, 4, figsize=(15, 7))
    for j in range(7):
        axes[j // 4, j % 4].plot(t, np.array(torques)[:, j])
    figure.savefig(out / "torques.png", dpi=110)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
