"""The trace figure: the circle drawn, tracking error, Jacobian condition, joint angles."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace
from pandapen.viz._common import (
    DESIRED,
    SPACING,
    equal_3d,
    joint_panels,
    new_figure,
    save,
    styled,
)

__all__ = ["plot_trace"]


@styled
def plot_trace(model: PenModel, trace: Trace, path: Path | str) -> Path:
    """Draw the circle (3-D and the board's y-z view), errors and joint angles to a PNG.

    Args:
        model: The model the trace was made with (for the joint limits).
        trace: The traced circle.
        path: Destination PNG file, written atomically.

    Returns:
        The path written.
    """
    from matplotlib.ticker import MaxNLocator, NullLocator

    figure = new_figure(15.0, 9.5)
    grid = figure.add_gridspec(3, 4, height_ratios=[1.5, 1.0, 1.0], **SPACING)
    tip, desired = trace.pen_tip_in_world, trace.path.position_in_world
    mode = "closed loop" if trace.closed_loop else "open loop (seed)"
    spec = trace.circle.spec
    start = ", ".join(f"{v:+.2f}" for v in trace.q_rad[0])
    figure.suptitle(
        f"Pen-tip circle r = {spec.radius_m:g} m in {spec.period_s:g} s, {spec.steps} steps, "
        f"{spec.timing} timing, {mode}, {model.geometry} model, from q = ({start}) rad"
    )

    ax3d = figure.add_subplot(grid[0, 0], projection="3d")
    ax3d.plot(*tip.T, color="tab:blue", linewidth=1.5)
    ax3d.plot(*desired.T, **{**DESIRED, "color": "0.25", "linewidth": 1.0})
    ax3d.scatter(*trace.circle.start_in_world, color="k", s=12)
    ax3d.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]", title="3-D (world frame)")
    ax3d.set_box_aspect((1.0, 1.0, 1.0))
    equal_3d(ax3d, np.vstack([desired, tip]))
    for axis in (ax3d.xaxis, ax3d.yaxis, ax3d.zaxis):  # few ticks: a 3-D tick is costly
        axis.set_major_locator(MaxNLocator(4))

    board = figure.add_subplot(grid[0, 1])
    board.plot(tip[:, 1], tip[:, 2], color="tab:blue", linewidth=2.5, label="pen tip")
    board.plot(desired[:, 1], desired[:, 2], label="desired", **{**DESIRED, "color": "0.25"})
    board.plot(*trace.circle.center_in_world[1:], "k+", label="centre")
    board.plot(*trace.circle.start_in_world[1:], "k.", label="start S")
    board.set(
        xlabel="y [m]",
        ylabel="z [m]",
        aspect="equal",
        title=f"Board plane x = {trace.circle.start_in_world[0]:.4f} m",
    )
    board.xaxis.set_major_locator(MaxNLocator(5))
    board.yaxis.set_major_locator(MaxNLocator(5))
    board.legend(fontsize="small", loc="upper center", bbox_to_anchor=(0.5, -0.18), ncols=4)

    errors = figure.add_subplot(grid[0, 2])
    floor = 1e-16
    # Sample 0 is the start itself (zero error): plot from sample 1.
    t = trace.t_s[1:]
    errors.semilogy(t, np.maximum(trace.position_error_m[1:], floor), label="position [m]")
    errors.semilogy(
        t, np.maximum(trace.orientation_error_rad[1:], floor), label="orientation [rad]"
    )
    errors.yaxis.set_minor_locator(NullLocator())  # decades only: each tick costs 3 ms
    errors.set(xlabel="t [s]", title="Tracking error")
    errors.legend(fontsize="small")
    errors.grid(True, which="major", alpha=0.3)

    condition = figure.add_subplot(grid[0, 3])
    condition.plot(trace.t_s, trace.condition_number, color="tab:purple")
    condition.set(xlabel="t [s]", title="Jacobian condition number")
    condition.grid(True, alpha=0.3)

    joint_panels(figure, grid, model, trace)
    return save(figure, path)
