"""A command's result and how it is shown: JSON on stdout, or a summary, warnings on stderr."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import click
import numpy as np

__all__ = ["Job", "emit", "fmt", "listed"]


@dataclass
class Job:
    """A command's result: JSON payload, summary lines and warnings for stderr."""

    payload: dict[str, Any]
    summary: list[str]
    warnings: list[str] = field(default_factory=list)


def emit(job: Job, as_json: bool) -> None:
    """Print warnings on stderr and the JSON object or the summary on stdout."""
    for warning in job.warnings:
        click.echo(f"warning: {warning}", err=True)
    if as_json:
        click.echo(json.dumps(job.payload, indent=2))
    else:
        click.echo("\n".join(job.summary))


def listed(values: Any) -> list[float]:
    """An array as a flat list of floats, for JSON."""
    return [float(v) for v in np.asarray(values).ravel()]


def fmt(values: Any, digits: int = 4) -> str:
    """An array as ``[a, b, c]`` with fixed decimals, for summaries."""
    rounded = (round(float(v), digits) + 0.0 for v in np.asarray(values).ravel())  # no "-0.0"
    return "[" + ", ".join(f"{v:.{digits}f}" for v in rounded) + "]"
