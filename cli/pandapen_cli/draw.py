"""``pandapen draw``: an SVG file or a line of text on a board, planned, checked, written."""

from __future__ import annotations

from typing import Any

import numpy as np

import pandapen as pp
from pandapen.io import (
    OutputSet,
    drawing_metadata,
    files_replaced_by,
    stage_drawing_folder,
)
from pandapen.io.sample_table import table_format
from pandapen.planning.approach import READY_POSE_RAD
from pandapen_cli.advice import what_helps
from pandapen_cli.check import collision_lines, feasibility_summary
from pandapen_cli.draw_options import (
    board_from_options,
    drawing_from_options,
    plan_from_options,
    plan_options,
    timing_from_options,
)
from pandapen_cli.output import Job, check_outputs, counted, fmt, replaced_lines

__all__ = ["run_draw"]


def _pause_lines(pauses: list[dict[str, Any]]) -> list[str]:
    """The drawing's pauses, each where the plan rests for it (execute waits there)."""
    if not pauses:
        return []
    lines = [
        f"  pauses: {len(pauses)}, the pen resting up at the lift height above the next "
        "stroke's start (execute waits there)"
    ]
    for pause in pauses:
        lines.append(f"    before stroke {pause['before_stroke']}: {pause['text']}")
    return lines


def _hops(timing: pp.StrokeTiming) -> str:
    """How high the hops rise, where they are sized to their jumps (--hop)."""
    from pandapen.path.segments import hop_height_m

    if timing.hop_m <= 0.0:
        return ""
    least = hop_height_m(0.0, timing.lift_m, timing.touch_band_m, timing.hop_m) * 1e3
    return f" (hops {least:g} mm and up, with their jumps)"


