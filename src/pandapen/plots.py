"""Figures for reports: the circle drawn, joint angles and torques against their limits.

matplotlib is imported inside the functions, without pyplot, so importing pandapen
stays fast and no global backend is touched.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import Any, ParamSpec, TypeVar

import numpy as np

from pandapen._checks import FloatArray
from pandapen.export import atomic_path
from pandapen.model import PenModel
from pandapen.statics import TorqueProfile
from pandapen.tracking import Trace

__all__ = ["plot_torques", "plot_trace"]

_P = ParamSpec("_P")
_R = TypeVar("_R")

_DESIRED = {"color": "0.55", "linestyle": "--", "linewidth": 1.2}
_LIMIT = {"color": "tab:red", "linestyle": "--", "linewidth": 1.0}
# Fixed margins: constrained layout would double the drawing time.
_SPACING = {"left": 0.05, "right": 0.985, "bottom": 0.07, "top": 0.9, "wspace": 0.28, "hspace": 0.5}


def _styled(function: Callable[_P, _R]) -> Callable[_P, _R]:
    """Run a plotting function under the figures' style settings."""

    @wraps(function)
    def styled(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        import matplotlib

        # Titles at a fixed height: placing them automatically above the tick labels
        # measures every tick label of every panel, a sixth of the drawing time.
        with matplotlib.rc_context({"axes.titley": 1.0, "axes.titlepad": 5.0}):
            return function(*args, **kwargs)

    return styled


@_styled
def plot_trace(model: PenModel, trace: Trace, path: Path | str) -> Path:
    """Draw the circle (3-D and the board's y-z view), errors and joint angles to a PNG.

    Args:
        model: The model the trace was made with (for the joint limits).
        trace: The traced circle.
        path: Destination PNG file, written atomically.

    Returns:
        The path written.
    """
    figure = _figure(15.0, 9.5)
    grid = figure.add_gridspec(3, 4, height_ratios=[1.5, 1.0, 1.0], **_SPACING)
    tip, desired = trace.pen_tip_in_world, trace.path.position_in_world
    mode = "closed loop" if trace.closed_loop else "open loop (seed)"
    spec = trace.path.spec
    figure.suptitle(
        f"Pen-tip circle r = {spec.radius_m:g} m in {spec.period_s:g} s, {spec.steps} steps, {mode}"
    )

    ax3d = figure.add_subplot(grid[0, 0], projection="3d")
    ax3d.plot(*desired.T, **_DESIRED)
    ax3d.plot(*tip.T, color="tab:blue", linewidth=1.5)
    ax3d.scatter(*trace.path.start_in_world, color="k", s=12)
    ax3d.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]", title="3-D (world frame)")
    ax3d.set_box_aspect((1.0, 1.0, 1.0))
    _equal_3d(ax3d, np.vstack([desired, tip]))

    board = figure.add_subplot(grid[0, 1])
    board.plot(desired[:, 1], desired[:, 2], label="desired", **_DESIRED)
    board.plot(tip[:, 1], tip[:, 2], color="tab:blue", linewidth=1.5, label="pen tip")
    board.plot(*trace.path.center_in_world[1:], "k+", label="centre")
    board.plot(*trace.path.start_in_world[1:], "k.", label="start S")
    board.set(
        xlabel="y [m]",
        ylabel="z [m]",
        aspect="equal",
        title=f"Board plane x = {trace.path.start_in_world[0]:.4f} m",
    )
    board.legend(fontsize="small")

    errors = figure.add_subplot(grid[0, 2])
    floor = 1e-16
    # Sample 0 is the start itself (zero error): plot from sample 1.
    t = trace.t_s[1:]
    errors.semilogy(t, np.maximum(trace.position_error_m[1:], floor), label="position [m]")
    errors.semilogy(
        t, np.maximum(trace.orientation_error_rad[1:], floor), label="orientation [rad]"
    )
    errors.set(xlabel="t [s]", title="Tracking error")
    errors.legend(fontsize="small")
    errors.grid(True, which="major", alpha=0.3)

    condition = figure.add_subplot(grid[0, 3])
    condition.plot(trace.t_s, trace.condition_number, color="tab:purple")
    condition.set(xlabel="t [s]", title="Jacobian condition number")
    condition.grid(True, alpha=0.3)

    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    for j, name in enumerate(trace.joint_names):
        ax = figure.add_subplot(grid[1 + j // 4, j % 4])
        _with_limits(ax, trace.t_s, trace.q_rad[:, j], lower[j], upper[j], "tab:blue")
        locked = j not in trace.free_indices
        ax.set_title(f"{name} [rad]" + (" (locked)" if locked else ""), fontsize="medium")
        if j // 4 == 1 or j == 3:
            ax.set_xlabel("t [s]")
    legend = figure.add_subplot(grid[2, 3])
    legend.axis("off")
    legend.plot([], [], color="tab:blue", label="joint angle")
    legend.plot([], [], label="position limits", **_LIMIT)
    legend.fill_between([], [], [], color="tab:red", alpha=0.12, label="outside the limits")
    legend.legend(loc="center")
    return _save(figure, path)


@_styled
def plot_torques(model: PenModel, profile: TorqueProfile, path: Path | str) -> Path:
    """Draw each joint's quasi-static torque against time, with its effort limits, to a PNG.

    Args:
        model: The model the torques were computed with (for the effort limits).
        profile: The torque profile.
        path: Destination PNG file, written atomically.

    Returns:
        The path written.
    """
    figure = _figure(15.0, 7.0)
    grid = figure.add_gridspec(2, 4, **_SPACING)
    force = ", ".join(f"{v:g}" for v in profile.wrench.force_in_world_N)
    moment = ", ".join(f"{v:g}" for v in profile.wrench.moment_in_world_Nm)
    figure.suptitle(
        f"Quasi-static joint torques tau = g(q) - J^T F, F = [{force}] N, M = [{moment}] Nm"
    )
    effort = model.effort_limits_Nm
    for j, name in enumerate(profile.joint_names):
        ax = figure.add_subplot(grid[j // 4, j % 4])
        ax.plot(profile.t_s, profile.gravity_Nm[:, j], color="tab:green", linewidth=1.0)
        ax.plot(profile.t_s, profile.contact_Nm[:, j], color="tab:orange", linewidth=1.0)
        tau = profile.tau_Nm[:, j]
        used = float(np.abs(tau).max()) / effort[j]
        if used >= 0.5:  # near the limits: show them; far below, they would flatten the curve
            _with_limits(ax, profile.t_s, tau, -effort[j], effort[j], "tab:blue")
        else:
            ax.plot(profile.t_s, tau, color="tab:blue", linewidth=1.5)
            ax.set_xlim(float(profile.t_s[0]), float(profile.t_s[-1]))
            ax.grid(True, alpha=0.3)
        ax.set_title(
            f"tau{name[1:]} [Nm], peak {used:.0%} of the {effort[j]:g} Nm limit",
            fontsize="medium",
            color="tab:red" if used > 1.0 else "black",
        )
        if j >= 3:
            ax.set_xlabel("t [s]")
    legend = figure.add_subplot(grid[1, 3])
    legend.axis("off")
    legend.plot([], [], color="tab:blue", label="tau (total)")
    legend.plot([], [], color="tab:green", label="gravity g(q)")
    legend.plot([], [], color="tab:orange", label="contact -J^T F")
    legend.plot([], [], label="effort limits (shown from 50% use)", **_LIMIT)
    legend.legend(loc="center")
    return _save(figure, path)


def _figure(width: float, height: float) -> Any:
    """A pyplot-free figure (no global backend state)."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height))


def _with_limits(
    ax: Any, t: FloatArray, values: FloatArray, lower: float, upper: float, color: str
) -> None:
    """Plot ``values`` with dashed limit lines and shade what lies outside them."""
    ax.plot(t, values, color=color, linewidth=1.5)
    low = min(lower, float(values.min()))
    high = max(upper, float(values.max()))
    margin = 0.05 * (high - low or 1.0)
    ax.axhline(lower, **_LIMIT)
    ax.axhline(upper, **_LIMIT)
    ax.axhspan(low - margin, lower, color="tab:red", alpha=0.12)
    ax.axhspan(upper, high + margin, color="tab:red", alpha=0.12)
    ax.set_ylim(low - margin, high + margin)
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.grid(True, alpha=0.3)


def _equal_3d(ax: Any, points: FloatArray) -> None:
    """Give a 3-D axes equal scales around ``points``."""
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    half = 0.5 * float(np.ptp(points, axis=0).max()) or 0.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)


def _save(figure: Any, path: Path | str) -> Path:
    """Save ``figure`` as a PNG, atomically."""
    target = Path(path)
    with atomic_path(target) as temporary:
        figure.savefig(temporary, format="png", dpi=110)
    return target
