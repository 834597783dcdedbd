"""One run of a drawing folder on a robot at a time, stoppable from any page.

``RobotRun`` does what ``execute`` does, in two steps a page can put a question between:
``prepare`` reads and checks the folder, connects, and plans the approach from where the
arm is (nothing moves); ``go`` plays the checked stream with its pauses (each one asks
``ask``, a prompt on the page) and its journal, and records it beside the drawing.
``stop`` may come from any thread at any time: it stops the arm at once (franky's
``Robot.stop``, which preempts the running motion) and the run ends "stopped". A page
that closes does not end a run; a page that opens shows it.
"""

from __future__ import annotations

import contextlib
import gc
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InfeasibleError, PandapenError
from pandapen.io import check_for_robot, new_record_path, read_planned, write_csv
from pandapen.io.planned import PlannedTrajectory
from pandapen.run import connect, play
from pandapen.run.checked_run import ARM_NAMES, check_run, record_table, run_journal
from pandapen.run.execution import ExecutionRecord
from pandapen.run.journal import Journal, resume_start
from pandapen.run.pauses import StreamPause, play_with_pauses
from pandapen.run.preflight import RunStream

if TYPE_CHECKING:
    from pandapen.drawing import Board
    from pandapen.robot import PenModel
    from pandapen.touch import Location, ProbeSettings

__all__ = ["DRY_RUN_M", "Prepared", "RobotRun", "RunStatus"]

DRY_RUN_M = 0.02
"""How far above the board a dry run keeps the pen [m]."""
RESUME_OVERLAP_M = 0.002
"""How far back along the stroke a resumed run goes on [m]."""
RESTOP_S = 0.05
"""A motion still running after a stop is stopped again at most this often [s]."""
STOPPED = "stopped from the studio"
"""Why a run stopped, when Stop was pressed."""


@dataclass(frozen=True)
class Prepared:
    """A run checked and ready, nothing moved yet: the question to ask before it moves.

    Attributes:
        question: What will move, for how long, in words.
        folder: The drawing folder.
        plan: Its planned trajectory (raised for a dry run).
        stream: The references from where the arm is to the retreat's end.
        pauses: Where the stream waits for the user.
        dry_run: Whether the pen stays ``DRY_RUN_M`` above the board.
        start_sample: The drawing's sample it goes on from (None: from its start).
    """

    question: str
    folder: Path
    plan: PlannedTrajectory
    stream: RunStream
    pauses: tuple[StreamPause, ...]
    dry_run: bool
    start_sample: int | None


@dataclass(frozen=True)
class RunStatus:
    """What a run is doing, for a page to show.

    Attributes:
        state: ``idle``, ``connecting``, ``ready`` (asked), ``running``, ``paused``,
            ``finished``, ``stopped``, ``failed``, or ``locating`` and ``located`` (the
            board probed).
        message: The last thing said, in words.
        share: Share of the drawing's samples drawn, 0 to 1.
        q_rad: The arm's measured joints, last seen [rad] (None before a connection).
    """

    state: str
    message: str
    share: float
    q_rad: FloatArray | None


