"""``pandapen torques``: quasi-static torques tau = g - J^T F along the circle."""

from __future__ import annotations

from typing import Any

import pandapen as pp
from pandapen.io import OutputSet, files_replaced_by, torque_table, write_csv
from pandapen_cli.circle import circle_job
from pandapen_cli.output import Job, check_outputs, fmt, listed, replaced_lines

__all__ = ["run_torques"]


def run_torques(options: dict[str, Any]) -> Job:
    """``pandapen torques``: quasi-static torques along the circle, torques.csv and .png."""
    out = check_outputs(options, "circle")
    model, trace, _, job = circle_job(options)
    wrench = pp.Wrench(options["force"], options["moment"])
    profile = pp.torque_profile(model, trace, wrench)
    effort = pp.check_effort_limits(model, profile)
    collisions = (
        pp.check_collisions(model, trace, floor_z_m=options["floor_z"])
        if model.geometry == "urdf"
        else None
    )
    with OutputSet(replaces=files_replaced_by("circle")) as outputs:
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
        *replaced_lines(outputs.replaced),
    ]
    warnings = job.warnings + [v.describe() for v in effort.violations]
    if collisions is not None and collisions.first_collision is not None:
        hit = collisions.first_collision
        warnings.append(f"{hit.kind} collision: {hit.describe()}")
    return Job(payload, summary, warnings)
