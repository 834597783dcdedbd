"""What the commands do with the library, and how their results are shown."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import numpy as np

import pandapen as pp
from pandapen.animation import require_viewer
from pandapen.export import prepare_output_dir, torque_table, trace_table, write_csv
from pandapen.outputs import OutputSet
from pandapen_cli.output import Job, fmt, listed

__all__ = ["build_trace", "run_torques", "run_trace"]


def build_trace(options: dict[str, Any]) -> tuple[pp.PenModel, pp.Trace, str | None]:
    """The circle from the ``--start`` and tracker asked for (``pandapen.plan_circle``).

    Returns:
        The model traced with, the trace, and a sentence on how ``--start auto`` chose
        its configuration (None otherwise).
    """
    spec = pp.CircleSpec(options["radius"], options["period"], options["steps"], options["timing"])
    plan = pp.plan_circle(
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


def _trace(options: dict[str, Any]) -> tuple[pp.PenModel, pp.Trace, pp.LimitReport, Job]:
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


def run_trace(options: dict[str, Any]) -> Job:
    """``pandapen trace``: the circle, its limits check, trace.csv, trace.png, feasibility.png.

    The feasibility facts (every limit, conditioning; torques with the seed's wrench) go
    into the JSON under ``feasibility``.
    """
    from pandapen_cli.check import feasibility_payload

    # Fail on a missing viewer or an unwritable extra output before the work, not after.
    if options.get("animate") is not None:
        require_viewer()
    for extra in ("animate", "snapshot"):
        if options.get(extra) is not None:
            prepare_output_dir(options[extra].parent)
    model, trace, _, job = _trace(options)
    report = pp.check_feasibility(model, trace, floor_z_m=options["floor_z"])
    job.payload["feasibility"] = feasibility_payload(report)
    if report.collisions is not None and report.collisions.first_collision is not None:
        hit = report.collisions.first_collision
        job.warnings.append(f"{hit.kind} collision: {hit.describe()}")
    job.summary.append(
        "  feasible on a real Panda: every limit holds (pandapen check has the report)"
        if report.feasible
        else f"  first limit broken: {report.first_failure} (pandapen check has the report)"
    )
    out = prepare_output_dir(options["out"])
    with OutputSet() as outputs:
        write_csv(outputs.stage(out / "trace.csv"), *trace_table(trace))
        if not options["no_plot"]:
            pp.plot_trace(model, trace, outputs.stage(out / "trace.png"))
            pp.plot_feasibility(report, outputs.stage(out / "feasibility.png"))
        if options.get("snapshot") is not None:
            pp.plot_snapshot(model, trace, outputs.stage(options["snapshot"]))
        if options.get("animate") is not None:
            pp.animate_trace(model, trace, outputs.stage(options["animate"]))
        files = outputs.commit()
    job.payload["files"] = [str(f) for f in files]
    job.summary.append("  wrote " + ", ".join(str(f) for f in files))
    return job


def run_torques(options: dict[str, Any]) -> Job:
    """``pandapen torques``: quasi-static torques along the circle, torques.csv and .png."""
    model, trace, _, job = _trace(options)
    wrench = pp.Wrench(options["force"], options["moment"])
    profile = pp.torque_profile(model, trace, wrench)
    effort = pp.check_effort_limits(model, profile)
    collisions = (
        pp.check_collisions(model, trace, floor_z_m=options["floor_z"])
        if model.geometry == "urdf"
        else None
    )
    out = prepare_output_dir(options["out"])
    with OutputSet() as outputs:
        write_csv(outputs.stage(out / "torques.csv"), *torque_table(profile))
        if not options["no_plot"]:
            pp.plot_torques(model, profile, outputs.stage(out / "torques.png"))
        files = outputs.commit()
    tau = profile.tau_Nm
    payload = {
        "joint_names": list(profile.joint_names),
        "force": listed(wrench.force_in_world_N),
        "moment": listed(wrench.moment_in_world_Nm),
        "radius": trace.circle.spec.radius_m,
        "period": trace.circle.spec.period_s,
        "steps": trace.circle.spec.steps,
        "tau_start_Nm": listed(tau[0]),
        "tau_min_Nm": listed(tau.min(axis=0)),
        "tau_max_Nm": listed(tau.max(axis=0)),
        "effort_limit_Nm": listed(model.effort_limits_Nm),
        "max_dynamic_torque_Nm": profile.max_dynamic_torque_Nm,
        "within_effort_limits": effort.ok,
        "effort_limit_violations": list(effort.joints()),
        "within_joint_limits": job.payload["within_joint_limits"],
        "joint_limit_violations": job.payload["joint_limit_violations"],
        "files": [str(f) for f in files],
    }
    summary = [
        f"quasi-static torques tau = g(q) - J^T F along the circle "
        f"(r = {trace.circle.spec.radius_m:g} m, T = {trace.circle.spec.period_s:g} s)",
        f"  F = {fmt(wrench.force_in_world_N, 3)} N, M = {fmt(wrench.moment_in_world_Nm, 3)} Nm"
        " (on the pen, world axes, at the tip)",
        "  joint   tau(0)    min       max       limit  [Nm]",
        *(
            f"  {name:5s} {t0:+9.3f} {lo:+9.3f} {hi:+9.3f}   {lim:6.1f}"
            for name, t0, lo, hi, lim in zip(
                profile.joint_names,
                tau[0],
                tau.min(axis=0),
                tau.max(axis=0),
                model.effort_limits_Nm,
                strict=True,
            )
        ),
        "  inertial torques M q'' + C q' left out by the quasi-static model: up to "
        f"{profile.max_dynamic_torque_Nm:.3g} Nm",
        "  all torques within the effort limits"
        if effort.ok
        else "  effort limits exceeded by " + ", ".join(effort.joints()),
        "  wrote " + ", ".join(str(f) for f in files),
    ]
    warnings = job.warnings + [v.describe() for v in effort.violations]
    if collisions is not None and collisions.first_collision is not None:
        hit = collisions.first_collision
        warnings.append(f"{hit.kind} collision: {hit.describe()}")
    return Job(payload, summary, warnings)
