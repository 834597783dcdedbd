"""``pandapen trace``: the seed's circle by resolved rate, its limits, trace.csv and figures."""

from __future__ import annotations

from typing import Any

import pandapen as pp
from pandapen.io import OutputSet, files_replaced_by, trace_table, write_csv
from pandapen_cli.circle import circle_job
from pandapen_cli.output import Job, check_outputs, replaced_lines

__all__ = ["run_trace"]


def run_trace(options: dict[str, Any]) -> Job:
    """``pandapen trace``: the circle, its limits check, trace.csv, trace.png, feasibility.png.

    The feasibility facts (every limit, conditioning; torques with the seed's wrench) go
    into the JSON under ``feasibility``.
    """
    from pandapen.io import feasibility_payload

    # Fail on a missing viewer or an output that cannot be written before the work.
    out = check_outputs(options, "circle")
    model, trace, _, job = circle_job(options)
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
    with OutputSet(replaces=files_replaced_by("circle")) as outputs:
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
    job.summary += replaced_lines(outputs.replaced)
    return job
