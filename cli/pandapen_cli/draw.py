"""``pandapen draw``: an SVG file or a line of text on a board, planned, checked, written."""

from __future__ import annotations

from typing import Any

import pandapen as pp
from pandapen.io import (
    OutputSet,
    drawing_metadata,
    files_replaced_by,
    stage_drawing_folder,
)
from pandapen.io.sample_table import table_format
from pandapen_cli.advice import what_helps
from pandapen_cli.check import feasibility_summary
from pandapen_cli.draw_options import (
    board_from_options,
    drawing_from_options,
    plan_from_options,
    plan_options,
    timing_from_options,
)
from pandapen_cli.draw_report import (
    conditioning_only,
    duration_lines,
    fit_lines,
    hatching_lines,
    hop_heights,
    move_lines,
    pause_lines,
    preview_job,
    touch_lines,
)
from pandapen_cli.output import Job, check_outputs, counted, fmt, replaced_lines

__all__ = ["run_draw"]


def run_draw(options: dict[str, Any]) -> tuple[Job, bool]:
    """Plan the drawing and its moves, check them, write the files unless it is unsafe.

    Returns:
        The job and whether the motion is feasible.
    """
    if options.get("preview"):
        return preview_job(options), True
    out = check_outputs(options, "drawing")
    table = table_format(options.get("table", "auto"))  # refused before minutes of planning
    from pandapen_cli.progress import Progress, shown

    stages = [*pp.PLAN_STAGES, "the checks"]
    now = [stages[0]]
    steps = Progress(len(stages), "  planning", shown(options["as_json"]), lambda: now[0])

    def begun(stage: str) -> None:
        now[0] = stage
        steps.to(stages.index(stage))

    try:
        plan, fit = plan_from_options(options, begun)
    except (pp.InfeasibleError, pp.TrackingError) as error:
        # The path cannot be followed from any start (or from the one chosen): a refusal,
        # with what helps, not a failure of the program.
        steps.close()
        job = _refusal(str(error))
        board, _ = board_from_options(options)
        _add_nearby(job, options, drawing_from_options(options), board)
        return job, False
    begun("the checks")
    plan.feasibility  # noqa: B018 (checked here, while the bar shows)
    steps.to(len(stages))
    steps.close()
    drawing, board, timing = plan.drawing, plan.board, plan.timing
    if drawing is None or timing is None:
        raise pp.InvalidParameterError("plan", "the circle's", "a drawing's plan")
    trace, report, path = plan.trace, plan.feasibility, plan.path
    metadata = drawing_metadata(plan, fit_residual_m=None if fit is None else fit.residual_m)
    ink = drawing.ink_length_m()
    width, height = drawing.size_m
    summary = [
        f"drawing {drawing.source}: {counted(len(drawing.strokes), 'stroke')}, "
        f"{width * 1e3:.1f} x {height * 1e3:.1f} mm, ink {ink:.3f} m, "
        f"pen-up travel {drawing.travel_length_m():.3f} m",
        f"  board: origin {fmt(board.origin_in_world)} m, normal {fmt(board.normal_in_world, 3)},"
        f" up {fmt(board.up_in_world, 3)}, right {fmt(board.right_in_world, 3)}, "
        f"{board.size_m[0] * 1e3:.0f} x {board.size_m[1] * 1e3:.0f} mm",
        *fit_lines(fit),
        f"  {path.samples} samples at {timing.rate_hz:g} Hz, {path.duration_s:.2f} s "
        f"(pen down {path.pen_down.mean():.0%}), lift {timing.lift_m * 1e3:g} mm"
        f"{hop_heights(timing)}, "
        f"pen speed {timing.pen_speed_m_s:g} m/s, pen force {options['pen_force']:g} N",
        *duration_lines(plan, metadata),
        *touch_lines(metadata),
        *hatching_lines(options, drawing, board, timing),
        *pause_lines(metadata["pauses"]),
        *([f"  start: {plan.start.reason}"] if plan.start is not None else []),
        f"  start q  = {fmt(trace.q_rad[0], 3)} rad",
        f"  max error: position {trace.max_position_error_m:.3g} m, "
        f"orientation {trace.max_orientation_error_rad:.3g} rad",
        *feasibility_summary(report, verdict=not plan.moves),
        *move_lines(plan),
    ]
    warnings = list(drawing.notes)
    feasible = plan.feasible
    payload: dict[str, Any] = dict(metadata)
    if not feasible and not options["allow_infeasible"]:
        summary += [
            f"  nothing written: {plan.first_failure}",
            f"  what helps: {what_helps(plan)}",
            *conditioning_only(plan),
            "  (a trajectory for a robot must hold every limit; --allow-infeasible writes it "
            "anyway)",
        ]
        payload["files"] = []
        job = Job(payload, summary, warnings)
        _add_nearby(job, options, drawing, board)
        return job, False
    with OutputSet(replaces=files_replaced_by("drawing")) as outputs:
        header, samples = stage_drawing_folder(plan, outputs, out, metadata=metadata, table=table)
        if not options["no_plot"]:
            pp.plot_drawing(plan.model, trace, outputs.stage(out / "drawing.png"))
            pp.plot_feasibility(report, outputs.stage(out / "feasibility.png"))
        if options.get("export") == "ros2":
            from pandapen.io import joint_trajectory_yaml

            text = joint_trajectory_yaml(plan.model, trace)
            if not feasible:  # written only because --allow-infeasible asked for it
                text = f"# NOT feasible on a real {report.robot}: {plan.first_failure}\n" + text
            outputs.stage(out / "drawing.ros2.yaml").write_text(text)
        if options.get("snapshot") is not None:
            pp.plot_snapshot(plan.model, trace, outputs.stage(options["snapshot"]))
        if options.get("animate") is not None:
            pp.animate_trace(plan.model, trace, outputs.stage(options["animate"]))
        files = outputs.commit()
    payload |= {
        "sample_columns": header,
        # Only --json prints them: as Python numbers they take ten times their array's memory.
        **({"samples": samples.tolist()} if options.get("as_json") else {}),
        "files": [str(f) for f in files],
        "replaced": [str(f) for f in outputs.replaced],
    }
    summary.append("  wrote " + ", ".join(str(f) for f in files))
    summary += replaced_lines(outputs.replaced)
    return Job(payload, summary, warnings), feasible


