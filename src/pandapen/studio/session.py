"""What the studio holds for one person: the drawing, the board, the timing and the plan.

``StudioSession`` is the studio without a page: every button of the page is one of its
methods, so that the page stays a thin adapter and the tests drive the same calls. It
owns a folder for the uploads (removed by ``close``). A change of the drawing, the board
or the timing drops the plan: what the page shows as planned is always the plan of what
it shows.
"""

from __future__ import annotations

import dataclasses
import tempfile
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pandapen.drawing import Board, Drawing, svg_drawing, text_drawing, with_pauses
from pandapen.errors import InvalidParameterError, PandapenError
from pandapen.path import StrokeTiming, estimate_duration
from pandapen.planning import BoardChange, PlacementRegion, PlacementTable, Plan, nearest_board
from pandapen.planning import place as place_boards
from pandapen.planning import plan as plan_task
from pandapen.studio.uploads import checked_svg, save_upload

__all__ = ["DEFAULT_TIMING", "DrawingSource", "StudioSession", "Verdict"]

DEFAULT_TIMING = StrokeTiming(rate_hz=1000.0, law="optimal", touch_band_m=0.005)
"""The studio plans for the robot: 1 kHz, the time-optimal law, a 5 mm soft landing."""
PLACE_SPAN_M = 0.1
"""The placement map looks this far around the board along each axis [m]."""
PLACE_STEP_M = 0.05
"""Its grid step [m]: 5 x 5 x 5 boards, turned as the board is."""
PLACE_FULL = 3
"""How many of the map's best boards are planned fully."""
NEARBY_PLANS = 3
"""A refusal plans at most this many changes of the board when asked what works nearby."""


@dataclass(frozen=True)
class DrawingSource:
    """What the drawing is made from: a line of text or an uploaded SVG.

    Attributes:
        text: The text (None for an SVG).
        font: The Hershey font of the text.
        svg_path: The uploaded file, in the studio's own folder (None for text).
        svg_name: The file's name as the browser gave it.
        height_m: The drawing's height on the board [m].
        rotate_deg: Its rotation on the board, counter-clockwise [deg].
        pen_change: An SVG's layers drawn one after the other, with a pause for a pen
            change before each but the first.
    """

    text: str | None = "pandapen"
    font: str = "futural"
    svg_path: Path | None = None
    svg_name: str = ""
    height_m: float = 0.04
    rotate_deg: float = 0.0
    pen_change: bool = False

    def drawing(self) -> Drawing:
        """The drawing this source gives, placed at its height and rotation."""
        if self.svg_path is not None:
            drawing = svg_drawing(
                self.svg_path, height_m=self.height_m, rotate_deg=self.rotate_deg,
                by_layer=self.pen_change,
            )  # fmt: skip
            return with_pauses(drawing, between_layers=self.pen_change)
        if not self.text or not self.text.strip():
            raise InvalidParameterError("text", self.text, "some text to draw")
        return text_drawing(
            self.text, font=self.font, height_m=self.height_m, rotate_deg=self.rotate_deg
        )


@dataclass(frozen=True)
class Verdict:
    """A plan's outcome in words, as the page shows it.

    Attributes:
        feasible: Whether the drawing and its moves hold every limit.
        headline: ``FEASIBLE on a real panda`` or ``NOT feasible: ...``.
        duration_s: The planned time, approach and retreat excluded [s] (None: no plan).
        binding: What binds while moving, in words ("" when nothing is said).
        first_failure: The first check that failed (None when feasible).
    """

    feasible: bool
    headline: str
    duration_s: float | None
    binding: str
    first_failure: str | None


