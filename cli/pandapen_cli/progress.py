"""Progress on stderr while a command works, with click's progress bar, on a terminal only.

Nothing is shown when stderr is not a terminal (a pipe, a file, a CI log) or the command
prints ``--json``: the output a program reads never holds it.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import click

__all__ = ["Progress", "shown", "stage_progress", "watched"]


def shown(as_json: bool) -> bool:
    """Whether to show progress: stderr is a terminal and the output is not JSON."""
    return sys.stderr.isatty() and not as_json


class Progress:
    """A bar of ``total`` steps (click's), or nothing when it is not shown."""

    def __init__(
        self,
        total: int,
        label: str,
        show: bool,
        info: Callable[[], str] | None = None,
        *,
        eta: bool = True,
    ):
        self._bar: Any = None
        self._done = 0
        if show:
            self._bar = click.progressbar(
                length=max(total, 1), label=label, file=sys.stderr, show_eta=eta,
                item_show_func=(lambda _: info()) if info is not None else None,
            )  # fmt: skip
            self._bar.__enter__()

    def to(self, done: int) -> None:
        """Move the bar to ``done`` steps."""
        if self._bar is not None and done > self._done:
            self._bar.update(done - self._done)
            self._done = done

    def close(self) -> None:
        """End the bar (its line stays on the terminal)."""
        if self._bar is not None:
            self._bar.__exit__(None, None, None)
            self._bar = None


def stage_progress(show: bool) -> Callable[[str, int, int], None] | None:
    """A ``(stage, done, total)`` callback that shows a bar per stage, or None."""
    if not show:
        return None
    bars: dict[str, Progress] = {}

    def report(stage: str, done: int, total: int) -> None:
        if stage not in bars:
            for bar in bars.values():
                bar.close()
            bars[stage] = Progress(total, f"  {stage}", True)
        bars[stage].to(done)
        if done >= total:
            bars[stage].close()

    return report


@contextmanager
def watched(
    total: int,
    label: str,
    show: bool,
    done: Callable[[], int],
    info: Callable[[], str],
    *,
    eta: bool = True,
) -> Iterator[None]:
    """A bar a thread moves to ``done()`` every 0.2 s while the block runs.

    ``eta=False`` leaves out click's estimate from the bar's pace (where ``info`` says the
    time left from what is known, a plan's clock).
    """
    if not show:
        yield
        return
    bar = Progress(total, label, True, info, eta=eta)
    stop = threading.Event()

    def follow() -> None:
        while not stop.wait(0.2):
            bar.to(done())

    thread = threading.Thread(target=follow, name="pandapen-progress", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()
        bar.to(done())
        bar.close()
