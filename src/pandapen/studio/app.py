"""``Studio``: the page, its controls, and what each one does (a thin adapter).

Every control calls the session (``session.StudioSession``), the robot's run
(``robot_run.RobotRun``) or the scene (``scene``); long work (a plan, a placement map, a
run) goes on in a thread of its own while the page shows its progress. The controls are
the server's, shared by every open page: a page that opens mid-run sees the run, and
"Stop" works from any of them. Stop is the panel's first control, always shown.
"""

from __future__ import annotations

import contextlib
import io
import re
import socket
import threading
import time
from pathlib import Path
from typing import Any

import numpy as np

from pandapen.errors import InvalidParameterError, MissingDependencyError, PandapenError
from pandapen.io import write_drawing_folder
from pandapen.planning import PLAN_STAGES
from pandapen.planning.approach import READY_POSE_RAD
from pandapen.robot import load_model
from pandapen.studio.preview import Timeline
from pandapen.studio.robot_run import Prepared, RobotRun
from pandapen.studio.scene import (
    ArmView,
    board_from_pose,
    board_pose,
    show_board,
    show_ink,
    show_markers,
    show_strokes,
)
from pandapen.studio.session import StudioSession

__all__ = ["LOOPBACK", "Studio"]

LOOPBACK = "127.0.0.1"
"""Where the page listens by default, without a token."""
FRAME_S = 1.0 / 20.0
"""How often a playing preview or a run updates the page [s]."""
MIN_PROBED_M = 0.05
"""The probed area is at least this wide and high, whatever the drawing's size [m]."""
RUN_FRAME_S = 0.2
"""How often a run updates the page [s]: seldom, for the robot's 1 kHz callback shares
this process (and its interpreter lock) with the page's updates."""
INK_EVERY = 10
"""A run's ink is sent to the page every this many of its frames."""
RUN_INK_POINTS = 1500
"""A run's ink on the page is thinned to this many points."""