class StudioSession:
    """One person's drawing, board, timing and plan, with the uploads' folder.

    Args:
        robot: ``"panda"`` or ``"fr3"``.
        board: The board to start from (the seed's vertical board by default).
    """

    def __init__(self, robot: str = "panda", board: Board | None = None) -> None:
        if robot not in ("panda", "fr3"):
            raise InvalidParameterError("robot", robot, "panda or fr3")
        self.robot = robot
        self.board = board if board is not None else Board()
        self.source = DrawingSource()
        self.timing = DEFAULT_TIMING
        self.plan: Plan | None = None
        self._drawing: Drawing | None = None
        self._uploads = tempfile.TemporaryDirectory(prefix="pandapen-studio-")
        self._count = 0
        self.lock = threading.Lock()
        """Held while the session plans (one plan at a time)."""
        self._editing = threading.Lock()  # the page's handlers may run at once

    def close(self) -> None:
        """Remove the uploads' folder."""
        self._uploads.cleanup()

    @property
    def drawing(self) -> Drawing:
        """The drawing of the current source (read once per source)."""
        if self._drawing is None:
            self._drawing = self.source.drawing()
        return self._drawing

    def set_text(self, text: str, font: str | None = None) -> Drawing:
        """Draw a line of text (in ``font``, the current one by default)."""
        return self._edit(
            lambda s: dataclasses.replace(
                s, text=text, font=font or s.font, svg_path=None, svg_name=""
            )
        )

    def upload_svg(self, name: str, content: bytes) -> Drawing:
        """Draw an uploaded SVG, once it is checked (``uploads.checked_svg``).

        Raises:
            InvalidParameterError: If the file is refused, or holds nothing to draw.
        """
        checked = checked_svg(name, content)
        self._count += 1
        path = save_upload(Path(self._uploads.name), self._count, checked)
        return self._edit(lambda s: dataclasses.replace(s, text=None, svg_path=path, svg_name=name))

    def set_size(self, height_m: float, rotate_deg: float) -> Drawing:
        """Resize or turn the drawing on the board."""
        if not 0.005 <= height_m <= 0.5:
            raise InvalidParameterError("height", height_m, "0.005 to 0.5 m")
        return self._edit(
            lambda s: dataclasses.replace(s, height_m=height_m, rotate_deg=rotate_deg)
        )

    def set_pen_change(self, pen_change: bool) -> Drawing:
        """Draw an SVG's layers one by one, pausing for a pen change between them."""
        return self._edit(lambda s: dataclasses.replace(s, pen_change=pen_change))

    def _edit(self, change: Callable[[DrawingSource], DrawingSource]) -> Drawing:
        """The current source changed and drawn, one edit at a time.

        Two of the page's handlers may run at once (a height typed, then a text drawn):
        each changes what the other left, never a copy from before it.
        """
        with self._editing:
            source = change(self.source)
            drawing = source.drawing()  # raises before anything changes
            self.source, self._drawing, self.plan = source, drawing, None
            return drawing

    def move_board(self, origin_in_world: Any, rotation_in_world: Any) -> Board:
        """Put the board at an origin with its axes (right, up, normal) as columns."""
        rotation = np.asarray(rotation_in_world, dtype=np.float64)
        self.board = Board(origin_in_world, rotation[:, 2], rotation[:, 1], self.board.size_m)
        self.plan = None
        return self.board

    def use_board(self, board: Board) -> Board:
        """Use this board (one ``place`` or ``what works nearby`` found)."""
        self.board = board
        self.plan = None
        return board

    def set_timing(self, **changes: Any) -> StrokeTiming:
        """Change the timing's fields (``law``, ``pen_speed_m_s``, ``speed_factor``...)."""
        self.timing = dataclasses.replace(self.timing, **changes)
        self.plan = None
        return self.timing

    def estimate_s(self) -> float:
        """The drawing's time at constant pen speed, before any plan [s]."""
        return estimate_duration(self.board, self.drawing, self.timing).duration_s

    def options(self) -> dict[str, Any]:
        """``plan_drawing``'s options for this session (``place`` takes them too)."""
        return {"robot": self.robot}

    def make_plan(self, progress: Callable[[str], None] | None = None) -> Verdict:
        """Plan the drawing on the board, its start searched; the verdict in words.

        A drawing no start can follow is a verdict too (``NOT feasible``), not an error.
        """
        with self.lock:
            drawing, board, timing = self.drawing, self.board, self.timing
            try:
                plan = plan_task(
                    drawing, board, timing, start="auto", free_joint3=True,
                    progress=progress, **self.options(),
                )  # fmt: skip
            except PandapenError as error:
                self.plan = None
                return Verdict(False, f"NOT feasible: {error}", None, "", str(error))
            plan.feasibility  # noqa: B018 (the checks run here, not when the page asks)
            self.plan = plan
            return verdict_of(plan)

    def placement(
        self, progress: Callable[[str, int, int], None] | None = None, jobs: int | None = None
    ) -> PlacementTable:
        """The map of ``place`` around the board: boards on a grid, tilted as it is.

        Each is screened (does the pen reach the drawing), the best are planned fully.
        """
        origin = self.board.origin_in_world
        normal_z = float(np.clip(self.board.normal_in_world[2], -1.0, 1.0))
        tilt = float(np.degrees(np.arcsin(normal_z)))
        span = [(float(v) - PLACE_SPAN_M, float(v) + PLACE_SPAN_M) for v in origin]
        region = PlacementRegion(
            "free", span[0], span[1], span[2], PLACE_STEP_M, (tilt, tilt), 15.0,
            self.board.size_m,
        )  # fmt: skip
        return place_boards(
            self.drawing, region, self.timing, full=PLACE_FULL, jobs=jobs, progress=progress,
            start="auto", **self.options(),
        )  # fmt: skip

    def nearby(self) -> BoardChange | None:
        """The smallest change of the board that works (planned), or None."""
        return nearest_board(
            self.drawing, self.board, self.timing, max_plans=NEARBY_PLANS, start="auto",
            **self.options(),
        )  # fmt: skip


def verdict_of(plan: Plan) -> Verdict:
    """A plan's verdict in the page's words."""
    robot = plan.feasibility.robot
    binding = ""
    if plan.binding is not None and plan.binding.moving_s > 0.0:
        binding = plan.binding.describe()
    if plan.feasible:
        headline = f"FEASIBLE on a real {robot}"
        return Verdict(True, headline, plan.path.duration_s, binding, None)
    failure = plan.first_failure or "a check failed"
    return Verdict(False, f"NOT feasible: {failure}", plan.path.duration_s, binding, failure)
