"""What ``trace``, ``torques`` and ``check`` share: the circle from the options, its summary."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import numpy as np

import pandapen as pp
from pandapen_cli.output import Job, fmt, listed

__all__ = ["build_trace", "circle_job"]


def build_trace(options: dict[str, Any]) -> tuple[pp.PenModel, pp.Trace, str | None]:
    """The circle from the ``--start`` and tracker asked for (``pandapen.plan_circle``).

    Returns:
        The model traced with, the trace, and a sentence on how ``--start auto`` chose
        its configuration (None otherwise).
    """
    spec = pp.CircleSpec(options["radius"], options["period"], options["steps"], options["timing"])
    plan = pp.plan(
        spec,
        start=options.get("start", "seed"),
        free_joint3=bool(options.get("free_joint3")),
        closed_loop=not options["open_loop"],
        pen_length_m=options["pen_length"],
        pen_mass_kg=options["pen_mass"],
        geometry=options["geometry"],
        wrench=pp.Wrench(options["force"], options["moment"]) if "force" in options else None,
        speed_factor=options["speed_factor"],
        robot=options["robot"],
    )
    return plan.model, plan.trace, None if plan.start is None else plan.start.reason


def circle_job(options: dict[str, Any]) -> tuple[pp.PenModel, pp.Trace, pp.LimitReport, Job]:
    """Load the model, trace the circle, check motion limits; the common part of both jobs."""
    model, trace, note = build_trace(options)
    spec = trace.circle.spec
    motion = pp.check_motion_limits(model, trace)
    path = trace.circle
    all_joints = len(trace.free_indices) == len(trace.joint_names)
    payload: dict[str, Any] = {
        "model": model.geometry,
        "robot": model.robot,
        "start": listed(path.start_in_world),
        "center": listed(path.center_in_world),
        "radius": spec.radius_m,
        "period": spec.period_s,
        "steps": spec.steps,
        "timing": spec.timing,
        "closed_loop": trace.closed_loop,
        "free_joint3": all_joints,
        "q_start": listed(trace.q_rad[0]),
        "start_choice": note,
        "max_position_error_m": trace.max_position_error_m,
        "max_orientation_error_rad": trace.max_orientation_error_rad,
        "final_position_error_m": trace.final_position_error_m,
        "max_condition_number": float(trace.condition_number.max()),
        "joint_names": list(trace.joint_names),
        "q_min": listed(trace.q_rad.min(axis=0)),
        "q_max": listed(trace.q_rad.max(axis=0)),
        "qd_peak_rad_s": listed(np.abs(trace.qd_rad_s).max(axis=0)),
        "within_joint_limits": not motion.joints("position"),
        "joint_limit_violations": list(motion.joints("position")),
        "within_velocity_limits": not motion.joints("velocity"),
        "velocity_limit_violations": list(motion.joints("velocity")),
        "limit_violations": [asdict(v) for v in motion.violations],
    }
    mode = "closed loop" if trace.closed_loop else "open loop (seed's pure integration)"
    if all_joints:
        mode += ", all 7 joints (joint 3 free)"
    summary = [
        f"circle r = {spec.radius_m:g} m, T = {spec.period_s:g} s, {spec.steps} steps, {mode}, "
        f"{spec.timing} timing, {model.geometry} model",
        *([f"  start: {note}"] if note else []),
        f"  start q  = {fmt(trace.q_rad[0], 3)} rad",
        f"  start S  = {fmt(path.start_in_world)} m, centre = {fmt(path.center_in_world)} m",
        f"  max error: position {trace.max_position_error_m:.3g} m, "
        f"orientation {trace.max_orientation_error_rad:.3g} rad "
        f"(at t = T: {trace.final_position_error_m:.3g} m)",
        f"  Jacobian condition number: max {trace.condition_number.max():.3g}",
        "  joint range used [rad]:",
        *(
            f"    {name}: {lo:+.4f} .. {hi:+.4f}   limits [{low:+.4f}, {up:+.4f}]"
            for name, lo, hi, low, up in zip(
                trace.joint_names,
                trace.q_rad.min(axis=0),
                trace.q_rad.max(axis=0),
                model.lower_limits_rad,
                model.upper_limits_rad,
                strict=True,
            )
        ),
    ]
    warnings = [v.describe() for v in motion.violations]
    if not motion.ok:
        summary.append(
            "  NOT executable on a real Panda as is: "
            + "; ".join(f"{q} exceeds its {kind} limits" for q, kind in _by_joint(motion))
        )
    return model, trace, motion, Job(payload, summary, warnings)


def _by_joint(report: pp.LimitReport) -> list[tuple[str, str]]:
    return [(v.joint, v.quantity) for v in report.violations]
