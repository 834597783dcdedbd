"""``pandapen draw``: an SVG file or a line of text on a board, planned, checked, written."""

from __future__ import annotations

import dataclasses
import json
from typing import Any

import pandapen as pp
from pandapen.io import OutputSet, drawing_table, prepare_output_dir, write_csv
from pandapen.viz import require_viewer
from pandapen_cli.check import feasibility_payload, feasibility_summary
from pandapen_cli.output import Job, fmt, listed

__all__ = ["board_from_options", "run_draw"]


def board_from_options(options: dict[str, Any]) -> tuple[pp.Board, pp.BoardFit | None]:
    """The board of ``--board-points``, or of ``--board-origin/normal/up``."""
    size = options["board_size"]
    if options["board_points"] is not None:
        given = [name for name in ("board_origin", "board_normal", "board_up") if options[name]]
        if given:
            raise pp.InvalidParameterError(
                "--board-points", "with --" + given[0].replace("_", "-"), "one or the other"
            )
        fit = pp.board_from_points(options["board_points"], size)
        return fit.board, fit
    defaults = pp.Board()
    board = pp.Board(
        options["board_origin"] or defaults.origin_in_world,
        options["board_normal"] or defaults.normal_in_world,
        options["board_up"] or defaults.up_in_world,
        size,
    )
    return board, None


def _drawing(options: dict[str, Any]) -> pp.Drawing:
    place = {
        "width_m": options["width"],
        "height_m": options["height"],
        "rotate_deg": options["rotate"],
    }
    if (options["svg"] is None) == (options["text"] is None):
        raise pp.InvalidParameterError(
            "drawing", "both or neither", "an SVG file or --text TEXT, one of them"
        )
    if options["text"] is not None:
        return pp.text_drawing(options["text"], font=options["font"], **place)
    return pp.svg_drawing(options["svg"], **place)


def run_draw(options: dict[str, Any]) -> tuple[Job, bool]:
    """Plan the drawing, check it, write its files unless it is unsafe.

    Returns:
        The job and whether the motion is feasible.
    """
    if options.get("animate") is not None:
        require_viewer()
    for extra in ("animate", "snapshot"):
        if options.get(extra) is not None:
            prepare_output_dir(options[extra].parent)
    board, fit = board_from_options(options)
    drawing = _drawing(options)
    timing = pp.StrokeTiming(
        lift_m=options["lift"],
        pen_speed_m_s=options["pen_speed"],
        travel_speed_m_s=options["travel_speed"],
        rate_hz=options["rate"],
        law=options["timing"],
        speed_factor=options["speed_factor"],
    )
    plan = pp.plan(
        drawing,
        board,
        timing,
        pen_force_N=options["pen_force"],
        start=options["start"],
        free_joint3=options["free_joint3"],
        pen_length_m=options["pen_length"],
        pen_mass_kg=options["pen_mass"],
        geometry=options["geometry"],
        floor_z_m=options["floor_z"],
        robot=options["robot"],
        slowdown_condition=options["slowdown_condition"],
        halt_condition=options["halt_condition"],
    )
    trace, report = plan.trace, plan.feasibility
    torques = report.torques if report.torques is not None else plan.torques
    header, table = drawing_table(trace, torques)
    path = plan.path
    ink = drawing.ink_length_m()
    durations = _durations(plan, board, drawing, timing)
    payload: dict[str, Any] = {
        "source": drawing.source,
        "strokes": [s.tolist() for s in drawing.strokes],
        "stroke_count": len(drawing.strokes),
        "duration_s": path.duration_s,
        "rate_hz": timing.rate_hz,
        "timing": timing.law,
        **durations,
        "ink_length_m": ink,
        "travel_length_m": drawing.travel_length_m(),
        "max_position_error_m": trace.max_position_error_m,
        "max_orientation_error_rad": trace.max_orientation_error_rad,
        "board": {
            "origin": listed(board.origin_in_world),
            "normal": listed(board.normal_in_world),
            "up": listed(board.up_in_world),
            "right": listed(board.right_in_world),
            "size": list(board.size_m),
            "fit_residual_m": None if fit is None else fit.residual_m,
        },
        "pen_force_N": options["pen_force"],
        "q_start": listed(trace.q_rad[0]),
        "start_choice": None if plan.start is None else plan.start.reason,
        "within_joint_limits": not any(v.quantity == "position" for v in report.violations),
        "joint_limit_violations": sorted(
            {v.joint for v in report.violations if v.quantity == "position"}
        ),
        "feasibility": feasibility_payload(report),
        "sample_columns": header,
        "samples": table.tolist(),
    }
    width, height = drawing.size_m
    summary = [
        f"drawing {drawing.source}: {len(drawing.strokes)} strokes, "
        f"{width * 1e3:.1f} x {height * 1e3:.1f} mm, ink {ink:.3f} m, "
        f"pen-up travel {drawing.travel_length_m():.3f} m"
        + (" (SVG fills are not drawn, only outlines)" if options["svg"] is not None else ""),
        f"  board: origin {fmt(board.origin_in_world)} m, normal {fmt(board.normal_in_world, 3)},"
        f" up {fmt(board.up_in_world, 3)}, right {fmt(board.right_in_world, 3)}",
        *_fit_lines(fit),
        f"  {path.samples} samples at {timing.rate_hz:g} Hz, {path.duration_s:.2f} s "
        f"(pen down {path.pen_down.mean():.0%}), lift {timing.lift_m * 1e3:g} mm, "
        f"pen speed {timing.pen_speed_m_s:g} m/s, pen force {options['pen_force']:g} N",
        *_duration_lines(plan, timing, durations),
        *([f"  start: {plan.start.reason}"] if plan.start is not None else []),
        f"  start q  = {fmt(trace.q_rad[0], 3)} rad",
        f"  max error: position {trace.max_position_error_m:.3g} m, "
        f"orientation {trace.max_orientation_error_rad:.3g} rad",
        *feasibility_summary(report),
    ]
    feasible = report.feasible
    if not feasible and not options["allow_infeasible"]:
        summary.append(
            "  nothing written: a trajectory for a robot must hold every limit "
            "(--allow-infeasible writes it anyway)"
        )
        collides = report.collisions is not None and not report.collisions.ok
        if not report.violations and not collides and plan.start is not None:
            summary.append(
                "  every limit holds but the conditioning: the start search found no start "
                f"below the halt band ({report.conditioning.halt_condition:g}); a joint "
                "trajectory played back is not servoed, --halt-condition raises the band"
            )
        payload["files"] = []
        return Job(payload, summary), False
    out = prepare_output_dir(options["out"])
    with OutputSet() as outputs:
        write_csv(outputs.stage(out / "drawing.csv"), header, table)
        metadata = {key: value for key, value in payload.items() if key not in ("samples",)}
        metadata |= {
            "pen_length_m": options["pen_length"],
            "pen_mass_kg": options["pen_mass"],
            "model": options["geometry"],
            "floor_z_m": options["floor_z"],
            "robot": options["robot"],
        }
        outputs.stage(out / "drawing.json").write_text(json.dumps(metadata, indent=2) + "\n")
        if not options["no_plot"]:
            pp.plot_drawing(plan.model, trace, outputs.stage(out / "drawing.png"))
            pp.plot_feasibility(report, outputs.stage(out / "feasibility.png"))
        if options.get("export") == "ros2":
            from pandapen.io.ros2 import joint_trajectory_yaml

            text = joint_trajectory_yaml(plan.model, trace)
            if not feasible:  # written only because --allow-infeasible asked for it
                text = f"# NOT feasible on a real {report.robot}: {report.first_failure}\n" + text
            outputs.stage(out / "drawing.ros2.yaml").write_text(text)
        if options.get("snapshot") is not None:
            pp.plot_snapshot(plan.model, trace, outputs.stage(options["snapshot"]))
        if options.get("animate") is not None:
            pp.animate_trace(plan.model, trace, outputs.stage(options["animate"]))
        files = outputs.commit()
    payload["files"] = [str(f) for f in files]
    summary.append("  wrote " + ", ".join(str(f) for f in files))
    return Job(payload, summary), feasible


