"""The studio's control panel: Stop, then a tab for each step, wired to ``app.Studio``.

Stop first, then tabs for the drawing, the board and the plan, the preview and the
robot, each control wired to one action of the studio.

The tabs keep the panel short: Stop, above them, never scrolls out of sight.

Questions before motion and at pauses are modals shown on every open page; each has its
own Stop. Nothing here decides anything: it reads the controls and calls the studio.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pandapen.drawing import font_names
from pandapen.errors import PandapenError

__all__ = ["Panel", "build_panel"]


class Panel:
    """The panel's controls (viser handles) and its two kinds of question."""

    def __init__(self, gui: Any) -> None:
        self._gui = gui
        self.message: Any = None
        self.drawing_info: Any = None
        self.board_info: Any = None
        self.board_origin: Any = None
        self.place: Any = None
        self.place_info: Any = None
        self.verdict: Any = None
        self.progress: Any = None
        self.plan: Any = None
        self.nearby: Any = None
        self.nearby_info: Any = None
        self.nearby_apply: Any = None
        self.play: Any = None
        self.slider: Any = None
        self.speed: Any = None
        self.where: Any = None
        self.write: Any = None
        self.run_button: Any = None
        self.dry_run: Any = None
        self.resume: Any = None
        self.robot_host: Any = None
        self.run_progress: Any = None
        self.run_info: Any = None
        self.stop_handlers: list[Callable[[], None]] = []

    def confirm(self, question: str, on_yes: Callable[[], None], on_no: Callable[[], None]) -> None:
        """Ask before a motion: Move or Cancel (and Stop), on every page."""
        gui = self._gui
        with gui.add_modal("Move the arm?") as modal:
            gui.add_markdown(question)
            yes = gui.add_button("Move", color="green")
            no = gui.add_button("Cancel")
            stop = gui.add_button("Stop", color="red")

        def answer(go: bool) -> None:
            modal.close()
            (on_yes if go else on_no)()

        yes.on_click(lambda _e: answer(True))
        no.on_click(lambda _e: answer(False))
        stop.on_click(lambda _e: (modal.close(), [h() for h in self.stop_handlers]))

    def pause_prompt(self, text: str, on_answer: Callable[[bool], None]) -> None:
        """A pause of the drawing (a pen change): Go on or Stop here."""
        gui = self._gui
        with gui.add_modal("Paused") as modal:
            gui.add_markdown(f"The pen is up above the board. {text[0].upper()}{text[1:]}.")
            go = gui.add_button("Go on", color="green")
            stop = gui.add_button("Stop here", color="red")

        def answer(go_on: bool) -> None:
            modal.close()
            on_answer(go_on)

        go.on_click(lambda _e: answer(True))
        stop.on_click(lambda _e: answer(False))


def _guarded(studio: Any, action: Callable[[], Any]) -> Callable[[Any], None]:
    """A click handler: the action, a pandapen error shown on the page (never a crash)."""

    def handler(_event: Any) -> None:
        try:
            action()
        except PandapenError as error:
            studio.notify("Refused", str(error), error=True)

    return handler


def _later(studio: Any, name: str, action: Callable[[], Any]) -> Callable[[Any], None]:
    """A click handler for long work: the action in a thread of its own."""
    return lambda _event: studio.in_background(name, action)