class Studio:
    """The studio's server: the page at ``url`` once ``start`` returns.

    Args:
        robot: ``"panda"`` or ``"fr3"``.
        host: The interface to listen on; another than loopback needs the token.
        port: The port (0: any free one).
        robot_host: The robot's address shown in the page (franky's FCI address).
        out_dir: Where the drawing folders are written (one per drawing).
        ignore_realtime_kernel: Connect to an arm without a real-time kernel (a simulator).
        token: The token the page's address must carry; by default none on loopback and
            a fresh one on any other interface.
    """

    def __init__(
        self,
        *,
        robot: str = "panda",
        host: str = LOOPBACK,
        port: int = 8080,
        robot_host: str = "",
        out_dir: Path | str = "studio-drawings",
        ignore_realtime_kernel: bool = False,
        token: str | None = None,
    ) -> None:
        from pandapen.studio.gate import new_token

        self.session = StudioSession(robot)
        self.run = RobotRun()
        self.host, self.port, self.robot_host = host, port, robot_host
        self.out_dir = Path(out_dir)
        self.ignore_realtime_kernel = ignore_realtime_kernel
        self.token = token if token is not None or _loopback(host) else new_token()
        self.model = load_model(robot=robot, locked_joints={})
        self.timeline: Timeline | None = None
        self.folder: Path | None = None
        self._playing = threading.Event()
        self._closing = threading.Event()
        self._answer = threading.Event()
        self._go_on = False
        self._setting_slider = False
        self.setting_board = False
        self._server: Any = None
        self._gate: Any = None
        self._threads: list[threading.Thread] = []
        self.url = ""

    # -- the server ---------------------------------------------------------------------

    def start(self) -> str:
        """Serve the page; its address (with the token when it needs one).

        Raises:
            MissingDependencyError: If viser is not installed (``pandapen[studio]``).
        """
        try:
            import viser
        except ImportError as exc:
            raise MissingDependencyError("viser", "studio", "pandapen studio") from exc
        inner = (self.host, self.port) if self.token is None else ("127.0.0.1", 0)
        with contextlib.redirect_stdout(io.StringIO()):  # viser prints its addresses
            self._server = viser.ViserServer(host=inner[0], port=inner[1], verbose=False)
        self._server.scene.set_up_direction("+z")
        # In front of the board, to the side of the arm: the drawing and the arm both seen.
        board = self.session.board
        origin, normal = board.origin_in_world, board.normal_in_world
        side = np.cross(np.array([0.0, 0.0, 1.0]), normal)
        side = side / max(float(np.linalg.norm(side)), 1e-9)
        eye = origin + 0.75 * normal + 0.6 * side + np.array([0.0, 0.0, 0.2])
        self._server.initial_camera.position = tuple(float(v) for v in eye)
        self._server.initial_camera.look_at = tuple(float(v) for v in origin + 0.1 * normal)
        self._build()
        if self.token is None:
            self.url = f"http://{self.host}:{self._server.get_port()}/"
        else:
            from pandapen.studio.gate import Gate

            self._gate = Gate(self.host, self.port, self._server.get_port(), self.token)
            try:
                self._gate.start()
            except OSError as error:
                self.stop()
                raise InvalidParameterError(
                    "--port", self.port, f"a port free on {self.host} ({error})"
                ) from None
            shown = socket.gethostname() if self.host in ("0.0.0.0", "::") else self.host
            self.url = f"http://{shown}:{self._gate.port}/{self.token}/"
        self._spawn(self._follow_run, "pandapen-studio-run-view")
        return self.url

    def stop(self) -> None:
        """Stop the arm if it moves, let the robot go, stop serving, remove the uploads."""
        self.run.close()
        self._closing.set()
        self._answer.set()
        self._playing.clear()
        if self._gate is not None:
            self._gate.stop()
        if self._server is not None:
            with contextlib.redirect_stdout(io.StringIO()):  # viser says it stopped
                self._server.stop()
        self.session.close()

    def _spawn(self, target: Any, name: str, *args: Any) -> None:
        thread = threading.Thread(target=target, args=args, name=name, daemon=True)
        self._threads.append(thread)
        thread.start()

    # -- the page ------------------------------------------------------------------------

    def _build(self) -> None:
        from pandapen.studio.panel import build_panel

        scene = self._server.scene
        scene.add_grid("/floor", width=2.0, height=2.0, cell_size=0.1, section_size=0.5)
        self.arm = ArmView(scene, self.model)
        self.arm.show(np.asarray(READY_POSE_RAD, dtype=np.float64))
        self.board_handle = show_board(scene, self.session.board)
        self.board_handle.on_update(lambda _event: self._board_dragged())
        show_strokes(scene, self.session.drawing)
        self.gui = build_panel(self._server.gui, self)
        self.say_drawing()
        self.say_board()

    def notify(self, title: str, body: str, *, error: bool = False) -> None:
        """A message on every open page, and the last one kept under Stop."""
        self.gui.message.content = f"**{title}**: {body}"
        for client in self._server.get_clients().values():
            with contextlib.suppress(Exception):  # a page closing meanwhile
                client.add_notification(
                    title, body, color="red" if error else "blue", auto_close_seconds=10.0
                )

    def say_drawing(self) -> None:
        """The drawing's facts in the panel: strokes, size, ink, layers, what is not drawn."""
        drawing = self.session.drawing
        width, height = drawing.size_m
        name = self.session.source.svg_name or drawing.source
        lines = [
            f"**{name}**: {len(drawing.strokes)} strokes, "
            f"{width * 1e3:.0f} x {height * 1e3:.0f} mm, ink {drawing.ink_length_m():.2f} m, "
            f"about {self.session.estimate_s():.0f} s at constant pen speed"
        ]
        if drawing.layers:
            names = ", ".join(layer.name or f"layer {layer.number}" for layer in drawing.layers)
            lines.append(f"layers, drawn in this order: {names}")
        lines += [
            f"- pause before stroke {p.before_stroke}: {p.describe()}" for p in drawing.pauses
        ]
        lines += [f"- {note}" for note in drawing.notes]
        self.gui.drawing_info.content = "\n\n".join(lines)

    def drawing_changed(self) -> None:
        """Show the new drawing on the board; the old plan and preview are gone."""
        show_strokes(self._server.scene, self.session.drawing)
        self.forget_plan()
        self.say_drawing()

    def forget_plan(self) -> None:
        """The plan no longer matches what is shown: drop it and its preview."""
        self._playing.clear()
        self.timeline, self.folder = None, None
        self._server.scene.remove_by_name("/ink")
        self.gui.verdict.content = "Not planned yet: press **Plan**."
        self.gui.nearby_apply.visible = False
        for control in (self.gui.play, self.gui.slider, self.gui.write, self.gui.run_button):
            control.disabled = True

    def _board_dragged(self) -> None:
        handle = self.board_handle
        board = board_from_pose(self.session.board, handle.position, handle.wxyz)
        self.session.use_board(board)
        self.forget_plan()
        self.say_board()

    def board_typed(self, origin_m: Any) -> None:
        """The board's origin typed in the panel: the board moves there, turned as it was."""
        from pandapen.drawing import Board

        board = self.session.board
        moved = Board(origin_m, board.normal_in_world, board.up_in_world, board.size_m)
        self.move_board_to(moved)

    def say_board(self) -> None:
        """The board's pose in the panel."""
        board = self.session.board
        o, n = board.origin_in_world, board.normal_in_world
        if tuple(self.gui.board_origin.value) != tuple(round(float(v), 4) for v in o):
            self.setting_board = True
            self.gui.board_origin.value = tuple(round(float(v), 4) for v in o)
            self.setting_board = False
        self.gui.board_info.content = (
            f"origin ({o[0]:.3f}, {o[1]:.3f}, {o[2]:.3f}) m, normal "
            f"({n[0]:.2f}, {n[1]:.2f}, {n[2]:.2f}); drag the handle to move and turn it"
        )

    def move_board_to(self, board: Any) -> None:
        """Put the board (and its handle) somewhere a search found."""
        self.session.use_board(board)
        self.board_handle.position, self.board_handle.wxyz = board_pose(board)
        self.forget_plan()
        self.say_board()

    # -- actions (called from the panel) ---------------------------------------------------

    def in_background(self, name: str, work: Any) -> None:
        """Run ``work`` in a thread; a pandapen error becomes a message on the page."""

        def run() -> None:
            try:
                work()
            except PandapenError as error:
                self.notify("Refused", str(error), error=True)
            except Exception as error:  # the page goes on; whatever moved is stopped
                self.run.stop()
                self.notify("Failed", f"{type(error).__name__}: {error}", error=True)

        self._spawn(run, f"pandapen-studio-{name}")

    def upload(self, name: str, content: bytes) -> None:
        """An SVG from the page, checked (``uploads``), drawn on the board."""
        self.session.upload_svg(name, content)
        self.drawing_changed()

    def plan(self) -> None:
        """Plan the drawing on the board; the verdict and the preview on the page."""
        gui = self.gui
        gui.plan.disabled = True
        gui.progress.visible, gui.progress.value = True, 5.0

        def progress(stage: str) -> None:
            gui.progress.value = 10.0 + 80.0 * PLAN_STAGES.index(stage) / len(PLAN_STAGES)
            gui.verdict.content = f"Planning: {stage}..."

        try:
            verdict = self.session.make_plan(progress)
        finally:
            gui.progress.value = 100.0
            gui.plan.disabled = False
        plan = self.session.plan
        lines = [f"**{verdict.headline}**"]
        if verdict.duration_s is not None:
            lines.append(f"drawing time {verdict.duration_s:.1f} s")
        if verdict.binding:
            lines.append(f"what binds: {verdict.binding}")
        if plan is not None:
            self.timeline = Timeline.from_plan(plan)
            worst = self.timeline.worst_margins_rad()
            lines.append(
                "joint margins over the motion [rad]: "
                + ", ".join(f"q{j + 1} {m:.2f}" for j, m in enumerate(worst))
            )
            gui.slider.max = round(self.timeline.duration_s, 2)
            gui.slider.value = 0.0
            gui.play.disabled = gui.slider.disabled = False
            self.show_at(0)
        gui.write.disabled = gui.run_button.disabled = not verdict.feasible
        gui.nearby.visible = not verdict.feasible
        gui.verdict.content = "\n\n".join(lines)
        gui.progress.visible = False

    def place_map(self) -> None:
        """The placement map around the board as markers; a click moves the board there."""
        gui = self.gui
        gui.place.disabled = True
        gui.progress.visible, gui.progress.value = True, 0.0

        def progress(stage: str, done: int, total: int) -> None:
            gui.progress.value = 100.0 * done / max(total, 1)
            gui.place_info.content = f"Placement map: {stage} {done} of {total}..."

        try:
            table = self.session.placement(progress)
        finally:
            gui.place.disabled = False
            gui.progress.visible = False
        rows = table.rows
        markers = show_markers(self._server.scene, list(rows))
        for marker, row in zip(markers, rows, strict=True):
            marker.on_click(lambda _event, board=row.candidate.board: self.move_board_to(board))
        feasible = sum(1 for row in rows if row.feasible)
        reached = sum(1 for row in rows if row.screened)
        gui.place_info.content = (
            f"{len(rows)} boards around this one: the pen reaches the drawing on {reached}, "
            f"{feasible} of the {sum(1 for row in rows if row.planned)} planned fully are "
            "FEASIBLE. Green: feasible; red: planned, not feasible; yellow: reached, not "
            "planned (larger: more margin); grey: out of reach. Click one to move the board."
        )

    def nearby(self) -> None:
        """What works nearby: planned, with a button that applies it."""
        self.gui.verdict.content += "\n\nLooking for a board nearby that works..."
        change = self.session.nearby()
        if change is None:
            self.gui.nearby_info.content = "Nothing near this board works: try the placement map."
            return
        self._nearby_board = change.board
        self.gui.nearby_info.content = f"What works nearby (planned): {change.description}"
        self.gui.nearby_apply.visible = True

    def apply_nearby(self) -> None:
        """Move the board where ``nearby`` found one that works."""
        self.move_board_to(self._nearby_board)

    def show_at(self, index: int) -> None:
        """The arm, the ink and the margins at a sample of the preview."""
        timeline = self.timeline
        if timeline is None:
            return
        self.arm.show(timeline.q_rad[index])
        tip, down = timeline.ink_until(index)
        show_ink(self._server.scene, tip, down, self.session.board)
        self.gui.where.content = timeline.describe(index)

    def play(self) -> None:
        """Play the preview from the slider's time to the end (Pause stops it)."""
        if self._playing.is_set():
            self._playing.clear()
            return
        if self.timeline is None:
            return
        self._playing.set()
        self._spawn(self._playback, "pandapen-studio-preview")

    def _playback(self) -> None:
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

    def slid(self) -> None:
        """The slider moved by the user: show that instant."""
        if self._setting_slider or self.timeline is None:
            return
        self.show_at(self.timeline.index_at(float(self.gui.slider.value)))

    def write(self) -> Path:
        """Write the drawing folder (the files ``draw`` writes), only for a feasible plan.

        Raises:
            InvalidParameterError: If there is no plan, or it is not feasible.
        """
        plan = self.session.plan
        if plan is None or not plan.feasible:
            raise InvalidParameterError(
                "plan", "none or not feasible", "a feasible plan (press Plan first)"
            )
        stem = re.sub(r"[^A-Za-z0-9_-]+", "-", plan.drawing.source if plan.drawing else "")
        folder = self.out_dir / (stem.strip("-")[:40] or "drawing")
        write_drawing_folder(plan, folder)
        self.folder = folder
        self.gui.run_info.content = f"wrote {folder}"
        return folder

    def prepare_run(self, *, dry_run: bool, resume: bool = False) -> None:
        """Connect, check, plan the approach, then ask before anything moves."""
        folder = self.folder or self.write()
        host = str(self.gui.robot_host.value).strip()
        if not host:
            raise InvalidParameterError("robot address", host, "the robot's address")
        prepared = self.run.prepare(
            folder, host, dry_run=dry_run, resume=resume,
            ignore_realtime_kernel=self.ignore_realtime_kernel,
        )  # fmt: skip
        self.gui.confirm(prepared.question, lambda: self._go(prepared), self.run.cancel)

    def prepare_locate(self) -> None:
        """Ask, then find the board by touch over the drawing's area (``RobotRun.locate``)."""
        host = str(self.gui.robot_host.value).strip()
        if not host:
            raise InvalidParameterError("robot address", host, "the robot's address")
        width, height = self.session.drawing.size_m
        area = (max(width, MIN_PROBED_M), max(height, MIN_PROBED_M))
        question = (
            f"Probe the board with the arm at {host}? It moves, checked, above 5 points over "
            f"{area[0] * 1e3:.0f} x {area[1] * 1e3:.0f} mm of the board and comes down its "
            "normal at 8 mm/s until it feels it, then goes back up; a push above 10 N stops it."
        )
        self.gui.confirm(
            question, lambda: self.in_background("locate", lambda: self._locate(host, area)),
            self.run.cancel,
        )  # fmt: skip

    def _locate(self, host: str, area: tuple[float, float]) -> None:
        from pandapen.io import OutputSet, board_file_text

        location = self.run.locate(
            host, self.model, self.session.board, area,
            ignore_realtime_kernel=self.ignore_realtime_kernel,
        )  # fmt: skip
        record = location.record
        self.move_board_to(record.board)
        self.session.set_timing(touch_band_m=record.uncertainty_m)
        self.out_dir.mkdir(parents=True, exist_ok=True)
        with OutputSet() as outputs:
            outputs.stage(self.out_dir / "board.json").write_text(board_file_text(record))
            outputs.commit()
        self.notify("Board found", f"{self.run.message}; wrote {self.out_dir / 'board.json'}")

    def _go(self, prepared: Prepared) -> None:
        def ask(text: str) -> bool:
            self._answer.clear()
            self.gui.pause_prompt(text, self._answered)
            self._answer.wait()
            return self._go_on and not self._closing.is_set()

        self.in_background("run", lambda: self.run.go(prepared, ask))

    def _answered(self, go_on: bool) -> None:
        self._go_on = go_on
        self._answer.set()

    def stop_everything(self) -> None:
        """Stop: the arm at once, a pause's wait, the preview."""
        self.run.stop()
        self._go_on = False
        self._answer.set()
        self._playing.clear()

    def _follow_run(self) -> None:
        """While a run moves, the live arm, the progress and the state on the page."""
        shown = None
        frame = 0
        while not self._closing.is_set():
            frame += 1
            status = self.run.status()
            key = (status.state, status.message, round(status.share, 2))
            if status.state in ("running", "paused") and status.q_rad is not None:
                self.arm.show(status.q_rad)
                ink = self.run.ink(RUN_INK_POINTS) if frame % INK_EVERY == 0 else None
                if ink is not None:
                    show_ink(self._server.scene, ink[0], ink[1], self.session.board)
            if key != shown:
                shown = key
                self.gui.run_progress.value = 100.0 * status.share
                self.gui.run_info.content = f"**{status.state}**: {status.message}"
                self.gui.resume.disabled = status.state != "stopped"
            time.sleep(RUN_FRAME_S)


def _loopback(host: str) -> bool:
    """Whether ``host`` is this machine's loopback (only its own users reach it)."""
    import ipaddress

    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:  # a host name: another interface
        return False