def _fit_lines(fit: pp.BoardFit | None) -> list[str]:
    if fit is None:
        return []
    return [
        f"  board fitted to {fit.points} points: residual up to {fit.residual_m:.3g} m "
        f"(rms {fit.rms_residual_m:.3g} m)"
    ]


def _durations(
    plan: pp.Plan, board: pp.Board, drawing: pp.Drawing, timing: pp.StrokeTiming
) -> dict[str, Any]:
    """How long the robot takes: this plan, and the constant-speed plan for comparison."""
    constant = pp.drawing_path(board, drawing, dataclasses.replace(timing, law="constant"))
    optimal = plan.optimal
    used = plan.timing if plan.timing is not None else timing
    return {
        "constant_duration_s": constant.duration_s,
        "speed_factor": used.speed_factor if optimal is not None else None,
        "speed_factor_requested": timing.speed_factor if optimal is not None else None,
        "stroke_duration_s": None if optimal is None else optimal.stroke_duration_s,
        "toppra_stroke_duration_s": None if optimal is None else optimal.toppra_duration_s,
        "travel_duration_s": None if optimal is None else optimal.travel_duration_s,
    }


def _duration_lines(plan: pp.Plan, timing: pp.StrokeTiming, durations: dict[str, Any]) -> list[str]:
    if plan.optimal is None:
        return []
    factor = durations["speed_factor"]
    slowed = "" if factor == timing.speed_factor else f" (slowed from {timing.speed_factor:g})"
    return [
        f"  time-optimal: {plan.path.duration_s:.2f} s against "
        f"{durations['constant_duration_s']:.2f} s at constant pen speed; strokes "
        f"{durations['stroke_duration_s']:.2f} s (TOPP-RA alone "
        f"{durations['toppra_stroke_duration_s']:.2f} s, then smoothed for the jerk), "
        f"pen-up moves {durations['travel_duration_s']:.2f} s (ruckig), speed factor "
        f"{factor:g}{slowed}"
    ]
