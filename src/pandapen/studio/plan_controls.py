"""The page's Plan tab: plan the drawing, map where it fits, find what works nearby.

``PlanControls`` plans through the studio's session and shows the verdict, what binds and
the joints' margins, and loads the preview (``playback``); the placement map puts a marker
on every board around this one (a click moves the board there); "What works nearby?"
plans the smallest change of the board that works and offers to apply it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from pandapen.drawing.board import Board
from pandapen.planning import PLAN_STAGES
from pandapen.studio.preview import Timeline
from pandapen.studio.scene import show_markers

if TYPE_CHECKING:
    from pandapen.studio.app import Studio

__all__ = ["PlanControls"]


class PlanControls:
    """What the Plan tab's buttons do, for the studio they belong to.

    Args:
        studio: The studio (its session, page and preview).
    """

    def __init__(self, studio: Studio) -> None:
        self.studio = studio
        self._nearby_board: Board | None = None

    def plan(self) -> None:
        """Plan the drawing on the board; the verdict and the preview on the page."""
        studio = self.studio
        gui = studio.gui
        gui.plan.disabled = True
        gui.progress.visible, gui.progress.value = True, 5.0

        def progress(stage: str) -> None:
            gui.progress.value = 10.0 + 80.0 * PLAN_STAGES.index(stage) / len(PLAN_STAGES)
            gui.verdict.content = f"Planning: {stage}..."

        try:
            verdict = studio.session.make_plan(progress)
        finally:
            gui.progress.value = 100.0
            gui.plan.disabled = False
        plan = studio.session.plan
        lines = [f"**{verdict.headline}**"]
        if verdict.duration_s is not None:
            lines.append(f"drawing time {verdict.duration_s:.1f} s")
        if verdict.binding:
            lines.append(f"what binds: {verdict.binding}")
        if plan is not None and studio.playback is not None:
            timeline = Timeline.from_plan(plan)
            lines.append(
                "joint margins over the motion [rad]: "
                + ", ".join(f"q{j + 1} {m:.2f}" for j, m in enumerate(timeline.worst_margins_rad()))
            )
            studio.playback.load(timeline)
        gui.write.disabled = gui.run_button.disabled = not verdict.feasible
        gui.nearby.visible = not verdict.feasible
        gui.verdict.content = "\n\n".join(lines)
        gui.progress.visible = False

    def place_map(self) -> None:
        """The placement map around the board as markers; a click moves the board there."""
        studio = self.studio
        gui = studio.gui
        gui.place.disabled = True
        gui.progress.visible, gui.progress.value = True, 0.0

        def progress(stage: str, done: int, total: int) -> None:
            gui.progress.value = 100.0 * done / max(total, 1)
            gui.place_info.content = f"Placement map: {stage} {done} of {total}..."

        try:
            table = studio.session.placement(progress)
        finally:
            gui.place.disabled = False
            gui.progress.visible = False
        rows = table.rows
        markers = show_markers(studio.scene, list(rows))
        for marker, row in zip(markers, rows, strict=True):
            marker.on_click(lambda _event, board=row.candidate.board: studio.move_board_to(board))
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
        studio = self.studio
        studio.gui.verdict.content += "\n\nLooking for a board nearby that works..."
        change = studio.session.nearby()
        if change is None:
            studio.gui.nearby_info.content = "Nothing near this board works: try the placement map."
            return
        self._nearby_board = change.board
        studio.gui.nearby_info.content = f"What works nearby (planned): {change.description}"
        studio.gui.nearby_apply.visible = True

    def apply_nearby(self) -> None:
        """Move the board where ``nearby`` found one that works (nothing before it has)."""
        if self._nearby_board is not None:
            self.studio.move_board_to(self._nearby_board)
