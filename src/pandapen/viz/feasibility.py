"""The feasibility figure: every joint's use of each limit over time, and the conditioning."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pandapen._validation import FloatArray
from pandapen.checks.feasibility import FeasibilityReport
from pandapen.robot.model import JOINT_NAMES
from pandapen.viz._common import SPACING, limit_band, new_figure, save, styled

__all__ = ["plot_feasibility"]

_COLORS = [f"C{j}" for j in range(len(JOINT_NAMES))]
_SHOWN = 2.0  # panels show -2 .. 2 times the limit; the title gives the true peak


@styled
def plot_feasibility(report: FeasibilityReport, path: Path | str) -> Path:
    """Draw each joint's use of its limits, and the Jacobian's condition number.

    Position, velocity, acceleration, jerk and torque are drawn as fractions of their
    limits; the condition number with the slow-down and halt bands.

    Args:
        report: The feasibility report of a trace.
        path: Destination PNG file, written atomically.

    Returns:
        The path written.
    """
    figure = new_figure(15.0, 8.0)
    grid = figure.add_gridspec(2, 3, **{**SPACING, "top": 0.88})
    verdict = "feasible" if report.feasible else f"NOT feasible on a real {report.robot}"
    figure.suptitle(f"Joint limits and conditioning along the path: {verdict}", y=0.985)
    motion, joints = report.motion, report.joints
    t = motion.t_s
    lower = np.array([u.q_lower_rad for u in joints])
    upper = np.array([u.q_upper_rad for u in joints])
    # Position mapped to [-1, 1] over each joint's range; the rest divided by the limit.
    position = 2.0 * (motion.q_rad - lower) / (upper - lower) - 1.0
    panels: list[tuple[str, FloatArray | None]] = [
        ("position (-1 lower, +1 upper limit)", position),
        (
            "velocity / limit" + (" at its position" if report.robot == "FR3" else ""),
            report.velocity_fraction,
        ),
        ("acceleration / limit", motion.qdd_rad_s2 / [u.qdd_limit_rad_s2 for u in joints]),
        ("jerk / limit", motion.jerk_rad_s3 / [u.jerk_limit_rad_s3 for u in joints]),
        (
            "torque (full dynamics) / limit",
            None
            if report.torques is None
            else report.torques.full_dynamics_Nm / [u.tau_limit_Nm for u in joints],
        ),
    ]
    # A little room before the start and after the end: a spike there (the seed's
    # constant-speed start) is drawn away from the frame, not under it.
    margin = 0.02 * float(t[-1] - t[0] or 1.0)
    span = (float(t[0]) - margin, float(t[-1]) + margin)
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], color=color, linewidth=1.2) for color in _COLORS]
    for i, (title, values) in enumerate(panels):
        ax = figure.add_subplot(grid[i // 3, i % 3])
        if values is None:
            ax.text(0.5, 0.5, "no masses in this model", ha="center", transform=ax.transAxes)
            ax.set_title(title, fontsize="medium")
            continue
        shown = np.clip(values, -1.02 * _SHOWN, 1.02 * _SHOWN)
        # The seven joints as one collection (one artist, not seven: faster to draw).
        ax.add_collection(
            LineCollection(
                [np.column_stack([t, shown[:, j]]) for j in range(len(JOINT_NAMES))],
                colors=_COLORS,
                linewidths=1.2,
            ),
            autolim=False,
        )
        peak = float(np.abs(values).max())
        if peak > 1.0:  # where the worst sample is, even when it lasts one sample
            row, column = np.unravel_index(int(np.argmax(np.abs(values))), values.shape)
            mark = float(np.clip(values[row, column], -0.97 * _SHOWN, 0.97 * _SHOWN))
            ax.plot(t[row], mark, marker="v" if mark > 0 else "^", color="tab:red", markersize=9)
        limit_band(ax, -1.0, 1.0, -_SHOWN, _SHOWN)
        ax.set_ylim(-_SHOWN, _SHOWN)
        ax.set_yticks([-2.0, -1.0, 0.0, 1.0, 2.0])  # the limits and their doubles
        ax.set_xlim(*span)
        ax.grid(True, alpha=0.3)
        ax.set_title(
            f"{title}, peak {peak:.3g}",
            fontsize="medium",
            color="tab:red" if peak > 1.0 else "black",
        )
        if i >= 3:
            ax.set_xlabel("t [s]")
    figure.legend(handles, list(JOINT_NAMES), loc="upper center", ncols=7, fontsize="small",
                  bbox_to_anchor=(0.5, 0.955), frameon=False)  # fmt: skip

    conditioning = report.conditioning
    ax = figure.add_subplot(grid[1, 2])
    ax.plot(t, conditioning.condition_number, color="tab:purple")
    top = max(conditioning.condition_max, conditioning.halt_condition) * 1.1
    band = (conditioning.slowdown_condition, conditioning.halt_condition)
    ax.axhspan(*band, color="tab:orange", alpha=0.15)
    ax.axhspan(conditioning.halt_condition, top, color="tab:red", alpha=0.12)
    ax.set_ylim(0.0, top)
    ax.set_xlim(*span)
    ax.grid(True, alpha=0.3)
    ax.set(xlabel="t [s]")
    ax.set_title(
        f"Jacobian condition number (slow-down {conditioning.slowdown_condition:g}, "
        f"halt {conditioning.halt_condition:g})",
        fontsize="medium",
    )
    return save(figure, path)
