"""The comparison figure: both geometries' joint trajectories and what the rounding moves."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pandapen.checks.compare import GeometryComparison
from pandapen.viz._common import SPACING, new_figure, save, styled

__all__ = ["plot_comparison"]


@styled
def plot_comparison(comparison: GeometryComparison, path: Path | str) -> Path:
    """Draw both models' joint angles (seed convention) and the rounding's pen offset.

    Args:
        comparison: The comparison of the two geometries.
        path: Destination PNG file, written atomically.

    Returns:
        The path written.
    """
    figure = new_figure(15.0, 7.0)
    grid = figure.add_gridspec(2, 4, **{**SPACING, "top": 0.84})
    spec = comparison.spec
    figure.suptitle(
        f"Seed D-H table (a3 = 0.088 m) vs the Panda's URDF (0.0825 m): circle "
        f"r = {spec.radius_m:g} m in {spec.period_s:g} s"
    )
    t = comparison.urdf.t_s
    seed_q, urdf_q = comparison.seed_dh.q_rad, comparison.urdf_q_in_seed_convention
    # The locked joint 3 is the same constant on both: its panel is left out.
    moving = [j for j in range(7) if j != 2 or float(np.ptp(urdf_q[:, j])) > 0.0]
    for panel, j in enumerate(moving):
        ax = figure.add_subplot(grid[panel // 4, panel % 4])
        ax.plot(t, urdf_q[:, j], color="tab:blue", linewidth=2.0)
        ax.plot(t, seed_q[:, j], color="tab:orange", linewidth=1.0, linestyle="--")
        largest = float(comparison.max_joint_difference_rad[j])
        ax.set_title(f"q{j + 1} [rad], max diff {largest:.2g} rad", fontsize="medium")
        ax.set_xlim(float(t[0]), float(t[-1]))
        ax.grid(True, alpha=0.3)
        if panel >= 3:
            ax.set_xlabel("t [s]")
    offset = figure.add_subplot(grid[1, 3] if len(moving) == 7 else grid[1, 2:])
    millimetres = 1e3 * comparison.rounding_offset_m
    for axis, color in zip("xyz", ("tab:red", "tab:green", "tab:blue"), strict=True):
        offset.plot(t, millimetres[:, "xyz".index(axis)], color=color, label=axis)
    offset.plot(t, 1e3 * comparison.rounding_distance_m, color="k", label="|offset|")
    offset.set(xlabel="t [s]", xlim=(float(t[0]), float(t[-1])))
    offset.set_title("Pen offset from the rounding [mm], same joints", fontsize="medium")
    offset.grid(True, alpha=0.3)
    offset.legend(fontsize="small", ncols=2)
    figure.legend(
        handles=figure.axes[0].lines[:2],
        labels=["URDF (real arm), seed convention", "seed D-H table"],
        loc="upper center",
        bbox_to_anchor=(0.5, 0.94),
        frameon=False,
        ncols=2,
        fontsize="small",
    )
    return save(figure, path)
