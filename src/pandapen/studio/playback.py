"""The preview on the page: the arm, its ink and its margins at the slider's time, played.

``Playback`` holds the plan's ``Timeline`` while it matches what the page shows. Play runs
it from the slider's time to the end in a thread of its own, moving the slider as it goes
(Pause, or any change of the drawing or the board, stops it); a slider moved by hand shows
that instant.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Any

from pandapen.drawing.board import Board
from pandapen.studio.preview import Timeline
from pandapen.studio.scene import show_ink

__all__ = ["FRAME_S", "Playback"]

FRAME_S = 1.0 / 20.0
"""How often a playing preview updates the page [s]."""


class Playback:
    """A plan's preview on the page.

    Args:
        gui: The panel: its Play button, time slider, playback speed and ``where`` text.
        arm: The arm in the scene (``scene.ArmView``).
        scene: The page's 3-D scene, where the ink is drawn.
        board: The board the ink lies on, as it is now.
        spawn: Starts a thread of the studio's: ``spawn(target, name)``.
    """

    def __init__(
        self,
        gui: Any,
        arm: Any,
        scene: Any,
        board: Callable[[], Board],
        spawn: Callable[[Callable[[], None], str], None],
    ) -> None:
        self.gui, self.arm, self.scene = gui, arm, scene
        self._board, self._spawn = board, spawn
        self.timeline: Timeline | None = None
        self._playing = threading.Event()
        self._setting_slider = False

    def load(self, timeline: Timeline) -> None:
        """A new plan's preview: the slider over its duration, at its start."""
        self.stop()
        self.timeline = timeline
        self.gui.slider.max = round(timeline.duration_s, 2)
        self.gui.slider.value = 0.0
        self.gui.play.disabled = self.gui.slider.disabled = False
        self.show_at(0)

    def forget(self) -> None:
        """The plan no longer matches what is shown: no preview, no ink."""
        self.stop()
        self.timeline = None
        self.scene.remove_by_name("/ink")

    def stop(self) -> None:
        """Stop playing (the playing thread ends at its next frame)."""
        self._playing.clear()

    def show_at(self, index: int) -> None:
        """The arm, the ink and the margins at a sample of the preview."""
        timeline = self.timeline
        if timeline is None:
            return
        self.arm.show(timeline.q_rad[index])
        tip, down = timeline.ink_until(index)
        show_ink(self.scene, tip, down, self._board())
        self.gui.where.content = timeline.describe(index)

    def play(self) -> None:
        """Play the preview from the slider's time to the end; pressed again, pause it."""
        if self._playing.is_set():
            self._playing.clear()
            return
        if self.timeline is None:
            return
        self._playing.set()
        self._spawn(self._played, "pandapen-studio-preview")

    def slid(self) -> None:
        """The slider moved by the user: show that instant."""
        if self._setting_slider or self.timeline is None:
            return
        self.show_at(self.timeline.index_at(float(self.gui.slider.value)))

    def _played(self) -> None:
        timeline, gui = self.timeline, self.gui
        if timeline is None:
            return
        gui.play.label = "Pause"
        t = float(gui.slider.value)
        if t >= timeline.duration_s - 1e-6:
            t = 0.0
        last = time.monotonic()
        while self._playing.is_set() and self.timeline is timeline:
            now = time.monotonic()
            t = min(t + (now - last) * float(gui.speed.value), timeline.duration_s)
            last = now
            self._setting_slider = True
            gui.slider.value = round(t, 2)
            self._setting_slider = False
            self.show_at(timeline.index_at(t))
            if t >= timeline.duration_s:
                break
            time.sleep(FRAME_S)
        self._playing.clear()
        gui.play.label = "Play"