class RobotRun:
    """The studio's robot: at most one run at a time, and a stop that always works."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._robot: Any = None
        self._host: str | None = None
        self._journal: Journal | None = None
        self._samples = 1
        self._q: FloatArray | None = None
        self._plan: PlannedTrajectory | None = None
        self._stopped = threading.Event()
        self._stop_sent = 0.0  # when the arm was last told to stop [s, monotonic]
        self.state = "idle"
        self.message = ""

    def status(self) -> RunStatus:
        """The run now."""
        share = 0.0
        if self._journal is not None:
            share = min(max(self._journal.drawn + 1, 0) / self._samples, 1.0)
        return RunStatus(self.state, self.message, share, self._q)

    def ink(self, max_points: int = 4000) -> tuple[FloatArray, np.ndarray] | None:
        """The planned pen tip up to the sample drawn, and where it is on the board.

        Returns:
            The tip (K, 3) [m] and whether each is on a stroke (K,), thinned to at most
            ``max_points``; None before a run has drawn.
        """
        plan, journal = self._plan, self._journal
        if plan is None or journal is None or plan.tip_in_world is None or plan.stroke is None:
            return None
        drawn = min(journal.drawn, len(plan.tip_in_world) - 1)
        if drawn < 1:
            return None
        stride = max(1, -(-len(plan.tip_in_world) // max_points))
        picks = np.arange(0, drawn + 1, stride)
        on = plan.stroke >= 0
        down = np.array([on[picks[max(j - 1, 0)] : k + 1].all() for j, k in enumerate(picks)])
        return plan.tip_in_world[picks], down

    @property
    def busy(self) -> bool:
        """Whether a run is being prepared or is moving (another is refused)."""
        return self.state in ("connecting", "running", "paused", "locating")

    def prepare(
        self,
        folder: Path | str,
        host: str,
        *,
        dry_run: bool = False,
        resume: bool = False,
        speed_factor: float = 0.5,
        ignore_realtime_kernel: bool = False,
    ) -> Prepared:
        """Check the folder, connect, plan the approach from where the arm is; move nothing.

        Raises:
            PandapenError: If a run is on, the folder or the arm refuse it, or the approach
                from where the arm is fails a check (the first failure is named).
        """
        with self._lock:
            if self.busy:
                raise InfeasibleError("a run is on: stop it or let it finish first")
            self.state, self.message = "connecting", f"connecting to {host}"
        try:
            return self._prepare(
                Path(folder), host, dry_run, resume, speed_factor, ignore_realtime_kernel
            )
        except PandapenError as error:
            self.state, self.message = "failed", str(error)
            raise

    def _prepare(
        self, folder: Path, host: str, dry: bool, resume: bool, factor: float, ignore: bool
    ) -> Prepared:
        plan = read_planned(folder)
        if dry:
            from pandapen.run.dry_run import raised_plan

            plan = raised_plan(plan, DRY_RUN_M)
        check_for_robot(plan, plan.robot, None)
        robot = self._connected(host, factor, ignore)
        self._q = np.asarray(robot.state.q, dtype=np.float64)
        start = resume_start(folder, plan, RESUME_OVERLAP_M) if resume else None
        checked = check_run(robot, plan, plan.robot, start_sample=start, speed_factor=factor)
        how = f"a dry run, the pen {DRY_RUN_M * 1e3:g} mm above the board" if dry else "drawing"
        count = len(checked.pauses)
        waits = f", {count} pause{'s' if count > 1 else ''} for you" if count else ""
        question = (
            f"Move the {ARM_NAMES.get(plan.robot, plan.robot)} at {host}? Approach "
            f"{checked.approach.duration_s:.1f} s from where it is, {how} for "
            f"{checked.drawing_s:.1f} s{waits}, retreat {checked.retreat_s:.1f} s."
        )
        self.state, self.message = "ready", question
        return Prepared(question, folder, plan, checked.stream, checked.pauses, dry, start)

    def go(self, prepared: Prepared, ask: Callable[[str], bool]) -> str:
        """Play a prepared run to its end, or until it is stopped; its outcome in words.

        Args:
            prepared: What ``prepare`` returned (the user said yes to its question).
            ask: Called at each pause with what to do (a pen change): True goes on.
        """
        with self._lock:
            if self.busy or self._robot is None:
                raise InfeasibleError("a run is on, or no arm is connected")
            self.state, self.message = "running", "running"
            self._stopped.clear()
        robot, plan, stream = self._robot, prepared.plan, prepared.stream
        self._samples = max(len(plan.q_rad), 1)
        self._plan = plan
        journal = run_journal(
            prepared.folder, plan, stream, prepared.start_sample, keep=not prepared.dry_run
        )
        self._journal = journal

        def on_cycle(k: int, q: Any) -> None:
            journal.at(k, q)
            self._q = np.asarray(q)
            if self._stopped.is_set():  # a cycle after the stop: the arm is told again
                self._stop_again()

        def on_pause(pause: StreamPause) -> bool:
            if self._stopped.is_set():
                return False
            text = pause.planned.pause.describe()
            journal.hold(text)
            self.state, self.message = (
                "paused",
                f"paused before stroke {pause.planned.pause.before_stroke}: {text}",
            )
            go_on = ask(text) and not self._stopped.is_set()
            journal.hold(None)
            self.state = "running"
            return go_on

        def play_part(part: RunStream, follow: Any) -> Any:
            if self._stopped.is_set():  # stopped as a pause was answered: the part never starts
                none = np.zeros((0, 7))
                return ExecutionRecord(
                    np.zeros(0), np.zeros(0, dtype=np.int64), none, none, none, STOPPED
                )
            return play(robot, part, pen_force_N=plan.pen_force_N, on_cycle=follow)

        try:
            with journal:
                record, _ = play_with_pauses(
                    robot, stream, list(prepared.pauses), play_part, on_pause, on_cycle
                )
                stopped = STOPPED if self._stopped.is_set() else record.stopped
                journal.finish(stopped)
        except PandapenError as error:
            self.state, self.message = "failed", str(error)
            raise
        except BaseException as error:  # a bug or an interrupt: the arm stopped, then it goes on
            self.stop()
            self.state, self.message = "failed", f"{type(error).__name__}: {error}"
            raise
        self._record(prepared, record)
        if stopped is None:
            self.state, self.message = "finished", "the drawing is done"
        else:
            self.state, self.message = "stopped", f"stopped: {stopped}"
        return self.message

    def _record(self, prepared: Prepared, record: Any) -> None:
        """The cycles played, beside the drawing (as execute writes them)."""
        stem = "executed-dry-run" if prepared.dry_run else "executed"
        header, table = record_table(record, prepared.stream)
        write_csv(new_record_path(prepared.folder, stem), header, table)

    def locate(
        self,
        host: str,
        model: PenModel,
        guess: Board,
        area_m: tuple[float, float],
        *,
        ignore_realtime_kernel: bool = False,
        settings: ProbeSettings | None = None,
    ) -> Location:
        """Find the board by touch near ``guess`` (``touch.locate_board``): the run's arm.

        The caller asks first (``locate_question``); Stop ends it as it ends a run.

        Raises:
            PandapenError: If a run is on, a probe's motion fails a check, no board is
                felt, a push is too large, or the points are not on one plane.
        """
        from pandapen.touch import locate_board

        with self._lock:
            if self.busy:
                raise InfeasibleError("a run is on: stop it or let it finish first")
            self.state, self.message = "locating", f"probing the board near {host}"
            self._stopped.clear()
        try:
            robot = self._connected(host, 0.5, ignore_realtime_kernel)
            self._q = np.asarray(robot.state.q, dtype=np.float64)

            def progress(done: int, total: int) -> None:
                self.message = f"probing point {done + 1} of {total}"

            location = locate_board(robot, model, guess, area_m, settings, progress=progress)
        except PandapenError as error:
            stopped = self._stopped.is_set()
            self.state = "stopped" if stopped else "failed"
            self.message = "stopped while probing" if stopped else str(error)
            raise
        offset, tilt = (location.record.offset_m or 0.0), (location.record.tilt_deg or 0.0)
        self.state = "located"
        self.message = (
            f"board found {offset * 1e3:+.2f} mm along its normal from the one planned, "
            f"tilted {tilt:.2f} deg (uncertainty {location.record.uncertainty_m * 1e3:g} mm)"
        )
        return location

    def _connected(self, host: str, factor: float, ignore: bool) -> Any:
        """The arm at ``host``, connected once and kept."""
        if self._robot is None or self._host != host:
            self._robot = connect(host, factor, ignore_realtime_kernel=ignore)
            self._host = host
        return self._robot

    def _stop_robot(self) -> None:
        """Tell the arm to stop its motion (nothing when none runs or the link is gone)."""
        self._stop_sent = time.monotonic()
        robot = self._robot
        if robot is not None:
            with contextlib.suppress(Exception):  # no motion running, or the link gone
                robot.stop()

    def _stop_again(self) -> None:
        """From the control loop: stop the arm again, at most every ``RESTOP_S``.

        From a thread of its own: the control loop must not wait on the arm.
        """
        if time.monotonic() - self._stop_sent >= RESTOP_S:
            self._stop_sent = time.monotonic()
            threading.Thread(target=self._stop_robot, daemon=True).start()

    def close(self) -> None:
        """Stop the arm and let its connection go (a robot server takes one client)."""
        self.stop()
        self._robot, self._host = None, None
        gc.collect()  # franky closes the connection when its Robot is collected

    def cancel(self) -> None:
        """The question was answered no: nothing moves, the run is set aside."""
        if self.state == "ready":
            self.state, self.message = "idle", "cancelled: nothing moved"

    def stop(self) -> None:
        """Stop the arm now, whatever it is doing (safe to call at any time, any thread).

        A motion that starts or goes on after the stop (it was between its check and its
        start, or the stop did not reach the arm) is stopped again at its next control
        cycle; a part of the drawing not begun never starts.
        """
        self._stopped.set()
        self._stop_robot()
        if self.state in ("ready", "connecting"):
            self.state, self.message = "stopped", "stopped before anything moved"
