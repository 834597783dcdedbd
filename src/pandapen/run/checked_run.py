"""A drawing's run checked against the connected arm, before anything moves.

``check_run`` is what every run does once connected (``execute``, the studio): the arm
franky reports must be the plan's, its joints now finite and within the limits, the
approach from where it is (or the resume's move back onto the drawing) planned and
checked; it says what will move and for how long. ``run_journal`` and ``record_table``
keep a run's journal and its record in the drawing folder, the same for every caller.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InfeasibleError
from pandapen.io.planned import ROBOT_RATE_HZ, PlannedTrajectory
from pandapen.io.robot_checks import check_for_robot
from pandapen.planning.approach import Move
from pandapen.run.execution import ExecutionRecord
from pandapen.run.journal import Journal, along_strokes
from pandapen.run.pauses import StreamPause, stream_pauses
from pandapen.run.preflight import RunStream, approach_from, connected_arm, run_stream

__all__ = ["ARM_NAMES", "CheckedRun", "check_run", "record_table", "run_journal"]

ARM_NAMES = {"panda": "Panda", "fr3": "FR3"}
"""The arms by their names in what a run says."""


@dataclass(frozen=True)
class CheckedRun:
    """A run ready to play: the stream from where the arm is, checked.

    Attributes:
        stream: The references from the arm's joints now to the retreat's end.
        approach: The move onto the drawing (from where the arm is, or a resume's).
        pauses: Where the stream waits for the user (pen changes, refills).
        start_sample: The drawing's sample the run goes on from (None: its start).
        reported_arm: The arm franky reports (None when it cannot tell).
        drawing_s: How long the drawing's part takes [s].
        retreat_s: How long the retreat takes [s].
    """

    stream: RunStream
    approach: Move
    pauses: tuple[StreamPause, ...]
    start_sample: int | None
    reported_arm: str | None
    drawing_s: float
    retreat_s: float


def check_run(
    robot: Any,
    plan: PlannedTrajectory,
    robot_name: str,
    *,
    start_sample: int | None = None,
    speed_factor: float = 0.5,
    allow_infeasible: bool = False,
) -> CheckedRun:
    """Check a plan against the connected arm and plan its approach from where it is.

    Args:
        robot: A connected ``franky.Robot``.
        plan: The drawing folder's plan.
        robot_name: The arm the run is for (``"panda"`` or ``"fr3"``).
        start_sample: Go on from this drawing sample (a resume), else from the start.
        speed_factor: The approach's share of the joint limits.
        allow_infeasible: Run a plan or an approach that fails a check of its planner.

    Raises:
        InfeasibleError: If franky reports another arm, the arm's joints are not fit to
            run the plan from, or the approach fails a check (nothing moved).
    """
    reported = connected_arm(robot)
    if reported is not None and reported != robot_name:
        raise InfeasibleError(
            f"the connected arm is an {ARM_NAMES.get(reported, reported)} (as franky reports "
            f"it); the drawing is for the {ARM_NAMES.get(robot_name, robot_name)}: plan it "
            f"for this arm (draw --robot {reported})"
        )
    q_now = np.asarray(robot.state.q, dtype=np.float64)
    check_for_robot(plan, robot_name, q_now, allow_infeasible=allow_infeasible)
    if start_sample is None:
        approach = approach_from(plan, q_now, speed_factor=speed_factor)
        stream = run_stream(plan, approach)
    else:
        from pandapen.run.resume import resumed_stream

        stream, approach = resumed_stream(plan, q_now, start_sample, speed_factor=speed_factor)
    if not approach.feasible and not allow_infeasible:
        raise InfeasibleError(
            f"nothing moved: the {approach.first_failure} (planned from the arm's "
            "configuration now; move the arm nearer the drawing's rest pose, or plan the "
            "drawing with --from the arm's configuration)"
        )
    retreat_s = 0.0 if plan.retreat_q_rad is None else (len(plan.retreat_q_rad) - 1) / 1e3
    drawing_s = float(np.count_nonzero(stream.phase == 1)) / ROBOT_RATE_HZ
    pauses = tuple(stream_pauses(stream, plan))
    return CheckedRun(stream, approach, pauses, start_sample, reported, drawing_s, retreat_s)


def run_journal(
    folder: Path | str,
    plan: PlannedTrajectory,
    stream: RunStream,
    start_sample: int | None,
    *,
    keep: bool = True,
) -> Journal:
    """The journal of a run of the drawing folder (``keep=False``: followed, not written)."""
    count = len(plan.q_rad)
    stroke = plan.stroke if plan.stroke is not None else np.full(count, -1.0)
    tip = plan.tip_in_world if plan.tip_in_world is not None else np.zeros((count, 3))
    return Journal(
        folder, plan.q_rad, stroke, along_strokes(tip, stroke), stream.plan_sample,
        0 if start_sample is None else start_sample, keep=keep,
    )  # fmt: skip


RECORD_COLUMNS = (
    "t", "sample", "phase", *[f"q{j}" for j in range(1, 8)],
    *[f"q{j}_cmd" for j in range(1, 8)], *[f"tau{j}" for j in range(1, 8)],
)  # fmt: skip
"""An execution record's columns (``executed.csv``)."""


def record_table(record: ExecutionRecord, stream: RunStream) -> tuple[list[str], FloatArray]:
    """A run's record as ``executed.csv``'s header and rows.

    Each cycle's time [s], the stream's row commanded, its phase, the measured and
    commanded joints [rad] and the measured torques [Nm].
    """
    phase = stream.phase[np.minimum(record.sample, len(stream.phase) - 1)]
    table = np.column_stack(
        [record.t_s, record.sample, phase, record.q_rad, record.q_commanded_rad, record.tau_Nm]
    )
    return list(RECORD_COLUMNS), np.asarray(table, dtype=np.float64)
