"""``pandapen place``: the placement map of a region of boards, and the best as ``draw`` options."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pandapen as pp
from pandapen.io.outputs import OutputSet, prepare_output_dir
from pandapen_cli.draw_options import drawing_from_options, plan_options, timing_from_options
from pandapen_cli.output import Job, board_arguments
from pandapen_cli.progress import shown, stage_progress

__all__ = ["run_place"]

HEADER = [
    "index", "x", "y", "z", "tilt_deg", "nx", "ny", "nz", "ux", "uy", "uz",
    "screened", "traced", "planned", "feasible", "first_limit", "worst_margin_rad",
    "duration_s", "reason",
]  # fmt: skip


def run_place(options: dict[str, Any]) -> Job:
    """Screen and plan the region's boards, write place.csv and place.png."""
    drawing = drawing_from_options(options)
    located = None
    if options.get("board_file") is not None:
        from pandapen.io import read_board_file

        located = read_board_file(options["board_file"])
    region = pp.PlacementRegion(
        kind=options["kind"],
        x_m=options["x"],
        y_m=options["y"],
        z_m=options["z"],
        step_m=options["step"],
        tilt_deg=options["tilt"],
        tilt_step_deg=options["tilt_step"],
        size_m=options["board_size"] or (0.6, 0.4),
        on_board=None if located is None else located.board,
    )
    plan = plan_options(options)
    progress = stage_progress(shown(options["as_json"]))
    table = pp.place(
        drawing, region, timing_from_options(options), full=options["full"],
        jobs=options["jobs"], scheduler=options["scheduler"], progress=progress, **plan,
    )  # fmt: skip
    out: Path = prepare_output_dir(options["out"])
    rows = []
    for row in table.rows:
        c, b = row.candidate, row.candidate.board
        rows.append(
            [c.index, *c.origin_in_world, c.tilt_deg, *b.normal_in_world, *b.up_in_world,
             int(row.screened), int(row.traced), int(row.planned),
             "" if row.feasible is None else int(row.feasible), row.first_limit or "",
             "" if not math.isfinite(row.worst_margin_rad) else f"{row.worst_margin_rad:.4f}",
             "" if row.duration_s is None else f"{row.duration_s:.2f}",
             row.reason.replace(",", ";").replace("\n", " ")]
        )  # fmt: skip
    with OutputSet() as outputs:
        _write_table(outputs.stage(out / "place.csv"), rows)
        if not options["no_plot"]:
            pp.plot_placement(table, outputs.stage(out / "place.png"))
        files = outputs.commit()
    best = table.best
    arguments = "" if best is None else board_arguments(best.candidate.board)
    if best is not None and located is not None:
        # The same plane as the file's: check and execute --board FILE accept the plan.
        width, height = best.candidate.board.size_m
        arguments += (
            f" --board-size {width:.4g},{height:.4g} --touch-band {located.uncertainty_m * 1e3:g}"
        )
    screened = sum(1 for r in table.rows if r.screened)
    feasible = sum(1 for r in table.rows if r.feasible)
    boards = (
        f"{len(table.rows)} {region.kind} boards"
        if located is None
        else f"{len(table.rows)} places on the board of {options['board_file']}"
    )
    summary = [
        f"place {drawing.source}: {boards}, {screened} where the pen reaches the drawing, "
        f"the best {table.planned} planned fully, {feasible} hold every limit",
    ]
    if best is None:
        summary.append(
            "  no board in the region holds every limit: a larger region, other tilts "
            "(--tilt), or a smaller drawing"
        )
    else:
        summary += [
            f"  best: origin {_xyz(best.candidate.origin_in_world)} m, tilt "
            f"{best.candidate.tilt_deg:g} deg; margin {best.worst_margin_rad:.3f} rad to the "
            f"position limits, the drawing takes {best.duration_s:.1f} s",
            f"  draw it with: {arguments}",
        ]
    summary.append("  wrote " + ", ".join(str(f) for f in files))
    payload = {
        "candidates": len(table.rows),
        "screened": screened,
        "planned": table.planned,
        "feasible": feasible,
        "best": None
        if best is None
        else {
            "origin": list(best.candidate.origin_in_world),
            "tilt_deg": best.candidate.tilt_deg,
            "normal": best.candidate.board.normal_in_world.tolist(),
            "up": best.candidate.board.up_in_world.tolist(),
            "worst_margin_rad": best.worst_margin_rad,
            "duration_s": best.duration_s,
            "draw_arguments": arguments,
        },
        "files": [str(f) for f in files],
    }
    return Job(payload, summary)


def _write_table(path: Path, rows: list[list[Any]]) -> None:
    import csv

    with path.open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(HEADER)
        for row in rows:
            writer.writerow([f"{v:.6g}" if isinstance(v, float) else v for v in row])


def _xyz(values: tuple[float, float, float]) -> str:
    return "(" + ", ".join(f"{round(v, 3) + 0.0:.3f}" for v in values) + ")"  # no -0.000
