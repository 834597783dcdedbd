"""A drawing planned for a robot, read back from its folder.

``pandapen draw --rate 1000`` writes drawing.parquet or drawing.csv (the joints at 1 kHz,
``sample_table``), approach.csv and retreat.csv (the moves to and from it) and
drawing.json (what it was planned for). ``read_planned`` gives what a run needs of them
as a ``PlannedTrajectory``, which ``robot_checks`` checks for the connected arm before
it moves.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.drawing.layers import Layer, Pause
from pandapen.errors import InvalidParameterError

__all__ = [
    "ROBOT_RATE_HZ",
    "PlannedPause",
    "PlannedTrajectory",
    "board_from_metadata",
    "read_drawing_folder",
    "read_planned",
    "touch_speed_of",
]

PLANNED_COLUMNS = (
    "t", *[f"q{j}" for j in range(1, 8)], "x", "y", "z", "stroke", "contact",
    *[f"tau_contact{j}" for j in range(1, 8)],
)  # fmt: skip
"""The samples' columns a ``PlannedTrajectory`` holds (of the 38 ``pandapen draw`` writes)."""

ROBOT_RATE_HZ = 1000.0
"""The Franka control loop's rate: a trajectory for the robot is sampled at it [Hz]."""


@dataclass(frozen=True)
class PlannedPause:
    """A pause of a planned drawing.

    Attributes:
        sample: The drawing's sample where the pen rests for it, up above the board.
        pause: What it is for, and with which layer the drawing goes on.
    """

    sample: int
    pause: Pause


@dataclass(frozen=True)
class PlannedTrajectory:
    """A drawing's joint trajectory as planned, read from its folder.

    Attributes:
        t_s: Sample times [s].
        q_rad: Joint positions, (N + 1, 7) [rad].
        robot: The arm it was planned for (``"panda"`` or ``"fr3"``).
        speed_factor: The speed factor it was planned with (None for a constant law).
        pen_force_N: The pen's planned push [N].
        contact_torque_Nm: The planned contact torque -J^T F, (N + 1, 7) [Nm]: what the
            motors add to press the pen (None when the folder does not give it).
        contact: The share of the pen's force on the board at each sample, (N + 1,)
            (None when the folder does not give it).
        board_normal_in_world: The board's normal, towards the robot (None if unknown).
        pen_length_m: The pen's length beyond the flange [m].
        feasible: The planner's verdict on every limit and collision (False for a drawing
            written with ``--allow-infeasible``; None when the folder does not say).
        first_failure: What failed first, in words, when not feasible.
        approach_q_rad: The planned approach, from the rest pose to the drawing's first
            sample, (K, 7) [rad] (None when the folder has none).
        approach_line_start: The approach's first sample on the board's normal: from
            there on it is the straight descent, before it the joint motion.
        retreat_q_rad: The planned retreat, from the drawing's last sample back to the
            rest pose, (K, 7) [rad] (None when the folder has none).
        board: The board (None when the folder does not give it).
        pen_mass_kg: The pen's mass [kg].
        floor_z_m: Height of the floor [m].
        stroke: Each sample's stroke (-1 off the board), (N + 1,), when the folder has it.
        tip_in_world: The pen tip planned at each sample, (N + 1, 3) [m].
        pauses: Where the pen rests, up, until the user goes on (a pen change, a refill).
        touch_speed_m_s: The soft landing's touch speed [m/s], where the plan has one (the
            pen-force law searches for the board at it); None without.
    """

    t_s: FloatArray
    q_rad: FloatArray
    robot: str
    speed_factor: float | None
    pen_force_N: float
    contact_torque_Nm: FloatArray | None = None
    contact: FloatArray | None = None
    board_normal_in_world: FloatArray | None = None
    pen_length_m: float = 0.1
    feasible: bool | None = None
    first_failure: str | None = None
    approach_q_rad: FloatArray | None = None
    approach_line_start: int = 0
    retreat_q_rad: FloatArray | None = None
    board: Board | None = None
    pen_mass_kg: float = 0.0
    floor_z_m: float = 0.0
    stroke: FloatArray | None = None
    tip_in_world: FloatArray | None = None
    pauses: tuple[PlannedPause, ...] = ()
    touch_speed_m_s: float | None = None

    @property
    def rate_hz(self) -> float:
        """Sample rate [Hz]."""
        return float((len(self.t_s) - 1) / (self.t_s[-1] - self.t_s[0]))


