"""``pandapen compare``: the same circle on the URDF and on the seed's D-H table."""

from __future__ import annotations

from typing import Any

import numpy as np

import pandapen as pp
from pandapen.io import OutputSet, files_replaced_by
from pandapen.robot import URDF_TO_SEED_SIGNS
from pandapen_cli.output import Job, check_outputs, fmt, listed, replaced_lines

__all__ = ["run_compare"]


def run_compare(options: dict[str, Any]) -> Job:
    """Trace the circle on both geometries, tabulate the differences, write compare.png."""
    out = check_outputs(options, "circle")
    spec = pp.CircleSpec(options["radius"], options["period"], options["steps"], options["timing"])
    c = pp.compare_geometries(
        spec, pen_length_m=options["pen_length"], closed_loop=not options["open_loop"]
    )
    with OutputSet(replaces=files_replaced_by("circle")) as outputs:
        if not options["no_plot"]:
            pp.plot_comparison(c, outputs.stage(out / "compare.png"))
        files = outputs.commit()

    worst = c.max_rounding_sample
    linear, angular = c.jacobian_start_difference[:3], c.jacobian_start_difference[3:]
    payload: dict[str, Any] = {
        "radius": spec.radius_m,
        "period": spec.period_s,
        "steps": spec.steps,
        "timing": spec.timing,
        "joint_convention": "seed (q_seed = signs * q_urdf)",
        "urdf_to_seed_signs": listed(URDF_TO_SEED_SIGNS),
        "start_urdf": listed(c.urdf.circle.start_in_world),
        "start_seed_dh": listed(c.seed_dh.circle.start_in_world),
        "start_offset_m": listed(c.start_offset_m),
        "center_urdf": listed(c.urdf.circle.center_in_world),
        "center_seed_dh": listed(c.seed_dh.circle.center_in_world),
        "max_position_error_urdf_m": c.urdf.max_position_error_m,
        "max_position_error_seed_dh_m": c.seed_dh.max_position_error_m,
        "max_joint_difference_rad": listed(c.max_joint_difference_rad),
        "jacobian_start_urdf": c.jacobian_start_urdf.tolist(),
        "jacobian_start_seed_dh": c.jacobian_start_seed_dh.tolist(),
        "max_jacobian_start_difference": float(np.abs(c.jacobian_start_difference).max()),
        "rounding_offset_start_m": listed(c.rounding_offset_m[0]),
        "rounding_distance_max_m": float(c.rounding_distance_m[worst]),
        "rounding_distance_max_time_s": float(c.urdf.t_s[worst]),
        "rounding_offset_at_max_m": listed(c.rounding_offset_m[worst]),
        "exact_table_max_distance_m": c.max_exact_table_distance_m,
        "files": [str(f) for f in files],
    }
    mm = 1e3
    rows = [
        ("start S [m]", c.urdf.circle.start_in_world, c.seed_dh.circle.start_in_world),
        ("centre [m]", c.urdf.circle.center_in_world, c.seed_dh.circle.center_in_world),
    ]
    summary = [
        "seed D-H table (a3 = -a4 = 0.088 m) vs the Panda's URDF (0.0825 m), "
        f"circle r = {spec.radius_m:g} m in {spec.period_s:g} s, {spec.steps} steps",
        f"  {'':22s}{'URDF (real arm)':28s}{'seed D-H table':28s}seed - URDF",
        *(
            f"  {name:22s}{fmt(a):28s}{fmt(b):28s}{fmt(b - a)} "
            f"({mm * np.linalg.norm(b - a):.2f} mm)"
            for name, a, b in rows
        ),
        f"  {'max tracking error':22s}{f'{c.urdf.max_position_error_m:.2g} m':28s}"
        f"{c.seed_dh.max_position_error_m:.2g} m",
        "  joint trajectories (seed convention), max |q_seed - q_urdf| [rad]:",
        "    " + "  ".join(f"q{j + 1} {v:.2g}" for j, v in enumerate(c.max_joint_difference_rad)),
        "  Jacobian at the start, world axes at the tip, seed joint convention; max |difference|:",
        f"    linear rows {np.abs(linear).max():.4f} m/rad, angular rows "
        f"{np.abs(angular).max():.2g}",
        *_matrices(c.jacobian_start_urdf, c.jacobian_start_seed_dh),
        "  the rounding moves the pen, for the same joint angles, by "
        f"{mm * c.rounding_distance_m[0]:.2f} mm at the start "
        f"({fmt(mm * c.rounding_offset_m[0], 2)} mm)",
        f"    and at most {mm * c.rounding_distance_m[worst]:.2f} mm at "
        f"t = {c.urdf.t_s[worst]:.2f} s ({fmt(mm * c.rounding_offset_m[worst], 2)} mm)",
        f"  with a3 = 0.0825 m the table matches the URDF within "
        f"{c.max_exact_table_distance_m:.1g} m: the rounding is the only difference",
    ]
    if files:
        summary.append("  wrote " + ", ".join(str(f) for f in files))
        summary += replaced_lines(outputs.replaced)
    return Job(payload, summary)


_ROWS = ("vx", "vy", "vz", "wx", "wy", "wz")


def _matrices(urdf: Any, seed: Any) -> list[str]:
    """The two 6x6 Jacobians side by side, one row per line."""
    columns = " ".join(f"{name:>7s}" for name in ("q1", "q2", "q4", "q5", "q6", "q7"))
    lines = [f"    {'URDF':50s}  seed D-H", f"       {columns}     {columns}"]
    for label, row_urdf, row_seed in zip(_ROWS, urdf, seed, strict=True):
        left = " ".join(f"{v + 0.0:+7.4f}" for v in np.round(row_urdf, 4))
        right = " ".join(f"{v + 0.0:+7.4f}" for v in np.round(row_seed, 4))
        lines.append(f"    {label} {left}  {label} {right}")
    return lines
