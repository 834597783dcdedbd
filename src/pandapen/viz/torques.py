"""The torque figure: each joint's quasi-static torque, its gravity and contact parts."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pandapen.checks.statics import TorqueProfile
from pandapen.robot.model import PenModel
from pandapen.viz._common import LIMIT, SPACING, new_figure, save, styled, with_limits

__all__ = ["plot_torques"]


@styled
def plot_torques(model: PenModel, profile: TorqueProfile, path: Path | str) -> Path:
    """Draw each joint's quasi-static torque against time, with its effort limits, to a PNG.

    Args:
        model: The model the torques were computed with (for the effort limits).
        profile: The torque profile.
        path: Destination PNG file, written atomically.

    Returns:
        The path written.
    """
    figure = new_figure(15.0, 7.0)
    grid = figure.add_gridspec(2, 4, **SPACING)
    force = ", ".join(f"{v:g}" for v in profile.wrench.force_in_world_N)
    moment = ", ".join(f"{v:g}" for v in profile.wrench.moment_in_world_Nm)
    figure.suptitle(
        f"Quasi-static joint torques tau = g(q) - J^T F, F = [{force}] N, M = [{moment}] Nm; "
        f"inertial part up to {profile.max_dynamic_torque_Nm:.2g} Nm"
    )
    effort = model.effort_limits_Nm
    limits_shown = False
    t = profile.t_s
    for j, name in enumerate(profile.joint_names):
        ax = figure.add_subplot(grid[j // 4, j % 4])
        tau = profile.tau_Nm[:, j]
        used = float(np.abs(tau).max()) / effort[j]
        # The total first and wide, its parts dashed over it: a part equal to the total
        # (gravity alone, or contact alone) stays visible on it.
        if used >= 0.5:  # near the limits: show them; far below, they would flatten the curve
            with_limits(ax, t, tau, -effort[j], effort[j], "tab:blue")
            limits_shown = True
        else:
            ax.set_xlim(float(t[0]), float(t[-1]))
            ax.grid(True, alpha=0.3)
        ax.plot(t, tau, color="tab:blue", linewidth=3.5, alpha=0.45)
        ax.plot(t, profile.gravity_Nm[:, j], color="tab:green", linewidth=1.3, linestyle="--")
        ax.plot(t, profile.contact_Nm[:, j], color="tab:orange", linewidth=1.3, linestyle="-.")
        ax.plot(t, profile.full_dynamics_Nm[:, j], color="k", linewidth=0.8, linestyle=":")
        ax.set_title(
            f"tau{name[1:]} [Nm], peak {100 * used:.2g}% of the {effort[j]:g} Nm limit",
            fontsize="medium",
            color="tab:red" if used > 1.0 else "black",
        )
        if j >= 3:
            ax.set_xlabel("t [s]")
    legend = figure.add_subplot(grid[1, 3])
    legend.axis("off")
    legend.plot(
        [], [], color="tab:blue", linewidth=3.5, alpha=0.45, label="tau, quasi-static (total)"
    )
    legend.plot([], [], color="k", linestyle=":", label="full dynamics (tau + M q'' + C q')")
    legend.plot([], [], color="tab:green", linestyle="--", label="gravity g(q)")
    legend.plot([], [], color="tab:orange", linestyle="-.", label="contact -J^T F")
    if limits_shown:
        legend.plot([], [], label="effort limits (panels from 50% use)", **LIMIT)
    legend.legend(loc="center")
    return save(figure, path)