def read_drawing_folder(
    folder: Path | str, columns: Sequence[str] | None = None
) -> tuple[dict[str, Any], list[str], FloatArray]:
    """The metadata (drawing.json), column names and samples of a drawing.

    The samples are in the file drawing.json names (``sample_table``): drawing.parquet,
    or drawing.csv. ``columns`` keeps those of them the table has (all by default): from
    Parquet only these are read.

    Raises:
        InvalidParameterError: If they are missing, unreadable, or not a finite table of
            two or more samples with the columns of ``pandapen draw``.
    """
    from pandapen.io.sample_table import read_samples, sample_table_name

    where = Path(folder)
    meta_path = where / "drawing.json"
    missing = InvalidParameterError(
        "OUT_DIR", str(where), f"a folder written by 'pandapen draw' ({meta_path.name} missing)"
    )
    if not meta_path.is_file():
        raise missing
    try:
        metadata = json.loads(meta_path.read_text())
    except (OSError, ValueError) as exc:
        raise InvalidParameterError(
            "OUT_DIR", str(where), f"a readable drawing.json ({exc})"
        ) from None
    if not isinstance(metadata, dict):
        raise InvalidParameterError("drawing.json", type(metadata).__name__, "a JSON object")
    name = sample_table_name(metadata)
    table_path = where / name
    if not table_path.is_file():
        raise InvalidParameterError(
            "OUT_DIR", str(where), f"a folder written by 'pandapen draw' ({name} missing)"
        )
    try:
        header, table = read_samples(table_path, columns)
    except (OSError, ValueError) as exc:
        raise InvalidParameterError("OUT_DIR", str(where), f"a readable {name} ({exc})") from None
    needed_columns = ["t", *[f"q{j}" for j in range(1, 8)], "x", "y", "z", "contact"]
    if (
        table.shape[1] != len(header)
        or any(name not in header for name in needed_columns)
        or len(table) < 2
        or not np.isfinite(table).all()
    ):
        raise InvalidParameterError(
            name, table.shape, "two or more finite rows with the columns of pandapen draw"
        )
    return metadata, header, np.asarray(table, dtype=np.float64)


def read_planned(folder: Path | str) -> PlannedTrajectory:
    """The planned joint trajectory of a folder written by ``pandapen draw``.

    Raises:
        InvalidParameterError: If its files are missing, unreadable or malformed.
    """
    metadata, header, table = read_drawing_folder(folder, PLANNED_COLUMNS)
    moves = {name: _read_move(Path(folder), name) for name in ("approach", "retreat")}
    approach = metadata.get("approach")
    approach = approach if isinstance(approach, dict) else {}
    factor = metadata.get("speed_factor")
    contact = [f"tau_contact{j}" for j in range(1, 8)]
    board = metadata.get("board")
    normal = board.get("normal") if isinstance(board, dict) else None
    verdict = metadata.get("feasibility")
    verdict = verdict if isinstance(verdict, dict) else {}
    return PlannedTrajectory(
        t_s=table[:, header.index("t")],
        q_rad=table[:, [header.index(f"q{j}") for j in range(1, 8)]],
        robot=str(metadata.get("robot", "panda")),
        speed_factor=None if factor is None else float(factor),
        pen_force_N=float(metadata.get("pen_force_N", 0.0)),
        touch_speed_m_s=touch_speed_of(metadata),
        contact_torque_Nm=table[:, [header.index(name) for name in contact]]
        if all(name in header for name in contact)
        else None,
        contact=table[:, header.index("contact")] if "contact" in header else None,
        board_normal_in_world=None if normal is None else np.asarray(normal, dtype=np.float64),
        pen_length_m=float(metadata.get("pen_length_m", 0.1)),
        feasible=_verdict(metadata, verdict),
        first_failure=None
        if metadata.get("first_failure", verdict.get("first_failure")) is None
        else str(metadata.get("first_failure", verdict.get("first_failure"))),
        approach_q_rad=moves["approach"],
        approach_line_start=int(approach.get("line_start", 0)),
        retreat_q_rad=moves["retreat"],
        board=board_from_metadata(board),
        pen_mass_kg=float(metadata.get("pen_mass_kg", 0.0)),
        floor_z_m=float(metadata.get("floor_z_m", 0.0)),
        stroke=table[:, header.index("stroke")] if "stroke" in header else None,
        tip_in_world=table[:, [header.index(c) for c in ("x", "y", "z")]],
        pauses=_pauses(metadata.get("pauses"), len(table)),
    )


