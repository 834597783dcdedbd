"""A command's result and how it is shown: JSON on stdout, or a summary, warnings on stderr."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any

import click
import numpy as np

__all__ = ["Job", "board_arguments", "emit", "fmt", "listed", "replaced_lines"]


@dataclass
class Job:
    """A command's result: JSON payload, summary lines and warnings for stderr."""

    payload: dict[str, Any]
    summary: list[str]
    warnings: list[str] = field(default_factory=list)


def emit(job: Job, as_json: bool) -> None:
    """Print warnings on stderr and the JSON object or the summary on stdout.

    Raises:
        click.ClickException: If the payload holds a number that is not finite (the run
            is refused rather than printing invalid JSON).
    """
    bad = _non_finite(job.payload)
    if bad is not None:
        raise click.ClickException(
            f"the result {bad} is not finite: the inputs are outside what can be computed"
        )
    for warning in job.warnings:
        click.echo(f"warning: {warning}", err=True)
    if as_json:
        click.echo(json.dumps(job.payload, indent=2))
    else:
        click.echo("\n".join(job.summary))


def _non_finite(value: Any, where: str = "") -> str | None:
    """The key path of the first non-finite number in ``value``, or None."""
    if isinstance(value, float):
        return None if math.isfinite(value) else (where or "value")
    if isinstance(value, dict):
        for key, item in value.items():
            found = _non_finite(item, f"{where}.{key}" if where else str(key))
            if found is not None:
                return found
    if isinstance(value, (list, tuple)):
        try:  # a table of numbers: checked at once
            if np.isfinite(np.asarray(value, dtype=np.float64)).all():
                return None
        except (TypeError, ValueError):  # not one: item by item
            pass
        for item in value:
            found = _non_finite(item, where)
            if found is not None:
                return found
    return None


def listed(values: Any) -> list[float]:
    """An array as a flat list of floats, for JSON."""
    return [float(v) for v in np.asarray(values).ravel()]


def fmt(values: Any, digits: int = 4) -> str:
    """An array as ``[a, b, c]`` with fixed decimals, for summaries."""
    rounded = (round(float(v), digits) + 0.0 for v in np.asarray(values).ravel())  # no "-0.0"
    return "[" + ", ".join(f"{v:.{digits}f}" for v in rounded) + "]"


def replaced_lines(replaced: list[Any]) -> list[str]:
    """The line that says which of an earlier run's files a run removed (none: no line)."""
    if not replaced:
        return []
    names = ", ".join(str(getattr(path, "name", path)) for path in replaced)
    return [f"  removed an earlier run's {names} (a folder holds one run's files)"]


def board_arguments(board: Any) -> str:
    """The ``draw`` options that put a drawing on this board."""

    def show(vector: np.ndarray) -> str:
        return ",".join(f"{0.0 if abs(v) < 5e-5 else v:.4g}" for v in vector)

    return (
        f"--board-origin {show(board.origin_in_world)} --board-normal "
        f"{show(board.normal_in_world)} --board-up {show(board.up_in_world)}"
    )


def check_outputs(options: dict[str, Any], kind: str) -> Any:
    """Before any work: the viewer an animation needs, and folders that take every file.

    The run's folder (``--out``) must take its files without orphaning a robot's record
    there, and ``--snapshot``/``--animate`` must not take the name of one of them.

    Returns:
        The output folder (a ``Path``).

    Raises:
        MissingDependencyError: If an animation is asked without its viewer.
        OutputError: If a folder cannot take the files (see ``check_output_folder``).
    """
    from pandapen.io import check_output_folder, prepare_output_dir
    from pandapen.viz.animation import require_viewer

    if options.get("animate") is not None:
        require_viewer()
    extras = tuple(options[name] for name in ("animate", "snapshot") if options.get(name))
    for extra in extras:
        prepare_output_dir(extra.parent)
    return check_output_folder(options["out"], kind, extras)


def counted(count: int, noun: str) -> str:
    """``1 stroke``, ``2 strokes``: a count with its noun in the right number."""
    return f"{count} {noun}" if count == 1 else f"{count} {noun}s"
