"""The per-joint tables shipped in ``pandapen/robot/data``, read as read-only columns."""

from __future__ import annotations

import csv
from collections.abc import Iterable
from importlib import resources

import numpy as np

from pandapen._validation import FloatArray

__all__ = ["joint_table"]


def joint_table(filename: str, names: Iterable[str]) -> dict[str, FloatArray]:
    """The columns ``names`` of ``pandapen/robot/data/<filename>``, one row per joint.

    Returns:
        Each column as a read-only float array, by name.
    """
    text = resources.files("pandapen.robot").joinpath(f"data/{filename}").read_text()
    rows = list(csv.DictReader(text.splitlines()))
    columns = {}
    for name in names:
        values = np.array([float(row[name]) for row in rows])
        values.setflags(write=False)
        columns[name] = values
    return columns
