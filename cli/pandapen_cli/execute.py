"""``pandapen execute``: run OUT_DIR's drawing on a Franka arm, record and compare."""

from __future__ import annotations

import time
from typing import Any

import click
import numpy as np

import pandapen as pp
from pandapen.io import OutputSet, new_record_path, samples_path, write_csv
from pandapen_cli.execute_terminal import asker, shown_progress
from pandapen_cli.output import Job

__all__ = ["run_execute"]

SETTLE_S = 1.0
"""How long the arm is left to settle after the last command before its end is read [s]."""


def run_execute(options: dict[str, Any]) -> Job:
    """Check, connect, plan the approach from where the arm is, confirm, play, record.

    An error leaves without the frames that hold the robot: franky's connection closes
    when its ``Robot`` goes, and a traceback kept (a test's, a notebook's last one) would
    keep the arm's only connection open.
    """
    try:
        return _run_execute(options)
    except pp.PandapenError as error:
        raise error.with_traceback(None) from None


def _run_execute(options: dict[str, Any]) -> Job:
    from pandapen.io import check_for_robot, read_planned
    from pandapen.run import best_lag, check_playback, compare_execution, connect, pen_depth, play
    from pandapen.run.checked_run import check_run, record_table, run_journal
    from pandapen.run.pauses import AT_A_PAUSE, play_with_pauses

    folder = options["out_dir"]
    plan = read_planned(folder)
    if options.get("board_file") is not None and plan.board is not None:
        from pandapen.io import check_planned_board, read_board_file

        check_planned_board(
            plan.board, read_board_file(options["board_file"]), options["board_file"]
        )
    if options["dry_run"] is not None:
        from pandapen.run.dry_run import raised_plan

        if options["press"] or options["resume"]:
            raise pp.InvalidParameterError(
                "--dry-run", "with --press or --resume", "a whole drawing, the pen in the air"
            )
        plan = raised_plan(plan, options["dry_run"])
    robot_name = options["robot"] or plan.robot
    allowed = options["allow_infeasible"]
    check_for_robot(plan, robot_name, None, allow_infeasible=allowed)
    check_playback(plan, options["playback"], options["press"])
    factor = options["speed_factor"]
    if plan.speed_factor is not None and plan.speed_factor > factor + 1e-12:
        raise pp.InfeasibleError(
            f"the drawing was timed with speed factor {plan.speed_factor:g}, above this run's "
            f"--speed-factor {factor:g}: plan it again with --speed-factor {factor:g}"
        )
    robot = connect(
        options["host"], factor, ignore_realtime_kernel=options["ignore_realtime_kernel"]
    )
    checked = check_run(
        robot, plan, robot_name, start_sample=_start_sample(options, plan),
        speed_factor=factor, allow_infeasible=allowed,
    )  # fmt: skip
    stream, approach, start = checked.stream, checked.approach, checked.start_sample
    reported = checked.reported_arm
    arm = (
        f"the {_arm(robot_name)} at {options['host']} (franky reports an {_arm(reported)})"
        if reported is not None
        else f"the arm at {options['host']}: franky cannot tell a Panda from an FR3, the "
        f"drawing is for an {_arm(robot_name)}; is it one"
    )
    going_on = "" if start is None else f" from the drawing's sample {start}"
    pauses = list(checked.pauses)
    waits = ""
    if pauses:
        count = len(pauses)
        waits = f" with {count} pause{'s' if count > 1 else ''} (it waits for you at each)"
    question = (
        f"{arm}: approach {approach.duration_s:.1f} s from where it is, draw for "
        f"{checked.drawing_s:.1f} s{going_on}{waits}, retreat {checked.retreat_s:.1f} s?"
    )
    if not options["yes"] and not click.confirm(question, default=False, err=True):
        return Job({"moved": False, "files": []}, ["nothing moved"])
    controller = _force_controller(options, plan)
    started = time.monotonic()
    dry = options["dry_run"] is not None

    def play_part(part: Any, follow: Any) -> Any:
        return play(
            robot, part, pen_force_N=plan.pen_force_N, playback=options["playback"],
            press=options["press"], on_cycle=follow, force_control=controller,
        )  # fmt: skip

    journal = run_journal(folder, plan, stream, start, keep=not dry)
    with journal, shown_progress(options, plan, journal):
        record, waited = play_with_pauses(
            robot, stream, pauses, play_part, asker(options, plan, journal), journal.at
        )
        journal.finish(record.stopped)
    wall_s = time.monotonic() - started
    planned_s = (len(stream.q_rad) - 1) / 1000.0
    # The robot's time when it was commanded the stream's last sample (it then holds it).
    reached = np.flatnonzero(record.sample >= len(stream.q_rad) - 1)
    last = reached[0] if reached.size else len(record.t_s) - 1  # stopped early: so far
    measured_s = float(record.t_s[last]) if len(record.t_s) else 0.0
    time.sleep(SETTLE_S)
    final = np.asarray(robot.state.q, dtype=np.float64)
    result = compare_execution(
        stream.q_rad, record.q_rad, record.q_commanded_rad, final, dt_s=1.0 / 1000.0
    )
    phase = stream.phase[np.minimum(record.sample, len(stream.phase) - 1)]
    depth = None
    drawing = np.flatnonzero(phase == 1)
    if plan.board_normal_in_world is not None and len(drawing) > 2:
        # How late the arm follows while it draws (the approach's fast joint motion would
        # decide the lag of the whole run).
        rows = slice(int(drawing[0]), int(drawing[-1]) + 1)
        lag_s, _ = best_lag(record.q_rad[rows], record.q_commanded_rad[rows], 1.0 / 1000.0)
        model = pp.load_model(pen_length_m=plan.pen_length_m, locked_joints={}, robot=robot_name)
        depth = pen_depth(
            model,
            stream.q_rad,
            record.q_rad,
            stream.contact,
            plan.board_normal_in_world,
            round(lag_s * 1000.0),
        )
    header, table = record_table(record, stream)
    record_path = new_record_path(folder, "executed-dry-run" if dry else "executed")
    with OutputSet() as outputs:
        write_csv(outputs.stage(record_path), header, table)
        files = outputs.commit()
    payload = {
        "moved": True,
        "host": options["host"],
        "robot": robot_name,
        "reported_arm": reported,
        "approach_duration_s": approach.duration_s,
        "resumed_from_sample": start,
        "dry_run_m": options["dry_run"],
        "force_control": None
        if controller is None
        else {
            "touching_cycles": controller.touching,
            "deepest_offset_m": controller.deepest_m,
        },
        "pauses": _pause_payload(pauses, waited),
        "planned_duration_s": planned_s,
        "measured_duration_s": measured_s,
        "wall_duration_s": wall_s,
        "stream_samples": len(stream.q_rad),
        "drawing_start_sample": stream.drawing_start,
        "cycles": result.cycles,
        "planned_samples": result.planned_samples,
        "stopped": record.stopped,
        "max_commanded_deviation_rad": result.commanded_deviation_rad,
        "max_commanded_path_deviation_rad": result.commanded_path_deviation_rad,
        "playback": options["playback"],
        "press": options["press"],
        "pen_depth_median_m": None if depth is None else depth.median_m,
        "pen_depth_max_m": None if depth is None else depth.largest_m,
        "max_measured_deviation_rad": result.measured_deviation_rad,
        "lag_s": result.lag_s,
        "max_deviation_after_lag_rad": result.aligned_deviation_rad,
        "final_deviation_rad": result.final_deviation_rad,
        "files": [str(f) for f in files],
    }
    lines = [
        f"executed {samples_path(folder)} on the {robot_name} at {options['host']}: "
        f"{result.cycles} control cycles for {result.planned_samples} planned samples "
        f"(approach {approach.duration_s:.2f} s from where the arm was, the drawing, the "
        "retreat)",
        f"  took {measured_s:.2f} s by the robot's clock ({wall_s:.2f} s here) against the "
        f"plan's {planned_s:.2f} s ({measured_s / max(planned_s, 1e-9) - 1.0:+.1%})",
        f"  commanded against the plan ({options['playback']}): at the same instant at most "
        f"{result.commanded_deviation_rad:.2g} rad apart, within "
        f"{result.commanded_path_deviation_rad:.2g} rad of its path",
        f"  measured against the command: {result.lag_s * 1e3:.0f} ms behind, at most "
        f"{result.aligned_deviation_rad:.2g} rad off once aligned "
        f"({result.measured_deviation_rad:.2g} rad without)",
        f"  settled {SETTLE_S:g} s after the end: {result.final_deviation_rad:.2g} rad from "
        "the plan's end",
        *_mode_lines(options),
        *_pause_lines(pauses, waited),
        *_depth_lines(depth, options["press"]),
        "  wrote " + ", ".join(str(f) for f in files),
    ]
    if record.stopped is not None and record.stopped.startswith(AT_A_PAUSE):
        raise pp.PandapenError(
            f"the drawing stopped {record.stopped}; the recording so far is in "
            f"{record_path}, and '{_resume_command(options, folder)}' goes on"
        )
    if record.stopped is not None:
        raise pp.TrackingError(
            float(record.t_s[-1]) if len(record.t_s) else 0.0,
            len(record.t_s),
            float("nan"),
            f"the robot stopped the drawing ({record.stopped}); the recording so far is in "
            f"{record_path}" + ("" if dry else f"; '{_resume_command(options, folder)}' goes on"),
        )
    return Job(payload, lines)


