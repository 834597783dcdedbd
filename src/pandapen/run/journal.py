"""A journal of what an execution has drawn, true on disk whatever stops it.

While ``execute`` plays a drawing, a writer thread records every ``JOURNAL_PERIOD_S`` in
the drawing folder (``execute.journal.json``) the hash of the drawing it plays, the
stream sample last commanded, the drawing's last sample the arm has reached (the
planned sample nearest to the measured joints, at or behind the commanded one), its
stroke and how far along it the pen is. Each record replaces the last atomically (a
temporary file, flushed to the disk, renamed over it): a reflex, Ctrl-C, SIGTERM, a lost
connection, or the process killed outright leave the last complete record, never half
of one. ``resume_sample`` reads it back: where to go on, a little back along the stroke.
"""

from __future__ import annotations

import hashlib
import json
import os
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError

__all__ = [
    "JOURNAL_NAME",
    "Journal",
    "JournalRecord",
    "along_strokes",
    "drawing_hash",
    "read_journal",
    "resume_sample",
    "resume_start",
]

JOURNAL_NAME = "execute.journal.json"
"""The journal's file name in the drawing folder."""
JOURNAL_PERIOD_S = 0.02
"""How often the journal is written [s]."""
SEARCH_BEHIND = 400
"""How many planned samples behind the commanded one the arm is looked for."""


@dataclass(frozen=True)
class JournalRecord:
    """One record of the journal.

    Attributes:
        drawing_sha256: The hash of the drawing played (``drawing_hash``).
        drawn_sample: The drawing's last sample the arm reached (-1 before it started).
        stroke: That sample's stroke (-1 off the board).
        along_stroke_m: How far along the stroke the pen was there [m].
        status: ``"started"``, ``"running"``, ``"paused: <why>"``, ``"finished"`` or
            ``"stopped: <why>"``.
        time_s: Seconds since the run began.
    """

    drawing_sha256: str
    drawn_sample: int
    stroke: int
    along_stroke_m: float
    status: str
    time_s: float


