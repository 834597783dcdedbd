"""``pandapen check``: could a real Panda draw this circle? The feasibility report."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandapen as pp
from pandapen.io import OutputSet, feasibility_payload, files_replaced_by
from pandapen_cli.output import Job, check_outputs, listed, replaced_lines

__all__ = ["collision_lines", "feasibility_summary", "run_check", "run_check_folder"]


def _time(value: float | None) -> str:
    return "never" if value is None else f"t = {value:.3f} s"


def collision_lines(report: pp.CollisionReport | None) -> list[str]:
    """The clearances for a human: the closest approach of each kind, the first hit."""
    if report is None:
        return []
    parts = [
        f"{c.kind} {c.distance_m * 1e3:.1f} mm ({c.pair[0]} / {c.pair[1]}, t = {c.time_s:.3f} s)"
        for c in report.clearances
    ]
    lines = [f"  clearances ({report.checked_samples} samples checked): " + "; ".join(parts)]
    if report.first_collision is not None:
        hit = report.first_collision
        lines.append(f"  COLLISION ({hit.kind}): {hit.describe()}")
    return lines


def feasibility_summary(report: pp.FeasibilityReport, *, verdict: bool = True) -> list[str]:
    """The per-joint table, the conditioning and the verdict, for a human.

    ``verdict=False``: the last line speaks of this motion only (a drawing whose moves to
    and from it are judged with it).
    """
    first: dict[tuple[str, str], float] = {
        (v.joint, v.quantity): v.first_time_s for v in report.violations
    }

    def cell(used: float, limit: float, joint: str, quantity: str) -> str:
        mark = "!" if (joint, quantity) in first else " "
        return f"{used:9.3g}/{limit:<6g}{mark}"

    heads = ("|qd| [rad/s]", "|qdd| [rad/s^2]", "|jerk| [rad/s^3]", "|tau| [Nm]")
    lines = [
        f"  {'':5s} {'position used [rad]':21s} {'limits [rad]':18s} "
        + " ".join(f"{head:^17s}" for head in heads)
        + " first broken [s]",
        f"  {'joint':5s} {'':21s} {'':18s} " + " ".join(f"{'peak/limit':^17s}" for _ in heads),
    ]
    for u in report.joints:
        times = [
            f"{quantity} {first[(u.joint, quantity)]:.3f}"
            for quantity in (
                "position",
                "velocity",
                "acceleration",
                "jerk",
                "effort",
                "effort rate",
            )
            if (u.joint, quantity) in first
        ]
        position_mark = "!" if (u.joint, "position") in first else " "
        tau = (
            "        -        "
            if u.tau_peak_Nm != u.tau_peak_Nm
            else cell(u.tau_peak_Nm, u.tau_limit_Nm, u.joint, "effort")
        )
        lines.append(
            f"  {u.joint:5s} {u.q_min_rad:+8.4f} .. {u.q_max_rad:+8.4f}{position_mark}"
            f" [{u.q_lower_rad:+.4f}, {u.q_upper_rad:+.4f}]"
            f" {cell(u.qd_peak_rad_s, u.qd_limit_rad_s, u.joint, 'velocity')}"
            f" {cell(u.qdd_peak_rad_s2, u.qdd_limit_rad_s2, u.joint, 'acceleration')}"
            f" {cell(u.jerk_peak_rad_s3, u.jerk_limit_rad_s3, u.joint, 'jerk')}"
            f" {tau} {', '.join(times) or '-'}"
        )
    if report.robot == "FR3":
        fraction, joint, time_s = report.peak_velocity_fraction
        lines.append(
            "  velocity against the FR3's limits at each position (lower near the position "
            f"limits): at most {fraction:.0%} of the limit ({joint}, t = {time_s:.3f} s)"
        )
    c = report.conditioning
    lines += [
        f"  Jacobian: condition number up to {c.condition_max:.3g} at t = "
        f"{c.condition_max_time_s:.3f} s, where the smallest singular value is "
        f"{c.sigma_at_condition_max:.4g}"
        + (
            " (the least along the path)"
            if c.sigma_min_time_s == c.condition_max_time_s
            else f" (least along the path: {c.sigma_min:.4g}, at t = {c.sigma_min_time_s:.3f} s)"
        ),
        f"    slow-down band from {c.slowdown_condition:g}: first {_time(c.first_slowdown_time_s)};"
        f" halt at {c.halt_condition:g}: first {_time(c.first_halt_time_s)}",
    ]
    if report.torques is not None:
        lines.append(
            "  inertial torques M q'' + C q' (left out by the quasi-static model): up to "
            f"{report.torques.max_dynamic_torque_Nm:.3g} Nm"
        )
    lines += collision_lines(report.collisions)
    if not verdict:
        lines.append(
            "  the drawing holds every limit"
            if report.feasible
            else f"  the drawing is NOT feasible; first: {report.first_failure}"
        )
        return lines
    lines.append(
        f"  FEASIBLE on a real {report.robot}: every limit holds"
        if report.feasible
        else f"  NOT feasible on a real {report.robot}; first: {report.first_failure}"
    )
    return lines


def run_check(model: pp.PenModel, trace: pp.Trace, options: dict[str, Any]) -> Job:
    """Check a trace against every limit; write feasibility.png when ``--out`` is given."""
    wrench = pp.Wrench(options["force"], options["moment"])
    report = pp.check_feasibility(
        model,
        trace,
        wrench,
        slowdown_condition=options["slowdown_condition"],
        halt_condition=options["halt_condition"],
        floor_z_m=options["floor_z"],
    )
    files: list[Path] = []
    if options["out"] is not None:
        out = check_outputs(options, "circle")
        with OutputSet(replaces=files_replaced_by("circle")) as outputs:
            if not options["no_plot"]:
                pp.plot_feasibility(report, outputs.stage(out / "feasibility.png"))
            files = outputs.commit()
    spec = trace.circle.spec
    payload = {
        "model": model.geometry,
        "robot": model.robot,
        "radius": spec.radius_m,
        "period": spec.period_s,
        "steps": spec.steps,
        "timing": spec.timing,
        "start": listed(trace.circle.start_in_world),
        "q_start": listed(trace.q_rad[0]),
        "force": listed(wrench.force_in_world_N),
        "moment": listed(wrench.moment_in_world_Nm),
        **feasibility_payload(report),
        "files": [str(f) for f in files],
    }
    summary = [
        f"feasibility of the circle r = {spec.radius_m:g} m in {spec.period_s:g} s "
        f"({spec.timing} timing, {model.geometry} model), from q = "
        f"{', '.join(f'{v:+.3f}' for v in trace.q_rad[0])}",
        *feasibility_summary(report),
    ]
    if files:
        summary.append("  wrote " + ", ".join(str(f) for f in files))
        summary += replaced_lines(outputs.replaced)
    return Job(payload, summary)


def run_check_folder(folder: Path, robot_given: str | None, board_file: Path | None = None) -> Job:
    """A drawing folder against the arm's limits, as ``execute`` checks it before it connects.

    ``robot_given``: the arm to check for (the drawing's when None); ``board_file``: a
    board file the drawing's board must match.
    """
    from pandapen.io import check_for_robot, check_planned_board, read_board_file, read_planned

    plan = read_planned(folder)
    robot = plan.robot if robot_given is None else robot_given
    arm = {"panda": "Panda", "fr3": "FR3"}.get(robot, robot)
    payload: dict[str, Any] = {
        "folder": str(folder),
        "robot": robot,
        "planner_feasible": plan.feasible,
        "planner_first_failure": plan.first_failure,
    }
    try:
        check_for_robot(plan, robot, None)
        if board_file is not None and plan.board is not None:
            check_planned_board(plan.board, read_board_file(board_file), board_file)
    except pp.InfeasibleError as error:
        payload |= {"feasible": False, "first_failure": str(error)}
        return Job(payload, [f"{folder}: NOT for a real {arm}: {error}"])
    moves = [
        f"{name} {(len(q) - 1) / 1000.0:.2f} s"
        for name, q in (("approach", plan.approach_q_rad), ("retreat", plan.retreat_q_rad))
        if q is not None
    ]
    payload |= {"feasible": True, "first_failure": None}
    return Job(
        payload,
        [
            f"{folder}: the drawing ({plan.t_s[-1] - plan.t_s[0]:.2f} s at {plan.rate_hz:g} Hz"
            + (", " + ", ".join(moves) if moves else ", no moves to and from it")
            + f") holds the {arm}'s position and rate limits at 1 kHz, and its planner found "
            "every limit and collision clear: execute would run it",
        ],
    )
