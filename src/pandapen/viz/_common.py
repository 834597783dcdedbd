"""What every figure shares: a pyplot-free figure, the style, limit bands, atomic saving."""

from __future__ import annotations

from collections.abc import Callable
from functools import wraps
from pathlib import Path
from typing import Any, ParamSpec, TypeVar

import numpy as np

from pandapen._validation import FloatArray
from pandapen.io.export import atomic_path
from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace

__all__ = [
    "DESIRED",
    "LIMIT",
    "SPACING",
    "equal_3d",
    "joint_panels",
    "limit_band",
    "new_figure",
    "save",
    "styled",
    "with_limits",
]

_P = ParamSpec("_P")
_R = TypeVar("_R")

DESIRED = {"color": "0.55", "linestyle": "--", "linewidth": 1.2}
LIMIT = {"color": "tab:red", "linestyle": "--", "linewidth": 1.0}
# Fixed margins: constrained layout would double the drawing time.
SPACING = {"left": 0.05, "right": 0.985, "bottom": 0.07, "top": 0.9, "wspace": 0.28, "hspace": 0.5}


def styled(function: Callable[_P, _R]) -> Callable[_P, _R]:
    """Run a plotting function under the figures' style settings."""

    @wraps(function)
    def styled(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        import matplotlib

        # Titles at a fixed height: placing them automatically above the tick labels
        # measures every tick label of every panel, a sixth of the drawing time.
        with matplotlib.rc_context({"axes.titley": 1.0, "axes.titlepad": 5.0}):
            return function(*args, **kwargs)

    return styled


def new_figure(width: float, height: float) -> Any:
    """A pyplot-free figure (no global backend state)."""
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height))


def limit_band(ax: Any, lower: float, upper: float, low: float, high: float) -> None:
    """Dashed lines at ``lower`` and ``upper``, shaded out to ``low`` and ``high``.

    One collection for the two lines and one for the two bands: a figure's drawing time
    grows with its number of artists, not their size.
    """
    from matplotlib.collections import LineCollection, PolyCollection

    across = ax.get_yaxis_transform()  # x in axes fractions, y in data
    ax.add_collection(
        PolyCollection(
            [[(0, low), (1, low), (1, lower), (0, lower)],
             [(0, upper), (1, upper), (1, high), (0, high)]],
            transform=across, facecolors="tab:red", alpha=0.12, edgecolors="none", zorder=1,
        ),
        autolim=False,
    )  # fmt: skip
    ax.add_collection(
        LineCollection(
            [[(0, lower), (1, lower)], [(0, upper), (1, upper)]],
            transform=across,
            colors=LIMIT["color"],
            linestyles=LIMIT["linestyle"],
            linewidths=LIMIT["linewidth"],
        ),
        autolim=False,
    )


def with_limits(
    ax: Any, t: FloatArray, values: FloatArray, lower: float, upper: float, color: str
) -> None:
    """Plot ``values`` with dashed limit lines and shade what lies outside them."""
    from matplotlib.ticker import MaxNLocator

    ax.plot(t, values, color=color, linewidth=1.5)
    low = min(lower, float(values.min()))
    high = max(upper, float(values.max()))
    margin = 0.05 * (high - low or 1.0)
    limit_band(ax, lower, upper, low - margin, high + margin)
    ax.set_ylim(low - margin, high + margin)
    # Few round ticks: each costs about 3 ms to draw.
    ax.yaxis.set_major_locator(MaxNLocator(5, steps=[1, 2, 5, 10]))
    ax.set_xlim(float(t[0]), float(t[-1]))
    ax.grid(True, alpha=0.3)


def equal_3d(ax: Any, points: FloatArray) -> None:
    """Give a 3-D axes equal scales around ``points``."""
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    half = 0.5 * float(np.ptp(points, axis=0).max()) or 0.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)


def save(figure: Any, path: Path | str) -> Path:
    """Save ``figure`` as a PNG, atomically.

    zlib level 2 rather than 6: a tenth of the drawing time less for a file about 9%
    larger (a plot's flat colours compress well at any level).
    """
    target = Path(path)
    with atomic_path(target) as temporary:
        figure.savefig(temporary, format="png", dpi=110, pil_kwargs={"compress_level": 2})
    return target


def joint_panels(figure: Any, grid: Any, model: PenModel, trace: Trace) -> None:
    """Rows 2 and 3 of a 3 x 4 grid: each joint against its position limits, and a key."""
    lower, upper = model.lower_limits_rad, model.upper_limits_rad
    for j, name in enumerate(trace.joint_names):
        ax = figure.add_subplot(grid[1 + j // 4, j % 4])
        with_limits(ax, trace.t_s, trace.q_rad[:, j], lower[j], upper[j], "tab:blue")
        locked = j not in trace.free_indices
        ax.set_title(f"{name} [rad]" + (" (locked)" if locked else ""), fontsize="medium")
        if j // 4 == 1 or j == 3:
            ax.set_xlabel("t [s]")
    legend = figure.add_subplot(grid[2, 3])
    legend.axis("off")
    legend.plot([], [], color="tab:blue", label="joint angle")
    legend.plot([], [], label="position limits", **LIMIT)
    legend.fill_between([], [], [], color="tab:red", alpha=0.12, label="outside the limits")
    legend.legend(loc="center")