def _resume_command(options: dict[str, Any], folder: Any) -> str:
    """The command that goes on from where this run stopped, with its connection's flags."""
    words = ["pandapen", "execute", str(folder), "--host", str(options["host"])]
    if options["robot"] is not None:
        words += ["--robot", options["robot"]]
    if options["ignore_realtime_kernel"]:
        words.append("--ignore-realtime-kernel")
    for flag in ("press", "force_control"):
        if options[flag]:
            words.append("--" + flag.replace("_", "-"))
    return " ".join([*words, "--resume"])


def _mode_lines(options: dict[str, Any]) -> list[str]:
    """How this run differed from a plain one: a rehearsal, the pen-force law, a press."""
    lines = []
    if options["dry_run"] is not None:
        lines.append(
            f"  dry run: the pen {options['dry_run'] * 1e3:g} mm above the board all along "
            "(nothing pressed, no journal kept)"
        )
    if options["force_control"]:
        lines.append("  force control: the pen-force law ran from the arm's force estimate")
    return lines


def _pause_payload(pauses: Any, waited: list[float]) -> list[dict[str, Any]]:
    """The planned pauses, each with how long it waited (None: the run stopped before)."""
    return [
        {
            "sample": p.planned.sample,
            "before_stroke": p.planned.pause.before_stroke,
            "reason": p.planned.pause.reason,
            "text": p.planned.pause.describe(),
            "waited_s": waited[k] if k < len(waited) else None,
        }
        for k, p in enumerate(pauses)
    ]


