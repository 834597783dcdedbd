"""``pandapen check``: could a real Panda draw this circle? The feasibility report."""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

import pandapen as pp
from pandapen.io import OutputSet, prepare_output_dir
from pandapen_cli.output import Job, listed

__all__ = [
    "collision_lines",
    "collision_payload",
    "feasibility_payload",
    "feasibility_summary",
    "run_check",
]


def _time(value: float | None) -> str:
    return "never" if value is None else f"t = {value:.3f} s"


def feasibility_payload(report: pp.FeasibilityReport) -> dict[str, Any]:
    """The report as JSON: per-joint usage, conditioning, violations with first times."""
    c = report.conditioning
    return {
        "feasible": report.feasible,
        "first_failure": report.first_failure,
        "joints": [
            {key: value for key, value in asdict(usage).items() if value == value}  # drop NaN
            for usage in report.joints
        ],
        "sigma_min": c.sigma_min,
        "sigma_min_time_s": c.sigma_min_time_s,
        "condition_max": c.condition_max,
        "condition_max_time_s": c.condition_max_time_s,
        "slowdown_condition": c.slowdown_condition,
        "halt_condition": c.halt_condition,
        "first_slowdown_time_s": c.first_slowdown_time_s,
        "first_halt_time_s": c.first_halt_time_s,
        "max_dynamic_torque_Nm": None
        if report.torques is None
        else report.torques.max_dynamic_torque_Nm,
        "violations": [asdict(v) for v in report.violations],
        "collisions": collision_payload(report.collisions),
    }


def collision_payload(report: pp.CollisionReport | None) -> dict[str, Any] | None:
    """The clearances as JSON (None when collisions were not checked)."""
    if report is None:
        return None
    return {
        "ok": report.ok,
        "checked_samples": report.checked_samples,
        "clearances": [asdict(c) for c in report.clearances],
        "first_collision": None
        if report.first_collision is None
        else asdict(report.first_collision),
    }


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


def feasibility_summary(report: pp.FeasibilityReport) -> list[str]:
    """The per-joint table, the conditioning and the verdict, for a human."""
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
        f"  Jacobian: smallest singular value {c.sigma_min:.4g} (t = {c.sigma_min_time_s:.3f} s), "
        f"condition number up to {c.condition_max:.3g} (t = {c.condition_max_time_s:.3f} s)",
        f"    slow-down band from {c.slowdown_condition:g}: first {_time(c.first_slowdown_time_s)};"
        f" halt at {c.halt_condition:g}: first {_time(c.first_halt_time_s)}",
    ]
    if report.torques is not None:
        lines.append(
            "  inertial torques M q'' + C q' (left out by the quasi-static model): up to "
            f"{report.torques.max_dynamic_torque_Nm:.3g} Nm"
        )
    lines += collision_lines(report.collisions)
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
        out = prepare_output_dir(options["out"])
        with OutputSet() as outputs:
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
    return Job(payload, summary)
