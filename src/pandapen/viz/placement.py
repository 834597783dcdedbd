"""The placement map: where in a region the drawing goes, at a glance."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from pandapen.planning.place import PlacementTable
from pandapen.viz._common import new_figure, save, styled

__all__ = ["plot_placement"]

MAX_PANELS = 4
"""Tilts shown side by side at most (evenly picked when the region has more)."""


def _axes(table: PlacementTable) -> tuple[int, int]:
    """The two origin coordinates that vary most across the region (x 0, y 1, z 2)."""
    origins = np.array([row.candidate.origin_in_world for row in table.rows])
    counts = [len(np.unique(np.round(origins[:, k], 9))) for k in range(3)]
    first, second = sorted(np.argsort(counts)[::-1][:2].tolist())
    return int(first), int(second)


@styled
def plot_placement(table: PlacementTable, path: Path | str) -> Path:
    """Write the map: one panel per tilt, each candidate a cell over two coordinates.

    A cell's colour is its worst margin to a joint's position limit where the pen reaches
    the drawing's corners (grey where it does not; hatched where one coarse trace from a
    screened start did not follow the drawing); a planned candidate is marked: a green
    disc and the drawing's time where every limit holds, a red cross where one breaks; the
    best placement a star.
    """
    from matplotlib import colormaps, colors
    from matplotlib.cm import ScalarMappable
    from matplotlib.lines import Line2D
    from matplotlib.patches import Rectangle

    tilts = sorted({row.candidate.tilt_deg for row in table.rows})
    if len(tilts) > MAX_PANELS:
        tilts = [tilts[round(k)] for k in np.linspace(0, len(tilts) - 1, MAX_PANELS)]
    a, b = _axes(table)
    names = "xyz"
    best = table.best
    width = max(4.4 * len(tilts) + 2.0, 7.5)
    figure = new_figure(width, 5.6)
    panels = figure.subplots(1, len(tilts), squeeze=False)
    figure.subplots_adjust(left=0.1, right=0.82, bottom=0.24, top=0.86, wspace=0.3)
    norm = colors.Normalize(0.0, 0.6)
    cmap = colormaps["viridis"]
    for ax, tilt in zip(panels[0], tilts, strict=True):
        rows = [r for r in table.rows if abs(r.candidate.tilt_deg - tilt) < 1e-9]
        u = np.array([r.candidate.origin_in_world[a] for r in rows])
        v = np.array([r.candidate.origin_in_world[b] for r in rows])
        margin = np.array([r.worst_margin_rad if r.screened else np.nan for r in rows])
        step = table.region.step_m
        for k, row in enumerate(rows):
            face: Any = "0.85" if not row.screened else cmap(norm(margin[k]))
            ax.add_patch(
                Rectangle((u[k] - step / 2, v[k] - step / 2), step, step,
                              facecolor=face, edgecolor="white", linewidth=0.5)
            )  # fmt: skip
            if row.planned and row.feasible:
                ax.plot(u[k], v[k], "o", color="tab:green", markersize=9,
                        markeredgecolor="black")  # fmt: skip
                ax.annotate(f"{row.duration_s:.0f}s", (u[k], v[k]), fontsize=6,
                            xytext=(0, 7), textcoords="offset points", ha="center")  # fmt: skip
            elif row.planned:
                ax.plot(u[k], v[k], "x", color="tab:red", markersize=9, markeredgewidth=2)
            if best is not None and row.candidate.index == best.candidate.index:
                ax.plot(u[k], v[k], "*", color="gold", markersize=18, markeredgecolor="black")
        ax.set_xlim(u.min() - step, u.max() + step)
        ax.set_ylim(v.min() - step, v.max() + step)
        ax.set_aspect("equal")
        ax.set_anchor("C")
        ax.set(
            xlabel=f"board origin {names[a]} [m]",
            ylabel=f"board origin {names[b]} [m]",
            title=f"tilt {tilt:g} deg (0 vertical, 90 flat)",
        )
    last = panels[0][-1]
    last.apply_aspect()  # where the equal-aspect panel really is, for the colour bar beside
    box = last.get_position()
    bar = figure.add_axes((box.x1 + 0.02, box.y0, 0.02, box.height))
    figure.colorbar(ScalarMappable(norm=norm, cmap=cmap), cax=bar,
                    label="worst margin to a position limit [rad]")  # fmt: skip
    handles = [
        Line2D([], [], marker="s", color="0.85", linestyle="none", markersize=10,
                   label="the pen cannot reach the drawing"),
        Rectangle((0, 0), 1, 1, facecolor="white", edgecolor="0.4", hatch="//",
                  label="reaches it, one coarse trace does not follow it"),
        Line2D([], [], marker="o", color="tab:green", markeredgecolor="black",
                   linestyle="none", label="planned: every limit holds (time)"),
        Line2D([], [], marker="x", color="tab:red", markeredgewidth=2,
                   linestyle="none", label="planned: a limit breaks"),
        Line2D([], [], marker="*", color="gold", markeredgecolor="black",
                   markersize=12, linestyle="none", label="best placement"),
    ]  # fmt: skip
    figure.legend(handles=handles, loc="lower center", ncols=2, fontsize="small",
                  frameon=False)  # fmt: skip
    region = table.region
    figure.suptitle(
        f"Where the drawing goes: {len(table.rows)} {region.kind} boards, "
        f"{table.planned} planned fully"
    )
    return save(figure, path)
