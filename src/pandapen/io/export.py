"""Writing results to disk: CSV tables, written atomically (temporary name, then rename)."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator, Sequence
from pathlib import Path

import numpy as np

from pandapen._validation import FloatArray
from pandapen.checks.motion import rest_rates
from pandapen.checks.statics import TorqueProfile
from pandapen.errors import InvalidParameterError, OutputError
from pandapen.io.outputs import check_replaceable
from pandapen.tracking.trace import Trace

__all__ = [
    "atomic_path",
    "checked_table",
    "drawing_table",
    "torque_table",
    "trace_table",
    "write_csv",
]


@contextlib.contextmanager
def atomic_path(path: Path | str) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` if the block succeeds.

    A reader never sees a half-written file: on any error the temporary file is removed
    and ``path`` is left as it was.

    Raises:
        OutputError: If the temporary file cannot be created or renamed.
    """
    target = check_replaceable(path)
    try:
        handle, name = tempfile.mkstemp(
            prefix=f".{target.stem}.", suffix=target.suffix, dir=target.parent
        )
    except OSError as exc:
        raise OutputError(target, exc.strerror or str(exc)) from None
    os.close(handle)
    temporary = Path(name)
    try:
        yield temporary
        os.chmod(temporary, 0o644)
        os.replace(temporary, target)
    except OSError as exc:
        raise OutputError(target, exc.strerror or str(exc)) from None
    finally:
        temporary.unlink(missing_ok=True)


def checked_table(path: Path, header: Sequence[str], table: FloatArray) -> FloatArray:
    """A table to write to ``path``, as float64, with a value for each column, all finite.

    Raises:
        InvalidParameterError: If its shape does not match the header.
        OutputError: If a value is not finite (nothing is written then).
    """
    values = np.asarray(table, dtype=np.float64)
    if values.ndim != 2 or values.shape[1] != len(header):
        raise InvalidParameterError(
            "table", values.shape, f"(rows, {len(header)}) values for {len(header)} columns"
        )
    if not np.isfinite(values).all():
        raise OutputError(path, "the table holds values that are not finite: not written")
    return values


def write_csv(path: Path | str, header: Sequence[str], table: FloatArray) -> Path:
    """Write a table with a header row to ``path``, atomically.

    Args:
        path: Destination file.
        header: Column names.
        table: Values, shape (rows, len(header)).

    Returns:
        The path written.
    """
    target = Path(path)
    checked_table(target, header, table)
    with atomic_path(target) as temporary:
        np.savetxt(
            temporary, table, delimiter=",", header=",".join(header), comments="", fmt="%.12g"
        )
    return target


def _numbered(prefix: str, names: Sequence[str]) -> list[str]:
    """``tau1 ... tau7`` style column names from joint names ``q1 ... q7``."""
    return [prefix + name[1:] for name in names]


def trace_table(trace: Trace) -> tuple[list[str], FloatArray]:
    """The trace as a table: time, joint angles and rates, pen tip and errors.

    Columns: ``t`` [s]; ``q1..q7`` [rad]; ``qd1..qd7`` [rad/s]; ``x,y,z`` and
    ``x_des,y_des,z_des`` [m]; ``position_error`` [m]; ``orientation_error`` [rad];
    ``condition_number``.
    """
    names = list(trace.joint_names)
    header = ["t", *names, *_numbered("qd", names), "x", "y", "z", "x_des", "y_des", "z_des"]
    header += ["position_error", "orientation_error", "condition_number"]
    table = np.column_stack(
        [
            trace.t_s,
            trace.q_rad,
            trace.qd_rad_s,
            trace.pen_tip_in_world,
            trace.path.position_in_world,
            trace.position_error_m,
            trace.orientation_error_rad,
            trace.condition_number,
        ]
    )
    return header, table


def torque_table(profile: TorqueProfile) -> tuple[list[str], FloatArray]:
    """The torque profile as a table.

    Columns: ``t`` [s]; ``q1..q7`` [rad]; ``tau1..tau7`` [Nm] (total);
    ``tau_gravity1..7`` and ``tau_contact1..7`` [Nm] (its two parts).
    """
    names = list(profile.joint_names)
    header = ["t", *names, *_numbered("tau", names)]
    header += _numbered("tau_gravity", names) + _numbered("tau_contact", names)
    table = np.column_stack(
        [profile.t_s, profile.q_rad, profile.tau_Nm, profile.gravity_Nm, profile.contact_Nm]
    )
    return header, table


def drawing_table(trace: Trace, profile: TorqueProfile) -> tuple[list[str], FloatArray]:
    """A drawing's motion as a table: joints, pen tip, pen state, torques.

    Columns: ``t`` [s]; ``q1..q7`` [rad]; ``qd1..qd7`` [rad/s] (central differences, zero
    at both ends where the arm stands still); ``x,y,z`` (pen tip reached) and
    ``x_des,y_des,z_des`` [m]; ``pen_down`` (1 or 0); ``stroke`` (its index
    from 0 while drawing, -1 while travelling); ``contact``, the share of the pen's force
    on the board (1 while drawing, ramping at each stroke's ends, 0 in the air);
    ``tau1..tau7`` [Nm] (tau = g - J^T F) and ``tau_contact1..tau_contact7`` [Nm], its
    contact part -J^T F (what the motors add to press the pen on the board).
    """
    names = list(trace.joint_names)
    header = ["t", *names, *_numbered("qd", names), "x", "y", "z", "x_des", "y_des", "z_des"]
    header += ["pen_down", "stroke", "contact", *_numbered("tau", names)]
    header += _numbered("tau_contact", names)
    path = trace.path
    velocity, _ = rest_rates(trace.q_rad, path.dt_s)
    table = np.column_stack(
        [
            trace.t_s,
            trace.q_rad,
            velocity,
            trace.pen_tip_in_world,
            path.position_in_world,
            path.pen_down.astype(np.float64),
            path.stroke.astype(np.float64),
            path.contact,
            profile.tau_Nm,
            profile.contact_Nm,
        ]
    )
    return header, table
