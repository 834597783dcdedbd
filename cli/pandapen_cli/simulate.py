"""``pandapen simulate``: replay a drawing in MuJoCo and measure the pen's force."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import numpy as np

import pandapen as pp
from pandapen.io import OutputSet, sample_table_name, write_csv
from pandapen_cli.output import Job

__all__ = ["run_simulate"]


def _misplaced_lines(options: dict[str, Any], law: bool, s: Any, other: Any) -> list[str]:
    """The board's error, the ink in its plane, and the replay with(out) the force law."""
    if other is None:
        return []

    def said(x: Any) -> str:
        return (
            f"median {x.force_median_N:.2f} N, in contact {x.drawing_contact_share:.1%}, off "
            f"the board {x.travel_free_share:.1%} of the travel, ink at most "
            f"{x.ink_in_plane_max_m * 1e3:.2f} mm off in the board's plane"
        )

    return [
        f"  the real board {options['board_offset']:+g} mm along the normal, tilted "
        f"{options['board_tilt_error']:+g} deg from the planned one",
        f"  {'with' if law else 'without'} the pen-force law: {said(s)}",
        f"  {'without' if law else 'with'} it: {said(other)}",
    ]


def run_simulate(options: dict[str, Any]) -> Job:
    """Replay OUT_DIR's drawing, write simulated.csv and simulated.png, summarise."""
    from pandapen.io import board_from_metadata, read_drawing_folder, touch_speed_of
    from pandapen.run import SimulationSettings, contact_summary, simulate
    from pandapen.run.pen_force import PenForceLaw, misplaced_board
    from pandapen.viz import plot_simulation
    from pandapen_cli.progress import shown, stage_progress

    folder = options["out_dir"]
    metadata, header, table = read_drawing_folder(folder)
    board = board_from_metadata(metadata.get("board"))
    if board is None:
        raise pp.InvalidParameterError("OUT_DIR", str(folder), "a drawing folder with its board")
    model = pp.load_model(
        metadata["pen_length_m"],
        metadata["pen_mass_kg"],
        {},
        metadata["model"],
        robot=str(metadata.get("robot", "panda")),
    )
    column = {name: i for i, name in enumerate(header)}
    q = table[:, [column[f"q{j}"] for j in range(1, 8)]]
    t = table[:, column["t"]]
    dt = float((t[-1] - t[0]) / max(len(t) - 1, 1))
    contact = table[:, column["contact"]]
    force = float(metadata["pen_force_N"])
    wrench = np.zeros((len(q), 6))
    wrench[:, :3] = (contact * force)[:, None] * board.normal_in_world
    settings = SimulationSettings(
        friction=options["friction"],
        normal_feedback=options["normal_feedback"],
        pen_spring_N_m=options["pen_spring"],
        pen_travel_m=options["pen_travel"] * 1e-3,
    )
    real = misplaced_board(board, options["board_offset"] * 1e-3, options["board_tilt_error"])
    if options.get("board_file") is not None:
        from pandapen.io import board_difference, read_board_file

        real = read_board_file(options["board_file"]).board
        offset, tilt = board_difference(board, real)
        options = {**options, "board_offset": offset * 1e3, "board_tilt_error": tilt}
    misplaced = real is not board
    law = options["force_law"] if options["force_law"] is not None else misplaced
    planned_tip = table[:, [column["x"], column["y"], column["z"]]]

    report = stage_progress(shown(options["as_json"]))
    # The law searches for a board further than planned at the plan's own touch speed.
    pen_law = PenForceLaw.for_plan(touch_speed_of(metadata))

    def run(with_law: bool) -> Any:
        stage = "simulating" + (" with the pen-force law" if with_law else "")
        result = simulate(
            model, q, dt, wrench, board, floor_z_m=metadata["floor_z_m"], settings=settings,
            real_board=real, law=pen_law if with_law else None,
            progress=None if report is None else lambda k, n: report(stage, k, n),
        )  # fmt: skip
        band = float(metadata.get("touch_band_m") or 0.0)
        return result, contact_summary(result, q, planned_tip, contact, force, board, band)

    result, summary_data = run(law)
    other = run(not law)[1] if misplaced else None
    simulated = np.column_stack(
        [result.t_s, result.q_rad, result.pen_tip_in_world, result.contact_force_N]
    )
    columns = ["t", *[f"q{j}" for j in range(1, 8)], "x", "y", "z", "contact_force_N"]
    with OutputSet() as outputs:
        write_csv(outputs.stage(folder / "simulated.csv"), columns, simulated)
        if not options["no_plot"]:
            plot_simulation(
                result, contact * force, planned_tip, outputs.stage(folder / "simulated.png")
            )
        files = outputs.commit()
    s = summary_data
    why = [
        "the contact is stiff (solref 2 ms) and frictionless, stepped at "
        f"{settings.timestep_s * 1e3:g} ms: the pen sinks in by micrometres",
        "the joint feedback holds the pen's place on the board but "
        + ("also pushes along the normal" if settings.normal_feedback else "not its depth")
        + ": the push is the feed-forward's",
        "the feed-forward's inertial part comes from finite differences of the plan: where the "
        "pen brakes or turns fast its error shows as force",
    ]
    payload = {
        **asdict(s),
        "force_law": law,
        "pen_spring_N_m": options["pen_spring"],
        "board_offset_mm": options["board_offset"],
        "board_tilt_error_deg": options["board_tilt_error"],
        "with_the_other": None if other is None else asdict(other),
        "settings": asdict(settings),
        "why_the_force_differs": why,
        "files": [str(f) for f in files],
    }
    lines = [
        f"MuJoCo replay of {folder / sample_table_name(metadata)}: {len(q)} samples at "
        f"{1 / dt:g} Hz",
        f"  pen force while drawing: median {s.force_median_N:.3f} N, min {s.force_min_N:.3f} N, "
        f"max {s.force_max_N:.3f} N (planned {s.planned_force_N:g} N); the whole replay's peak "
        f"{s.force_peak_N:.3f} N (landings included)",
        f"  in contact {s.drawing_contact_share:.1%} of the drawing time; off the board "
        f"{s.travel_free_share:.1%} of the travel time",
        f"  pen tip at most {s.max_tip_deviation_m * 1e3:.3f} mm from the plan; joints at most "
        f"{s.max_joint_deviation_rad:.2g} rad",
        *_misplaced_lines(options, law, s, other),
        "  why the force differs from the plan's:",
        *(f"    - {reason}" for reason in why),
        "  wrote " + ", ".join(str(f) for f in files),
    ]
    return Job(payload, lines)