def _pause(item: Any) -> PlannedPause:
    """One of drawing.json's pauses."""
    layer = item["layer"]
    name = None if layer["name"] is None else str(layer["name"])
    colours = tuple(str(c) for c in layer["colours"])
    pause = Pause(
        int(item["before_stroke"]),
        str(item["reason"]),
        Layer(int(layer["number"]), name, colours),
        float(item["ink_before_m"]),
    )
    return PlannedPause(int(item["sample"]), pause)


def _pauses(data: Any, samples: int) -> tuple[PlannedPause, ...]:
    """drawing.json's pauses (none when it has none).

    Raises:
        InvalidParameterError: If they are not the pauses ``pandapen draw`` writes.
    """
    if not data:
        return ()
    try:
        found = [_pause(item) for item in data]
    except (KeyError, TypeError, ValueError) as exc:
        raise InvalidParameterError("drawing.json pauses", repr(exc), "pandapen draw's") from None
    if any(not 0 < p.sample < samples - 1 for p in found):
        raise InvalidParameterError("drawing.json pauses", "a sample", f"1 to {samples - 2}")
    return tuple(found)


def _verdict(metadata: dict[str, Any], drawing: dict[str, Any]) -> bool | None:
    """The planner's verdict on the drawing and its moves (None if the folder is silent)."""
    if "feasible" in metadata:
        return bool(metadata["feasible"])
    return None if "feasible" not in drawing else bool(drawing["feasible"])


def board_from_metadata(data: Any) -> Board | None:
    """The board of drawing.json's ``board`` entry (None when it does not make one)."""
    if not isinstance(data, dict):
        return None
    try:
        return Board(data["origin"], data["normal"], data["up"], data["size"])
    except (KeyError, TypeError, InvalidParameterError):
        return None


def _read_move(folder: Path, name: str) -> FloatArray | None:
    """A move's joints from ``<name>.csv`` (None when the folder has none).

    Raises:
        InvalidParameterError: If the file is there but not a finite table of joints.
    """
    where = folder / f"{name}.csv"
    if not where.is_file():
        return None
    try:
        header = where.read_text().split("\n", 1)[0].strip().split(",")
        table = np.loadtxt(where, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError) as exc:
        raise InvalidParameterError(
            f"{name}.csv", str(where), f"a readable table ({exc})"
        ) from None
    columns = [f"q{j}" for j in range(1, 8)]
    if any(c not in header for c in columns) or len(table) < 1 or not np.isfinite(table).all():
        raise InvalidParameterError(f"{name}.csv", table.shape, "finite rows of q1..q7")
    return np.asarray(table[:, [header.index(c) for c in columns]], dtype=np.float64)


def touch_speed_of(metadata: dict[str, Any]) -> float | None:
    """A drawing.json's soft-landing touch speed [m/s], or None where it plans none."""
    band, speed = metadata.get("touch_band_m"), metadata.get("touch_speed_m_s")
    return float(speed) if band and speed else None