def build_panel(gui: Any, studio: Any) -> Panel:
    """Add the controls to the page and wire them to the studio."""
    panel = Panel(gui)
    gui.configure_theme(control_width="large")
    stop = gui.add_button("Stop", color="red", hint="Stops the arm at once, from any page")
    stop.on_click(lambda _e: studio.stop_everything())
    panel.stop_handlers.append(studio.stop_everything)
    panel.message = gui.add_markdown("")

    tabs = gui.add_tab_group()
    with tabs.add_tab("Drawing"):
        text = gui.add_text("Text", "pandapen")
        font = gui.add_dropdown("Font", list(font_names()), initial_value="futural")
        draw_text = gui.add_button("Draw this text")
        upload = gui.add_upload_button("Upload SVG", mime_type="image/svg+xml")
        height = gui.add_number("Height [mm]", 40.0, min=5.0, max=500.0, step=1.0)
        rotate = gui.add_number("Rotation [deg]", 0.0, min=-180.0, max=180.0, step=1.0)
        pen_change = gui.add_checkbox("Pen change between layers", False)
        panel.drawing_info = gui.add_markdown("")

    def set_text() -> None:
        studio.session.set_text(str(text.value), str(font.value))
        studio.drawing_changed()

    def set_size() -> None:
        studio.session.set_size(float(height.value) * 1e-3, float(rotate.value))
        studio.drawing_changed()

    def uploaded(event: Any) -> None:
        file = event.target.value
        try:
            studio.upload(file.name, file.content)
        except PandapenError as error:
            studio.notify("Upload refused", str(error), error=True)

    draw_text.on_click(_guarded(studio, set_text))
    height.on_update(_guarded(studio, set_size))
    rotate.on_update(_guarded(studio, set_size))
    upload.on_upload(uploaded)

    def set_pen_change() -> None:
        studio.session.set_pen_change(bool(pen_change.value))
        studio.drawing_changed()

    pen_change.on_update(_guarded(studio, set_pen_change))

    with tabs.add_tab("Plan"):
        origin = tuple(float(v) for v in studio.session.board.origin_in_world)
        panel.board_origin = gui.add_vector3("Board origin [m]", origin, step=0.001)
        panel.board_info = gui.add_markdown("")
        panel.place = gui.add_button("Map where it fits")
        panel.place_info = gui.add_markdown("")
        law = gui.add_dropdown("Timing", ("optimal", "constant"), initial_value="optimal")
        speed = gui.add_number("Pen speed [mm/s]", 50.0, min=5.0, max=300.0, step=5.0)
        factor = gui.add_slider("Speed factor", 0.1, 1.0, 0.05, 0.5)
        panel.plan = gui.add_button("Plan", color="blue")
        panel.progress = gui.add_progress_bar(0.0, visible=False, animated=True)
        panel.verdict = gui.add_markdown("Not planned yet: press **Plan**.")
        panel.nearby = gui.add_button("What works nearby?", visible=False)
        panel.nearby_info = gui.add_markdown("")
        panel.nearby_apply = gui.add_button("Move the board there", visible=False)

    def set_timing() -> None:
        studio.session.set_timing(
            law=str(law.value), pen_speed_m_s=float(speed.value) * 1e-3,
            speed_factor=float(factor.value),
        )  # fmt: skip
        studio.forget_plan()

    def typed() -> None:
        if not studio.setting_board:
            studio.board_typed(panel.board_origin.value)

    panel.board_origin.on_update(_guarded(studio, typed))
    for control in (law, speed, factor):
        control.on_update(_guarded(studio, set_timing))
    panel.plan.on_click(_later(studio, "plan", studio.plan_controls.plan))
    panel.nearby.on_click(_later(studio, "nearby", studio.plan_controls.nearby))
    panel.place.on_click(_later(studio, "place", studio.plan_controls.place_map))
    panel.nearby_apply.on_click(_guarded(studio, studio.plan_controls.apply_nearby))

    with tabs.add_tab("Preview"):
        panel.play = gui.add_button("Play", disabled=True)
        panel.slider = gui.add_slider("Time [s]", 0.0, 1.0, 0.01, 0.0, disabled=True)
        panel.speed = gui.add_slider("Playback speed", 0.25, 4.0, 0.25, 1.0)
        panel.where = gui.add_markdown("")
    # The preview's player is made once the panel is: it plays on the panel's controls.
    panel.play.on_click(_guarded(studio, lambda: studio.playback.play()))
    panel.slider.on_update(lambda _e: studio.playback.slid())

    with tabs.add_tab("Robot"):
        panel.robot_host = gui.add_text("Robot address", studio.robot_host)
        panel.dry_run = gui.add_checkbox("Dry run (pen 20 mm above the board)", False)
        locate = gui.add_button("Locate the board by touch")
        panel.write = gui.add_button("Write drawing folder", disabled=True)
        panel.run_button = gui.add_button("Run on the robot", color="green", disabled=True)
        panel.resume = gui.add_button("Resume", disabled=True)
        panel.run_progress = gui.add_progress_bar(0.0)
        panel.run_info = gui.add_markdown("")
    runs = studio.run_controls
    locate.on_click(_later(studio, "locate", runs.prepare_locate))
    panel.write.on_click(_guarded(studio, runs.write))
    panel.run_button.on_click(
        _later(studio, "prepare", lambda: runs.prepare_run(dry_run=bool(panel.dry_run.value)))
    )
    panel.resume.on_click(
        _later(studio, "resume", lambda: runs.prepare_run(dry_run=False, resume=True))
    )
    return panel
