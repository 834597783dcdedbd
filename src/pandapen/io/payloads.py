"""Reports as JSON values: what drawing.json holds and ``--json`` prints."""

from __future__ import annotations

from dataclasses import asdict
from typing import Any

import numpy as np

from pandapen.checks.collisions import CollisionReport
from pandapen.checks.feasibility import FeasibilityReport
from pandapen.planning.approach import Move

__all__ = ["collision_payload", "feasibility_payload", "listed", "move_payload"]


def listed(values: Any) -> list[float]:
    """An array as a flat list of floats, for JSON."""
    return [float(v) for v in np.asarray(values).ravel()]


def feasibility_payload(report: FeasibilityReport) -> dict[str, Any]:
    """The report as JSON: per-joint usage, conditioning, violations with first times."""
    c = report.conditioning
    return {
        "feasible": report.feasible,
        "first_failure": report.first_failure,
        "joints": [
            {key: value for key, value in asdict(usage).items() if value == value}  # drop NaN
            for usage in report.joints
        ],
        "sigma_min": c.sigma_min,
        "sigma_min_time_s": c.sigma_min_time_s,
        "condition_max": c.condition_max,
        "condition_max_time_s": c.condition_max_time_s,
        "sigma_at_condition_max": c.sigma_at_condition_max,
        "slowdown_condition": c.slowdown_condition,
        "halt_condition": c.halt_condition,
        "first_slowdown_time_s": c.first_slowdown_time_s,
        "first_halt_time_s": c.first_halt_time_s,
        "max_dynamic_torque_Nm": None
        if report.torques is None
        else report.torques.max_dynamic_torque_Nm,
        "violations": [asdict(v) for v in report.violations],
        "collisions": collision_payload(report.collisions),
    }


def collision_payload(report: CollisionReport | None) -> dict[str, Any] | None:
    """The clearances as JSON (None when collisions were not checked)."""
    if report is None:
        return None
    return {
        "ok": report.ok,
        "checked_samples": report.checked_samples,
        "clearances": [asdict(c) for c in report.clearances],
        "first_collision": None
        if report.first_collision is None
        else asdict(report.first_collision),
    }


def move_payload(move: Move | None, rest_rad: Any = None) -> dict[str, Any] | None:
    """A move to or from the drawing as JSON (None when not planned)."""
    if move is None:
        return None
    return {
        "duration_s": move.duration_s,
        "samples": len(move.t_s),
        "feasible": move.feasible,
        "first_failure": move.first_failure,
        "via_height_m": move.via_height_m,
        "line_start": move.line_start,
        "rest_q": None if rest_rad is None else listed(rest_rad),
        "violations": [asdict(v) for v in move.report.violations],
        "collisions": collision_payload(move.report.collisions),
    }
