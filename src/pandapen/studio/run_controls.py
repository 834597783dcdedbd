"""The page's Robot tab: the drawing folder written, a run or a probe asked for, followed.

``RunControls`` writes the plan's folder (only a feasible plan's), prepares a run through
the studio's ``RobotRun`` (connect, check, plan the approach) and asks on every open page
before anything moves; a pause of the drawing asks again. While a run moves, the page
shows the live arm, its ink, the progress and the run's state.
"""

from __future__ import annotations

import re
import threading
import time
from pathlib import Path
from typing import TYPE_CHECKING

from pandapen.errors import InvalidParameterError
from pandapen.io import write_drawing_folder
from pandapen.studio.robot_run import Prepared
from pandapen.studio.scene import show_ink

if TYPE_CHECKING:
    from pandapen.studio.app import Studio

__all__ = ["INK_EVERY", "MIN_PROBED_M", "RUN_FRAME_S", "RUN_INK_POINTS", "RunControls"]

MIN_PROBED_M = 0.05
"""The probed area is at least this wide and high, whatever the drawing's size [m]."""
RUN_FRAME_S = 0.2
"""How often a run updates the page [s]: seldom, for the robot's 1 kHz callback shares
this process (and its interpreter lock) with the page's updates."""
INK_EVERY = 10
"""A run's ink is sent to the page every this many of its frames."""
RUN_INK_POINTS = 1500
"""A run's ink on the page is thinned to this many points."""


class RunControls:
    """What the Robot tab's buttons do, for the studio they belong to.

    Args:
        studio: The studio (its session, robot run, page and output folder).
    """

    def __init__(self, studio: Studio) -> None:
        self.studio = studio
        self._answer = threading.Event()
        self._go_on = False

    def robot_address(self) -> str:
        """The address typed in the Robot tab.

        Raises:
            InvalidParameterError: If none is.
        """
        host = str(self.studio.gui.robot_host.value).strip()
        if not host:
            raise InvalidParameterError("robot address", host, "the robot's address")
        return host

    def write(self) -> Path:
        """Write the drawing folder (the files ``draw`` writes), only for a feasible plan.

        Raises:
            InvalidParameterError: If there is no plan, or it is not feasible.
        """
        studio = self.studio
        plan = studio.session.plan
        if plan is None or not plan.feasible:
            raise InvalidParameterError(
                "plan", "none or not feasible", "a feasible plan (press Plan first)"
            )
        stem = re.sub(r"[^A-Za-z0-9_-]+", "-", plan.drawing.source if plan.drawing else "")
        folder = studio.out_dir / (stem.strip("-")[:40] or "drawing")
        write_drawing_folder(plan, folder)
        studio.folder = folder
        studio.gui.run_info.content = f"wrote {folder}"
        return folder

    def prepare_run(self, *, dry_run: bool, resume: bool = False) -> None:
        """Connect, check, plan the approach, then ask before anything moves."""
        studio = self.studio
        folder = studio.folder or self.write()
        prepared = studio.run.prepare(
            folder, self.robot_address(), dry_run=dry_run, resume=resume,
            ignore_realtime_kernel=studio.ignore_realtime_kernel,
        )  # fmt: skip
        studio.gui.confirm(prepared.question, lambda: self._go(prepared), studio.run.cancel)

    def prepare_locate(self) -> None:
        """Ask, then find the board by touch over the drawing's area (``RobotRun.locate``)."""
        studio = self.studio
        host = self.robot_address()
        width, height = studio.session.drawing.size_m
        area = (max(width, MIN_PROBED_M), max(height, MIN_PROBED_M))
        question = (
            f"Probe the board with the arm at {host}? It moves, checked, above 5 points over "
            f"{area[0] * 1e3:.0f} x {area[1] * 1e3:.0f} mm of the board and comes down its "
            "normal at 8 mm/s until it feels it, then goes back up; a push above 10 N stops it."
        )
        studio.gui.confirm(
            question, lambda: studio.in_background("locate", lambda: self._locate(host, area)),
            studio.run.cancel,
        )  # fmt: skip

    def release(self, go_on: bool = False) -> None:
        """Answer a pause's question (from Stop, or as the studio closes: do not go on)."""
        self._go_on = go_on
        self._answer.set()

    def follow(self, closing: threading.Event) -> None:
        """Until ``closing`` is set: while a run moves, the live arm, its ink and its state."""
        studio, shown, frame = self.studio, None, 0
        while not closing.is_set():
            frame += 1
            status = studio.run.status()
            key = (status.state, status.message, round(status.share, 2))
            if status.state in ("running", "paused") and status.q_rad is not None:
                studio.arm.show(status.q_rad)
                ink = studio.run.ink(RUN_INK_POINTS) if frame % INK_EVERY == 0 else None
                if ink is not None:
                    show_ink(studio.scene, ink[0], ink[1], studio.session.board)
            if key != shown:
                shown = key
                studio.gui.run_progress.value = 100.0 * status.share
                studio.gui.run_info.content = f"**{status.state}**: {status.message}"
                studio.gui.resume.disabled = status.state != "stopped"
            time.sleep(RUN_FRAME_S)

    def _locate(self, host: str, area: tuple[float, float]) -> None:
        from pandapen.io import OutputSet, board_file_text

        studio = self.studio
        location = studio.run.locate(
            host, studio.model, studio.session.board, area,
            ignore_realtime_kernel=studio.ignore_realtime_kernel,
        )  # fmt: skip
        record = location.record
        studio.move_board_to(record.board)
        studio.session.set_timing(touch_band_m=record.uncertainty_m)
        studio.out_dir.mkdir(parents=True, exist_ok=True)
        with OutputSet() as outputs:
            outputs.stage(studio.out_dir / "board.json").write_text(board_file_text(record))
            outputs.commit()
        studio.notify("Board found", f"{studio.run.message}; wrote {studio.out_dir / 'board.json'}")

    def _go(self, prepared: Prepared) -> None:
        studio = self.studio

        def ask(text: str) -> bool:
            self._answer.clear()
            studio.gui.pause_prompt(text, self.release)
            self._answer.wait()
            return self._go_on and not studio.closing.is_set()

        studio.in_background("run", lambda: studio.run.go(prepared, ask))
