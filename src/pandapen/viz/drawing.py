"""The drawing figure: the board seen from the robot, the joints against their limits, errors."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace
from pandapen.viz._common import DESIRED, LIMIT, SPACING, joint_panels, new_figure, save, styled

__all__ = ["plot_drawing"]


@styled
def plot_drawing(model: PenModel, trace: Trace, path: Path | str) -> Path:
    """Draw the board as the robot sees it, the joints and the tracking error to a PNG.

    The board panel shows the desired strokes, the ink the pen laid (the pen tip while
    down, in board coordinates), the pen-up travel moves and each stroke's number at its
    start; the others show every joint against its position limits and the tracking error.

    Args:
        model: The model the trace was made with (for the joint limits).
        trace: The traced drawing.
        path: Destination PNG file, written atomically.

    Returns:
        The path written.
    """
    pen_path = trace.path
    board = pen_path.board
    figure = new_figure(15.0, 9.5)
    grid = figure.add_gridspec(3, 4, height_ratios=[1.6, 1.0, 1.0], **SPACING)
    figure.suptitle(
        f"Drawing: {pen_path.stroke_count} strokes in {pen_path.duration_s:.1f} s on the board "
        f"at ({', '.join(f'{v:.3f}' for v in board.origin_in_world)}) m, normal "
        f"({', '.join(f'{round(float(v), 2) + 0.0:.2f}' for v in board.normal_in_world)})"
    )
    desired_uv, _ = board.to_board(pen_path.position_in_world)
    tip_uv, height = board.to_board(trace.pen_tip_in_world)
    down = pen_path.pen_down

    ax = figure.add_subplot(grid[0, :2])
    width, tall = board.size_m
    ax.add_patch(
        _rectangle(-0.5 * width * 1e3, -0.5 * tall * 1e3, width * 1e3, tall * 1e3),
    )
    for stroke in range(pen_path.stroke_count):
        rows = pen_path.stroke == stroke
        ax.plot(*(desired_uv[rows] * 1e3).T, **{**DESIRED, "linewidth": 2.4})
        ax.plot(*(tip_uv[rows] * 1e3).T, color="tab:blue", linewidth=1.2)
        first = desired_uv[rows][0] * 1e3
        ax.annotate(
            str(stroke), first, fontsize=7, color="tab:green", xytext=(2, 2),
            textcoords="offset points",
        )  # fmt: skip
    travel = np.where(down[:, None], np.nan, desired_uv * 1e3)
    ax.plot(*travel.T, color="tab:orange", linewidth=0.8, linestyle=":")
    ax.plot([], [], label="desired strokes", **{**DESIRED, "linewidth": 2.4})
    ax.plot([], [], color="tab:blue", label="ink (pen tip while down)")
    ax.plot([], [], color="tab:orange", linestyle=":", label="pen-up travel")
    ax.plot([], [], " ", label="0, 1, ...: stroke order")
    content = desired_uv * 1e3
    span = float(np.ptp(content, axis=0).max() or 10.0)
    pad = 0.08 * span
    aspect = float(np.ptp(content[:, 0])) / max(float(np.ptp(content[:, 1])), 1e-9)
    columns = 2 if aspect > 1.6 else 1  # fit the panel's width
    ax.set_xlim(content[:, 0].min() - pad, content[:, 0].max() + pad)
    # Room above the drawing for the legend: two rows on a wide drawing, four on a tall one.
    room = (0.18 if columns == 2 else 0.4) * span
    ax.set_ylim(content[:, 1].min() - pad, content[:, 1].max() + pad + room)
    ax.set(
        xlabel="board right u [mm]",
        ylabel="board up v [mm]",
        aspect="equal",
        title="The board seen from the robot",
    )
    ax.legend(fontsize="small", loc="upper left", ncols=columns, frameon=False)

    lift = figure.add_subplot(grid[0, 2])
    lift.plot(trace.t_s, height * 1e3, color="tab:orange", linewidth=1.0)
    lift.fill_between(trace.t_s, 0.0, 1.0, where=down, color="tab:blue", alpha=0.15,
                      transform=lift.get_xaxis_transform(), label="pen down")  # fmt: skip
    lift.set(xlabel="t [s]", ylabel="[mm]", title="Pen height above the board")
    lift.set_xlim(float(trace.t_s[0]), float(trace.t_s[-1]))
    lift.legend(fontsize="small", loc="upper right")
    lift.grid(True, alpha=0.3)

    errors = figure.add_subplot(grid[0, 3])
    floor = 1e-16
    for values, label in (
        (trace.position_error_m, "position [m]"),
        (trace.orientation_error_rad, "orientation [rad]"),
    ):
        t_bin, worst = _binned_max(trace.t_s, values, ERROR_BINS)
        errors.semilogy(t_bin, np.maximum(worst, floor), label=label, linewidth=0.9)
    errors.axhline(1e-9, label="accepted (1e-9)", **LIMIT)
    errors.set(xlabel="t [s]", title=f"Tracking error, worst of {ERROR_BINS} spans")
    errors.legend(fontsize="small", loc="lower right")
    errors.grid(True, which="major", alpha=0.3)
    errors.yaxis.set_minor_locator(_no_ticks())  # eight decades: minor ticks are noise

    joint_panels(figure, grid, model, trace)
    return save(figure, path)


ERROR_BINS = 300
"""The tracking-error panel shows the worst sample of each of this many spans of time."""


def _binned_max(t: np.ndarray, values: np.ndarray, bins: int) -> tuple[np.ndarray, np.ndarray]:
    """The largest value in each of ``bins`` equal spans of samples, at the spans' middles."""
    edges = np.linspace(0, len(values), min(bins, len(values)) + 1).astype(int)
    worst = np.maximum.reduceat(np.asarray(values, dtype=np.float64), edges[:-1])
    middle = t[np.minimum((edges[:-1] + edges[1:]) // 2, len(t) - 1)]
    return middle, worst


def _no_ticks() -> object:
    from matplotlib.ticker import NullLocator

    return NullLocator()


def _rectangle(u: float, v: float, width: float, height: float) -> object:
    from matplotlib.patches import Rectangle

    return Rectangle((u, v), width, height, facecolor="0.97", edgecolor="0.6", zorder=0)