def _pause_lines(pauses: Any, waited: list[float]) -> list[str]:
    """The pauses the run made, and how long each waited."""
    if not pauses:
        return []
    made = "; ".join(
        f"before stroke {p.planned.pause.before_stroke} ({p.planned.pause.reason}), "
        f"waited {w:.1f} s"
        for p, w in zip(pauses, waited, strict=False)
    )
    times = {1: "once"}.get(len(waited), f"{len(waited)} times")
    return [f"  paused {times} of {len(pauses)} (the waits not in the time): {made}"]


def _force_controller(options: dict[str, Any], plan: Any) -> Any:
    """The pen-force law for this run (``--force-control``), or None."""
    if not options["force_control"]:
        return None
    from pandapen.run.force_controller import ForceController
    from pandapen.run.pen_force import PenForceLaw

    if options["playback"] != "references" or options["dry_run"] is not None:
        raise pp.InvalidParameterError(
            "--force-control", "with this playback", "the references playback, no dry run"
        )
    if plan.board is None or plan.contact is None:
        raise pp.InvalidParameterError("--force-control", "no board", "a drawing folder's")
    model = pp.load_model(plan.pen_length_m, plan.pen_mass_kg, {}, robot=plan.robot)
    law = PenForceLaw.for_plan(plan.touch_speed_m_s)
    return ForceController(model, plan.board, plan.q_rad, plan.contact, plan.pen_force_N, law)


def _start_sample(options: dict[str, Any], plan: Any) -> int | None:
    """Where the drawing goes on from: the journal's (--resume), a stroke's, or its start."""
    from pandapen.run.journal import resume_start
    from pandapen.run.resume import stroke_start

    if options["from_stroke"] is not None:
        if options["resume"]:
            raise pp.InvalidParameterError("--from-stroke", "with --resume", "one or the other")
        return stroke_start(plan, options["from_stroke"])
    if not options["resume"]:
        return None
    return resume_start(options["out_dir"], plan, options["resume_overlap"] * 1e-3)


def _arm(robot: str | None) -> str:
    return {"panda": "Panda", "fr3": "FR3"}.get(robot or "", str(robot))


def _depth_lines(depth: Any, press: bool) -> list[str]:
    """Where the pen tip went along the board's normal while it pressed, for a human."""
    if depth is None:
        return []
    if press:
        how, after = "pressing (feed-forward -J^T F)", "where a board stops it, the pen pushes"
        after += " with about the planned force"
    else:
        how, after = "positions only", "--press pushes with the planned force"
    return [
        f"  pen tip beyond the plan into the board while drawing, {how}: median "
        f"{depth.median_m * 1e3:.2f} mm, at most {depth.largest_m * 1e3:.2f} mm "
        f"({depth.samples} samples; {after})"
    ]