def drawing_hash(folder: Path | str) -> str:
    """The SHA-256 of the folder's samples (the file drawing.json names) and drawing.json.

    Raises:
        OSError: If a file cannot be read.
        ValueError: If drawing.json is not JSON.
        InvalidParameterError: If it names no samples' file of a drawing.
    """
    from pandapen.io.sample_table import sample_table_name

    where = Path(folder)
    described = (where / "drawing.json").read_bytes()
    metadata = json.loads(described)
    name = sample_table_name(metadata if isinstance(metadata, dict) else {})
    digest = hashlib.sha256()
    with (where / name).open("rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    digest.update(described)
    return digest.hexdigest()


def _write_atomically(path: Path, text: str, sync_directory: bool = False) -> None:
    """Write ``text`` to a temporary file, flush it to the disk, rename it over ``path``.

    A kill at any point leaves the old record or the new one. ``sync_directory`` also
    flushes the directory (the rename itself survives a power cut then): for the first
    and the last records, not the ones in between (the control loop shares the process).
    """
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with temporary.open("w") as stream:
        stream.write(text)
        stream.flush()
        os.fsync(stream.fileno())
    os.replace(temporary, path)
    if sync_directory:
        directory = os.open(path.parent, os.O_RDONLY)
        try:
            os.fsync(directory)
        finally:
            os.close(directory)


def read_journal(folder: Path | str) -> JournalRecord:
    """The journal's last record.

    Raises:
        InvalidParameterError: If the folder has no journal, or it is not one.
    """
    path = Path(folder) / JOURNAL_NAME
    try:
        data = json.loads(path.read_text())
        return JournalRecord(
            str(data["drawing_sha256"]), int(data["drawn_sample"]), int(data["stroke"]),
            float(data["along_stroke_m"]), str(data["status"]), float(data["time_s"]),
        )  # fmt: skip
    except FileNotFoundError:
        raise InvalidParameterError(
            "--resume", str(path), "a folder an execution has run in (no journal there)"
        ) from None
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise InvalidParameterError("--resume", str(path), f"a readable journal ({exc})") from None


class Journal:
    """The writer: ``with Journal(folder, q_plan, ...) as journal: journal.at(k, q)``.

    Args:
        folder: The drawing folder.
        q_plan_rad: The drawing's planned joints, (N, 7) [rad].
        stroke: Each planned sample's stroke, (N,) (-1 off the board).
        along_stroke_m: How far along its stroke each planned sample is, (N,) [m].
        plan_sample: The drawing's sample each row of the stream plays (-1 before it);
            ``at`` takes the stream's rows.
        first_sample: The drawing's sample the stream starts drawing from (a resume's).
        keep: Write the journal (False: follow the run for its progress only).
    """

    def __init__(
        self,
        folder: Path | str,
        q_plan_rad: FloatArray,
        stroke: FloatArray,
        along_stroke_m: FloatArray,
        plan_sample: Any,
        first_sample: int = 0,
        keep: bool = True,
    ) -> None:
        self.path = Path(folder) / JOURNAL_NAME
        self.keep = keep
        self.sha256 = drawing_hash(folder)
        self.q_plan, self.stroke, self.along = q_plan_rad, stroke, along_stroke_m
        self.plan_sample, self.first = np.asarray(plan_sample), first_sample
        self.drawn = first_sample - 1
        self.status = "running"
        self._finished = False
        self._latest: tuple[int, Any] | None = None
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._started = time.monotonic()
        self._thread = threading.Thread(target=self._run, name="pandapen-journal", daemon=True)

    def __enter__(self) -> Journal:
        self._write("started")
        self._thread.start()
        return self

    def __exit__(self, kind: object, error: object, trace: object) -> None:
        self._stop.set()
        self._thread.join()
        if error is not None and not self._finished:
            # Left by an interrupt, a signal or an error: the last record says so.
            why = "interrupted" if isinstance(error, KeyboardInterrupt) else str(error)
            self._update()
            self._write(f"stopped: {why or type(error).__name__}")

    def at(self, stream_sample: int, q_measured: Any) -> None:
        """The latest cycle: the stream's sample commanded and the joints measured."""
        self._latest = (stream_sample, q_measured)

    def hold(self, why: str | None) -> None:
        """Record a pause (``"paused: <why>"``) until ``hold(None)`` goes on."""
        self.status = "running" if why is None else f"paused: {why}"
        self._update()
        self._write(self.status)

    def finish(self, stopped: str | None) -> None:
        """The last record: finished, or stopped and why."""
        self._finished = True
        self._stop.set()
        self._thread.join()
        self._update()
        self._write("finished" if stopped is None else f"stopped: {stopped}")

    def _update(self) -> None:
        latest = self._latest
        if latest is None:
            return
        row = min(max(int(latest[0]), 0), len(self.plan_sample) - 1)
        k = int(self.plan_sample[row])
        if k < self.first:
            return
        k = min(k, len(self.q_plan) - 1)
        low = max(self.first, self.drawn, k - SEARCH_BEHIND)
        window = self.q_plan[low : k + 1]
        if not len(window):
            return
        gap = np.abs(window - np.asarray(latest[1], dtype=np.float64)).max(axis=1)
        reached = low + int(np.argmin(gap))
        self.drawn = max(self.drawn, reached)

    def _write(self, status: str) -> None:
        if not self.keep:
            return
        k = self.drawn
        record = {
            "drawing_sha256": self.sha256,
            "drawn_sample": int(k),
            "stroke": int(self.stroke[k]) if k >= 0 else -1,
            "along_stroke_m": float(self.along[k]) if k >= 0 else 0.0,
            "status": status,
            "time_s": time.monotonic() - self._started,
        }
        with self._lock:
            _write_atomically(self.path, json.dumps(record) + "\n", status != "running")

    def _run(self) -> None:
        while not self._stop.wait(JOURNAL_PERIOD_S):
            self._update()
            self._write(self.status)


def along_strokes(tip_in_world: FloatArray, stroke: FloatArray) -> FloatArray:
    """How far along its stroke each sample's pen tip is [m] (0 off the board)."""
    steps = np.linalg.norm(np.diff(tip_in_world, axis=0), axis=1)
    along = np.zeros(len(stroke))
    for k in range(1, len(stroke)):
        if stroke[k] >= 0 and stroke[k] == stroke[k - 1]:
            along[k] = along[k - 1] + steps[k - 1]
    return along


def resume_sample(
    record: JournalRecord,
    stroke: FloatArray,
    along_stroke_m: FloatArray,
    overlap_m: float,
) -> int:
    """The drawing's sample to go on from: ``overlap_m`` back along the stroke drawn last.

    Off the board (between strokes, or before the first), the next stroke's first sample.
    """
    k = max(record.drawn_sample, 0)
    if stroke[k] < 0:
        later = np.flatnonzero((np.arange(len(stroke)) > k) & (stroke >= 0))
        return int(later[0]) if later.size else len(stroke) - 1
    target = along_stroke_m[k] - overlap_m
    same = np.flatnonzero((stroke == stroke[k]) & (np.arange(len(stroke)) <= k))
    back = same[along_stroke_m[same] <= max(target, 0.0) + 1e-12]
    return int(back[-1]) if back.size else int(same[0])


def resume_start(folder: Path | str, plan: Any, overlap_m: float) -> int:
    """Where a stopped run of the drawing folder goes on: its journal's sample, backed off.

    Args:
        folder: The drawing folder.
        plan: Its ``PlannedTrajectory`` (``io.read_planned``).
        overlap_m: How far back along the stroke drawn last the pen goes on [m].

    Raises:
        InvalidParameterError: If the drawing changed since the journal was written, the
            run finished, or the folder has no strokes.
    """
    record = read_journal(folder)
    if record.drawing_sha256 != drawing_hash(folder):
        raise InvalidParameterError(
            "--resume",
            "a drawing changed since it ran",
            "the drawing the journal recorded (plan it again and run it whole, or --from-stroke N)",
        )
    if record.status == "finished":
        raise InvalidParameterError("--resume", "a finished drawing", "a stopped one")
    if plan.stroke is None or plan.tip_in_world is None:
        raise InvalidParameterError("--resume", "a folder without strokes", "pandapen draw's")
    along = along_strokes(plan.tip_in_world, plan.stroke)
    return resume_sample(record, plan.stroke, along, overlap_m)
