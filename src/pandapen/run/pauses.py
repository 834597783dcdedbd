"""Pauses while a drawing runs: the stream played in parts, waiting between them.

The plan rests, pen up, at each of the drawing's pauses (``drawing.pauses``: a pen change
between layers, a refill). The stream is cut at those rests and each part is played as a
motion of its own (``execution.play``): the arm holds the hover pose after a part while
the user changes the pen, and the next part starts from rest where it stopped. Before a
part starts, the arm must still be where the plan left it (within ``PAUSE_DRIFT_RAD``):
an arm moved during the pause stops the run, and ``execute --resume`` goes on from where
it is with a checked approach.
"""

from __future__ import annotations

import itertools
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from pandapen.io.planned import ROBOT_RATE_HZ, PlannedPause, PlannedTrajectory
from pandapen.run.execution import ExecutionRecord
from pandapen.run.preflight import RunStream

__all__ = [
    "AT_A_PAUSE",
    "PAUSE_DRIFT_RAD",
    "StreamPause",
    "play_with_pauses",
    "stream_part",
    "stream_pauses",
]

PAUSE_DRIFT_RAD = 0.005
"""How far a joint may have moved during a pause for the run to go on [rad]."""
AT_A_PAUSE = "at the pause before stroke"
"""How a record's ``stopped`` begins when the user stopped the run at a pause."""


@dataclass(frozen=True)
class StreamPause:
    """A pause of the plan where a stream rests for it.

    Attributes:
        row: The stream's row where the arm rests, pen up.
        planned: The plan's pause.
    """

    row: int
    planned: PlannedPause


def stream_pauses(stream: RunStream, plan: PlannedTrajectory) -> list[StreamPause]:
    """The plan's pauses that the stream plays (a resumed one, those after its start).

    Each is the drawing's row that plays the pause's sample nearest its planned joints.
    """
    if stream.plan_sample is None or not plan.pauses:
        return []
    drawing = np.flatnonzero(stream.phase == 1)
    found = []
    for pause in plan.pauses:
        rows = drawing[stream.plan_sample[drawing] == pause.sample]
        if not rows.size:
            continue
        gap = np.abs(stream.q_rad[rows] - plan.q_rad[pause.sample]).max(axis=1)
        row = int(rows[np.argmin(gap)])
        if 0 < row < len(stream.q_rad) - 1:
            found.append(StreamPause(row, pause))
    return found


def stream_part(stream: RunStream, first: int, last: int) -> RunStream:
    """The stream's rows ``first`` to ``last`` (both included), as a stream of its own."""
    rows = slice(first, last + 1)
    drawing = np.flatnonzero(stream.phase[rows] == 1)
    return RunStream(
        stream.q_rad[rows],
        stream.phase[rows],
        int(drawing[0]) if drawing.size else 0,
        None if stream.contact_torque_Nm is None else stream.contact_torque_Nm[rows],
        stream.contact[rows],
        None if stream.plan_sample is None else stream.plan_sample[rows],
    )


def play_with_pauses(
    robot: Any,
    stream: RunStream,
    pauses: Sequence[StreamPause],
    play_part: Callable[[RunStream, Callable[[int, Any], None] | None], ExecutionRecord],
    on_pause: Callable[[StreamPause], bool],
    on_cycle: Callable[[int, Any], None] | None = None,
) -> tuple[ExecutionRecord, list[float]]:
    """Play the stream in parts, waiting at each pause until ``on_pause`` says go on.

    Args:
        robot: A connected ``franky.Robot`` (its measured joints are read at each pause).
        stream: The whole run's references.
        pauses: Where it pauses (``stream_pauses``), in order.
        play_part: Plays a part of the stream with a per-cycle callback of its rows
            (``execution.play`` with the run's settings) and returns its record.
        on_pause: Called at each pause, the arm at rest there: True goes on, False stops.
        on_cycle: Called at each control cycle with the whole stream's row and the
            measured joints.

    Returns:
        The whole record, as one run's: the whole stream's rows, each part's cycles from
        its first to the one that commanded its last row (the hold after it and the wait
        left out, but for the last part's), the time running on across the pauses;
        ``stopped`` says why when a part stopped, the user stopped at a pause, or the arm
        was moved during one. And how long each pause waited [s].
    """
    bounds = [0, *(pause.row for pause in pauses), len(stream.q_rad) - 1]
    records: list[ExecutionRecord] = []
    offsets: list[tuple[int, float]] = []
    waited: list[float] = []
    clock = 0.0
    stopped: str | None = None
    last_part = len(bounds) - 2
    for index, (first, last) in enumerate(itertools.pairwise(bounds)):
        if index > 0:
            pause = pauses[index - 1]
            started = time.monotonic()
            go_on = on_pause(pause)
            waited.append(time.monotonic() - started)
            if not go_on:
                stopped = f"{AT_A_PAUSE} {pause.planned.pause.before_stroke}, as asked"
                break
            q_now = np.asarray(robot.state.q, dtype=np.float64)
            drift = float(np.abs(q_now - stream.q_rad[first]).max())
            if drift > PAUSE_DRIFT_RAD:
                stopped = (
                    f"the arm moved {drift:.3g} rad during the pause before stroke "
                    f"{pause.planned.pause.before_stroke} (more than {PAUSE_DRIFT_RAD:g})"
                )
                break
        part = stream_part(stream, first, last)
        follow = None if on_cycle is None else _shifted(on_cycle, first)
        record = play_part(part, follow)
        if index < last_part and record.stopped is None:
            record = _until_its_end(record, last - first)
        records.append(record)
        offsets.append((first, clock))
        if len(record.t_s):
            clock += float(record.t_s[-1]) + 1.0 / ROBOT_RATE_HZ
        if record.stopped is not None:
            stopped = record.stopped
            break
    return _joined(records, offsets, stopped), waited


def _until_its_end(record: ExecutionRecord, last_row: int) -> ExecutionRecord:
    """The record's cycles up to the first that commanded ``last_row`` (the hold left out)."""
    reached = np.flatnonzero(record.sample >= last_row)
    keep = slice(0, int(reached[0]) + 1 if reached.size else len(record.t_s))
    return ExecutionRecord(
        record.t_s[keep], record.sample[keep], record.q_rad[keep],
        record.q_commanded_rad[keep], record.tau_Nm[keep], record.stopped,
    )  # fmt: skip


def _shifted(on_cycle: Callable[[int, Any], None], first: int) -> Callable[[int, Any], None]:
    def follow(k: int, q: Any) -> None:
        on_cycle(k + first, q)

    return follow


def _joined(
    records: Sequence[ExecutionRecord], offsets: Sequence[tuple[int, float]], stopped: str | None
) -> ExecutionRecord:
    """The parts' records as one, in the whole stream's rows and the run's time."""
    if not records:
        empty = np.zeros((0, 7))
        return ExecutionRecord(
            np.zeros(0), np.zeros(0, dtype=np.int64), empty, empty, empty, stopped
        )
    return ExecutionRecord(
        np.concatenate([r.t_s + t for r, (_, t) in zip(records, offsets, strict=True)]),
        np.concatenate([r.sample + k for r, (k, _) in zip(records, offsets, strict=True)]),
        np.concatenate([r.q_rad for r in records]),
        np.concatenate([r.q_commanded_rad for r in records]),
        np.concatenate([r.tau_Nm for r in records]),
        stopped,
    )
