"""A still of the arm drawing: a stick figure at a few instants, the ink trail, the board."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pandapen._validation import FloatArray, positive_int
from pandapen.errors import InvalidParameterError
from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace
from pandapen.viz._common import equal_3d, new_figure, save, styled

__all__ = ["plot_snapshot", "stick_points"]


def stick_points(model: PenModel, q_rad: FloatArray) -> FloatArray:
    """The arm as a polyline: base, every joint origin, flange, pen tip, (K, 3) [m]."""
    import pinocchio as pin

    full = model.full
    data = full.createData()
    pin.framesForwardKinematics(full, data, q_rad)
    points = [np.zeros(3)] + [np.array(data.oMi[j].translation) for j in range(1, full.njoints)]
    if full.existFrame("panda_link8"):
        points.append(np.array(data.oMf[full.getFrameId("panda_link8")].translation))
    points.append(np.array(data.oMf[model.full_pen_frame_id].translation))
    return np.array(points)


@styled
def plot_snapshot(model: PenModel, trace: Trace, path: Path | str, instants: int = 5) -> Path:
    """Draw the arm at a few instants of the trace with the trail the pen leaves.

    Args:
        model: The model the trace was made with.
        trace: The traced circle.
        path: Destination PNG file, written atomically.
        instants: How many poses to draw, from t = 0 to t = T.

    Returns:
        The path written.
    """
    count = positive_int("instants", instants)
    if count > 50:
        raise InvalidParameterError("instants", instants, "1 to 50 poses")
    figure = new_figure(8.0, 7.0)
    ax = figure.add_subplot(projection="3d")
    pen_path = trace.path
    what = (
        f"the circle (r = {trace.circle.spec.radius_m:g} m, {pen_path.duration_s:g} s)"
        if pen_path.circle is not None
        else f"{pen_path.stroke_count} strokes in {pen_path.duration_s:.1f} s"
    )
    geometry = "URDF geometry" if model.geometry == "urdf" else "the seed's D-H table"
    arm = {"panda": "Panda", "fr3": "FR3"}.get(model.robot, model.robot)
    figure.suptitle(f"The {arm} drawing {what} ({geometry})")
    samples = np.linspace(0, len(trace.q_rad) - 1, count).round().astype(int)
    # A closed path ends where it starts: the last pose would hide the first one.
    same_ends = bool(np.abs(trace.q_rad[-1] - trace.q_rad[0]).max() < 1e-6) and count > 1
    if same_ends:
        samples = samples[:-1]
    colors = ["tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:red", "tab:brown"]
    everything = [trace.pen_tip_in_world]
    for i, k in enumerate(samples):
        points = stick_points(model, trace.q_rad[k])
        everything.append(points)
        color = colors[i % len(colors)]
        ax.plot(
            *points.T,
            "-o",
            color=color,
            linewidth=2.5,
            markersize=3,
            label=f"t = {trace.t_s[k]:.2f} s" + (" and T" if same_ends and k == 0 else ""),
            alpha=0.35 + 0.65 * (i + 1) / count,
        )
    ink = np.where(pen_path.pen_down[:, None], trace.pen_tip_in_world, np.nan)
    ax.plot(*ink.T, color="k", linewidth=1.5, label="ink")
    board = pen_path.board
    half_width, half_height = 0.5 * board.size_m[0], 0.5 * board.size_m[1]
    corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1], [-1, -1]]) * [half_width, half_height]
    outline = board.to_world(corners)
    ax.plot(*outline.T, color="0.5", linewidth=1.0, label="board")
    everything.append(outline)
    # The floor around the base, the robot's own reference.
    floor = 0.15 * np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0], [-1, -1, 0]])
    ax.plot(*floor.T, color="0.6", linewidth=1.0, linestyle="--", label="floor z = 0 at the base")
    everything.append(floor)
    ax.scatter([0.0], [0.0], [0.0], color="k", marker="s", s=25)
    ax.set(xlabel="x [m]", ylabel="y [m]", zlabel="z [m]")
    ax.set_box_aspect((1.0, 1.0, 1.0))
    equal_3d(ax, np.vstack(everything))
    ax.view_init(elev=20.0, azim=-60.0)
    ax.legend(loc="upper left", fontsize="small")
    return save(figure, path)
