"""``Studio``: the page, its controls, and what each one does (a thin adapter).

Every control calls the session (``session.StudioSession``), the robot's run
(``robot_run.RobotRun``) or the scene (``scene``): the Plan tab's through
``plan_controls``, the preview's through ``playback``, the Robot tab's through
``run_controls``; long work (a plan, a placement map, a run) goes on in a thread of its
own while the page shows its progress. The controls are the server's, shared by every
open page: a page that opens mid-run sees the run, and "Stop" works from any of them.
Stop is the panel's first control, always shown.
"""

from __future__ import annotations

import contextlib
import io
import socket
import threading
from pathlib import Path
from typing import Any

import numpy as np

from pandapen.errors import InvalidParameterError, MissingDependencyError, PandapenError
from pandapen.planning.approach import READY_POSE_RAD
from pandapen.robot import load_model
from pandapen.studio.plan_controls import PlanControls
from pandapen.studio.playback import Playback
from pandapen.studio.preview import Timeline
from pandapen.studio.robot_run import RobotRun
from pandapen.studio.run_controls import RunControls
from pandapen.studio.scene import (
    ArmView,
    board_from_pose,
    board_pose,
    show_board,
    show_strokes,
)
from pandapen.studio.session import StudioSession

__all__ = ["LOOPBACK", "Studio"]

LOOPBACK = "127.0.0.1"
"""Where the page listens by default, without a token."""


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
        self.folder: Path | None = None
        self.closing = threading.Event()
        self.plan_controls = PlanControls(self)
        self.run_controls = RunControls(self)
        self.playback: Playback | None = None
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
        self._spawn(self.run_controls.follow, "pandapen-studio-run-view", self.closing)
        return self.url

    def stop(self) -> None:
        """Stop the arm if it moves, let the robot go, stop serving, remove the uploads."""
        self.run.close()
        self.closing.set()
        self.run_controls.release()
        if self.playback is not None:
            self.playback.stop()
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

    @property
    def scene(self) -> Any:
        """The page's 3-D scene (viser's)."""
        return self._server.scene

    @property
    def timeline(self) -> Timeline | None:
        """The preview of the plan shown (None before a plan, or once it no longer fits)."""
        return None if self.playback is None else self.playback.timeline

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
        self.playback = Playback(
            self.gui, self.arm, scene, lambda: self.session.board,
            lambda target, name: self._spawn(target, name),
        )  # fmt: skip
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
        if self.playback is not None:
            self.playback.forget()
        self.folder = None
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

    def stop_everything(self) -> None:
        """Stop: the arm at once, a pause's wait, the preview."""
        self.run.stop()
        self.run_controls.release()
        if self.playback is not None:
            self.playback.stop()


def _loopback(host: str) -> bool:
    """Whether ``host`` is this machine's loopback (only its own users reach it)."""
    import ipaddress

    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:  # a host name: another interface
        return False
