"""The simulation figure: the pen's force on the board over time, and how far it strayed."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pandapen._validation import FloatArray
from pandapen.run.simulation import SimulationResult
from pandapen.viz._common import DESIRED, SPACING, new_figure, save, styled

__all__ = ["plot_simulation"]


@styled
def plot_simulation(
    result: SimulationResult,
    planned_force_N: FloatArray,
    planned_tip_in_world: FloatArray,
    path: Path | str,
) -> Path:
    """Draw the measured and planned pen force, and the pen tip's deviation, to a PNG.

    Args:
        result: The replay.
        planned_force_N: The plan's normal force at each sample [N].
        planned_tip_in_world: The plan's pen tip at each sample, (N + 1, 3) [m].
        path: Destination PNG file, written atomically.

    Returns:
        The path written.
    """
    figure = new_figure(12.0, 6.5)
    grid = figure.add_gridspec(2, 1, height_ratios=[1.6, 1.0], **{**SPACING, "left": 0.07})
    t = result.t_s
    down = planned_force_N > 0.0
    figure.suptitle(
        "MuJoCo replay: the pen's force on the board "
        f"(stiff frictionless contact, {result.settings.timestep_s * 1e3:g} ms steps)"
    )
    force = figure.add_subplot(grid[0])
    band = force.get_xaxis_transform()
    force.fill_between(
        t, 0.0, 1.0, where=down, color="tab:blue", alpha=0.08, transform=band,
        label="pen on the board (plan)",
    )  # fmt: skip
    force.plot(t, planned_force_N, label="planned force", **DESIRED)
    force.plot(t, result.contact_force_N, color="tab:blue", linewidth=0.8, label="simulated force")
    force.set(ylabel="[N]", title="Normal force between pen and board")
    force.set_xlim(float(t[0]), float(t[-1]))
    force.set_ylim(-0.3, max(1.3 * float(planned_force_N.max()), 1.0))
    force.legend(fontsize="small", loc="upper right", ncols=3)
    force.grid(True, alpha=0.3)
    deviation = figure.add_subplot(grid[1], sharex=force)
    distance = np.linalg.norm(result.pen_tip_in_world - planned_tip_in_world, axis=1)
    deviation.plot(t, distance * 1e3, color="tab:purple", linewidth=0.8)
    deviation.set(xlabel="t [s]", ylabel="[mm]", title="Pen tip's distance from the plan")
    deviation.grid(True, alpha=0.3)
    return save(figure, path)