def run_draw(options: dict[str, Any]) -> tuple[Job, bool]:
    """Plan the drawing and its moves, check them, write the files unless it is unsafe.

    Returns:
        The job and whether the motion is feasible.
    """
    if options.get("preview"):
        return _preview(options), True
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
        *_fit_lines(fit),
        f"  {path.samples} samples at {timing.rate_hz:g} Hz, {path.duration_s:.2f} s "
        f"(pen down {path.pen_down.mean():.0%}), lift {timing.lift_m * 1e3:g} mm"
        f"{_hops(timing)}, "
        f"pen speed {timing.pen_speed_m_s:g} m/s, pen force {options['pen_force']:g} N",
        *_duration_lines(plan, metadata),
        *_touch_lines(metadata),
        *_hatching_lines(options, drawing, board, timing),
        *_pause_lines(metadata["pauses"]),
        *([f"  start: {plan.start.reason}"] if plan.start is not None else []),
        f"  start q  = {fmt(trace.q_rad[0], 3)} rad",
        f"  max error: position {trace.max_position_error_m:.3g} m, "
        f"orientation {trace.max_orientation_error_rad:.3g} rad",
        *feasibility_summary(report, verdict=not plan.moves),
        *_move_lines(plan),
    ]
    warnings = list(drawing.notes)
    feasible = plan.feasible
    payload: dict[str, Any] = dict(metadata)
    if not feasible and not options["allow_infeasible"]:
        summary += [
            f"  nothing written: {plan.first_failure}",
            f"  what helps: {what_helps(plan)}",
            *_conditioning_only(plan),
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


def _hatching_lines(
    options: dict[str, Any], drawing: pp.Drawing, board: pp.Board, timing: pp.StrokeTiming
) -> list[str]:
    """What hatching an SVG's fills adds: its ink, and its time at constant pen speed."""
    if options.get("svg") is None or not any("hatched every" in n for n in drawing.notes):
        return []
    bare = drawing_from_options({**options, "fills": "outline"})
    force = options["pen_force"]
    with_s = pp.estimate_duration(board, drawing, timing, pen_force_N=force).duration_s
    without_s = pp.estimate_duration(board, bare, timing, pen_force_N=force).duration_s
    return [
        f"  the hatching adds {drawing.ink_length_m() - bare.ink_length_m():.2f} m of ink "
        f"and about {with_s - without_s:.1f} s at constant pen speed (the fills' outlines "
        f"alone: {without_s:.1f} s)"
    ]


def _preview(options: dict[str, Any]) -> Job:
    """The drawing and its time at constant speed, at once: nothing planned, nothing written."""
    board, _ = board_from_options(options)
    drawing = drawing_from_options(options)
    timing = timing_from_options(options)
    estimate = pp.estimate_duration(board, drawing, timing, pen_force_N=options["pen_force"])
    width, height = drawing.size_m
    payload = {
        "preview": True,
        "strokes": len(drawing.strokes),
        "size_m": [width, height],
        "ink_m": drawing.ink_length_m(),
        "travel_m": drawing.travel_length_m(),
        "estimated_duration_s": estimate.duration_s,
        "estimated_pen_down_s": estimate.pen_down_s,
        "notes": list(drawing.notes),
    }
    summary = [
        f"preview of {drawing.source} (nothing planned, nothing written): "
        f"{counted(len(drawing.strokes), 'stroke')}, {width * 1e3:.1f} x {height * 1e3:.1f} mm, "
        f"ink {drawing.ink_length_m():.3f} m, pen-up travel {drawing.travel_length_m():.3f} m",
        f"  about {estimate.duration_s:.1f} s at constant pen speed "
        f"({timing.pen_speed_m_s:g} m/s; pen down {estimate.pen_down_s:.1f} s, lowering, "
        f"lifts and hops {estimate.pen_up_s:.1f} s): a plan takes this long, or longer where "
        "the arm's joints need it slower",
        *_hatching_lines(options, drawing, board, timing),
    ]
    return Job(payload, summary, list(drawing.notes))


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


def _conditioning_only(plan: pp.Plan) -> list[str]:
    """When only the conditioning fails, say so: the band is a servo controller's notion."""
    report = plan.feasibility
    collides = report.collisions is not None and not report.collisions.ok
    moves_ok = all(move.feasible for move in plan.moves)
    if report.violations or collides or not moves_ok or report.feasible or plan.start is None:
        return []
    return [
        "  every limit holds but the conditioning: the start search found no start below "
        f"the halt band ({report.conditioning.halt_condition:g}); a joint trajectory played "
        "back is not servoed, --halt-condition raises the band"
    ]


def _fit_lines(fit: pp.BoardFit | None) -> list[str]:
    if fit is None:
        return []
    return [
        f"  board fitted to {fit.points} points: residual up to {fit.residual_m:.3g} m "
        f"(rms {fit.rms_residual_m:.3g} m); the plate spans them, the drawing is centred on "
        "their bounding rectangle"
    ]


def _move_lines(plan: pp.Plan) -> list[str]:
    """The approach and retreat for a human: how long, how close, what fails."""
    lines = []
    for move in plan.moves:
        at_rest = move.q_rad[0] if move.name == "approach" else move.q_rad[-1]
        ready = np.allclose(at_rest, READY_POSE_RAD, atol=1e-9)
        rest = "the rest pose" if ready else "the --from configuration"
        verb = f"from {rest} to" if move.name == "approach" else "from the drawing's end to"
        where = (
            f"{move.via_height_m * 1e3:.0f} mm above the "
            + ("first" if move.name == "approach" else "last")
            + " stroke along the board's normal"
        )
        verdict = "every limit holds" if move.feasible else f"NOT feasible: {move.first_failure}"
        lines.append(
            f"  {move.name}: {move.duration_s:.2f} s, {verb} {where}"
            + (f" and back to {rest}" if move.name == "retreat" else "")
            + f"; {verdict}"
        )
        lines += [
            "  " + line
            for line in collision_lines(move.report.collisions)
            if not line.lstrip().startswith("COLLISION")
        ]
    if plan.moves:
        lines.append(
            f"  FEASIBLE on a real {plan.feasibility.robot}: the drawing and the moves to and "
            "from it hold every limit"
            if plan.feasible
            else f"  NOT feasible on a real {plan.feasibility.robot}; first: {plan.first_failure}"
        )
    return lines


def _touch_lines(metadata: dict[str, Any]) -> list[str]:
    """What the soft landing costs."""
    if not metadata.get("touch_downs"):
        return []
    spent = metadata["touch_down_s"] + metadata["touch_search_s"]
    return [
        f"  soft landing: {counted(metadata['touch_downs'], 'touch-down')} over "
        f"{metadata['touch_band_m'] * 1e3:g} mm at {metadata['touch_speed_m_s'] * 1e3:g} mm/s "
        f"({metadata['touch_down_s']:.2f} s) and a {metadata['touch_search_s']:.2f} s search at "
        f"the first stroke: {spent:.2f} s of {metadata['duration_s']:.2f} s (--touch-band 0 for "
        "none; about 1 mm on a located board)"
    ]


def _duration_lines(plan: pp.Plan, metadata: dict[str, Any]) -> list[str]:
    if plan.optimal is None:
        return []
    requested = plan.requested or plan.timing
    factor = metadata["speed_factor"]
    if requested is None:
        return []
    slowed = (
        "" if factor == requested.speed_factor else f" (slowed from {requested.speed_factor:g})"
    )
    lines = [
        f"  time-optimal: {plan.path.duration_s:.2f} s against "
        f"{metadata['constant_duration_s']:.2f} s at constant pen speed; strokes "
        f"{metadata['stroke_duration_s']:.2f} s (TOPP-RA alone "
        f"{metadata['toppra_stroke_duration_s']:.2f} s, then smoothed for the jerk), "
        f"pen-up moves {metadata['travel_duration_s']:.2f} s, speed factor "
        f"{factor:g}{slowed}"
    ]
    if plan.binding is not None and plan.binding.moving_s > 0.0:
        lines.append(f"  what binds while moving: {plan.binding.describe()}")
    return lines
