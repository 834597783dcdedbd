"""What ``pandapen execute`` shows and asks on a terminal while the arm draws.

The progress (the stroke, the share drawn, the time left by the plan's clock) and, at
each of the drawing's pauses, the question that goes on or stops there.
"""

from __future__ import annotations

import sys
from typing import Any

import click

__all__ = ["asker", "shown_progress"]


def asker(options: dict[str, Any], plan: Any, journal: Any) -> Any:
    """What a pause asks the user on the terminal: go on (Enter) or stop here (q)."""
    from pandapen_cli.progress import shown

    lift_mm = 1e3 * _lift_m(plan)

    def ask(pause: Any) -> bool:
        text = pause.planned.pause.describe()
        journal.hold(f"before stroke {pause.planned.pause.before_stroke}: {text}")
        if shown(options["as_json"]):
            click.echo("", err=True)  # below the progress bar
        try:
            answer = click.prompt(
                f"  paused, the pen {lift_mm:.0f} mm above the board. {text[0].upper()}"
                f"{text[1:]}. Enter goes on, q stops here (execute --resume goes on later)",
                default="", show_default=False, err=True,
            )  # fmt: skip
        except click.Abort:  # end of input, Ctrl-C
            answer = "q"
        if not sys.stdin.isatty():
            click.echo("", err=True)  # the answer was not echoed: the report's own line
        journal.hold(None)
        return str(answer).strip().lower() not in ("q", "quit", "stop")

    return ask


def _lift_m(plan: Any) -> float:
    """How far above the board the pen rests at the first pause [m]."""
    if not plan.pauses or plan.board is None or plan.tip_in_world is None:
        return 0.0
    tip = plan.tip_in_world[plan.pauses[0].sample]
    return float(plan.board.to_board(tip[None, :])[1][0])


def shown_progress(options: dict[str, Any], plan: Any, journal: Any) -> Any:
    """The run's progress on a terminal: stroke k of N, the share drawn, the time left."""
    from pandapen_cli.progress import shown, watched

    strokes = 0 if plan.stroke is None else int(plan.stroke.max()) + 1

    retreat_s = 0.0 if plan.retreat_q_rad is None else len(plan.retreat_q_rad) / 1000.0

    def stroke() -> str:
        # The time left by the plan's own clock (the bar's pace says nothing during the
        # approach, which draws no sample): the drawing's samples left at 1 kHz.
        k = journal.drawn
        left_s = (len(plan.q_rad) - max(k, 0)) / 1000.0 + retreat_s
        now = int(plan.stroke[k]) if plan.stroke is not None and k >= 0 else -1
        where = f"stroke {now + 1} of {strokes}" if now >= 0 else "pen up"
        return f"{where}, {left_s:.0f} s left"

    return watched(
        len(plan.q_rad), "  drawing", shown(options["as_json"]),
        lambda: max(journal.drawn + 1, 0), stroke, eta=False,
    )  # fmt: skip
