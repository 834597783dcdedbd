"""What ``pandapen draw`` says: its preview at once, and the lines of a plan's summary."""

from __future__ import annotations

from typing import Any

import numpy as np

import pandapen as pp
from pandapen.planning.approach import READY_POSE_RAD
from pandapen_cli.check import collision_lines
from pandapen_cli.draw_options import board_from_options, drawing_from_options, timing_from_options
from pandapen_cli.output import Job, counted

__all__ = [
    "conditioning_only",
    "duration_lines",
    "fit_lines",
    "hatching_lines",
    "hop_heights",
    "move_lines",
    "pause_lines",
    "preview_job",
    "touch_lines",
]


def pause_lines(pauses: list[dict[str, Any]]) -> list[str]:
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


def hop_heights(timing: pp.StrokeTiming) -> str:
    """How high the hops rise, where they are sized to their jumps (--hop)."""
    from pandapen.path.hops import hop_height_m

    if timing.hop_m <= 0.0:
        return ""
    least = hop_height_m(0.0, timing.lift_m, timing.touch_band_m, timing.hop_m) * 1e3
    return f" (hops {least:g} mm and up, with their jumps)"


def hatching_lines(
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


def preview_job(options: dict[str, Any]) -> Job:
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
        *hatching_lines(options, drawing, board, timing),
    ]
    return Job(payload, summary, list(drawing.notes))


def conditioning_only(plan: pp.Plan) -> list[str]:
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


def fit_lines(fit: pp.BoardFit | None) -> list[str]:
    """How well a board fitted to points fits them (nothing for a typed board)."""
    if fit is None:
        return []
    return [
        f"  board fitted to {fit.points} points: residual up to {fit.residual_m:.3g} m "
        f"(rms {fit.rms_residual_m:.3g} m); the plate spans them, the drawing is centred on "
        "their bounding rectangle"
    ]


def move_lines(plan: pp.Plan) -> list[str]:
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


def touch_lines(metadata: dict[str, Any]) -> list[str]:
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


def duration_lines(plan: pp.Plan, metadata: dict[str, Any]) -> list[str]:
    """A time-optimal plan's time against constant pen speed, and what binds."""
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