def _add_nearby(job: Job, options: dict[str, Any], drawing: pp.Drawing, board: pp.Board) -> None:
    """Name the smallest change of the board that works (planned), or say none nearby does."""
    from pandapen_cli.output import board_arguments

    change = pp.nearest_board(
        drawing, board, timing_from_options(options), max_plans=NEARBY_PLANS,
        start="auto", **plan_options(options),
    )  # fmt: skip
    if change is None:
        job.summary.append(
            "  nothing near this board works (moves up to 0.15 m, tilts up to 90 deg, "
            f"{NEARBY_PLANS} planned): pandapen place maps where the drawing goes"
        )
        job.payload["nearby"] = None
        return
    arguments = board_arguments(change.board)
    job.summary.append(
        f"  what works nearby (planned): {change.description}; draw it with {arguments}"
    )
    job.payload["nearby"] = {"change": change.description, "draw_arguments": arguments}


NEARBY_PLANS = 3
"""A refusal plans at most this many changes of the board fully."""


def _refusal(reason: str) -> Job:
    """A drawing no start can follow: the same shape as any refusal, nothing written."""
    payload = {"feasible": False, "first_failure": reason, "files": []}
    summary = [
        f"NOT feasible: {reason}",
        "  nothing written: no start follows the whole drawing within the limits, so there "
        "is no trajectory to write (--allow-infeasible cannot write one either)",
        "  what helps: the board nearer the middle of the arm's reach (nearer, higher, or "
        "tilted to face the arm), or a smaller drawing",
    ]
    return Job(payload, summary)
