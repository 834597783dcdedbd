"""Going on after a stop: from a sample of the drawing to its end, checked.

A resume starts at a sample of the planned drawing (where the journal says the ink
stopped, a little back along the stroke; or a stroke's first sample): the arm goes from
where it is to the hover pose above that point and down the board's normal onto it
(``planning.approach.plan_approach``, checked), rests ``DWELL_S`` while the pen's force
ramps up, then plays the rest of the drawing from rest: the plan's own samples, entered
through a time law whose rate ramps from 0 to the plan's over ``RAMP_S`` (a quintic
smoothstep, so the joints' acceleration and jerk stay bounded), and the planned retreat.
The drawing's part is checked against every joint rate limit at 1 kHz before it runs.
"""

from __future__ import annotations

import numpy as np

from pandapen._validation import FloatArray
from pandapen.checks.motion import rest_to_rest
from pandapen.errors import InfeasibleError, InvalidParameterError
from pandapen.io.planned import ROBOT_RATE_HZ, PlannedTrajectory
from pandapen.planning.approach import Move, plan_approach
from pandapen.robot.limits import published_limits
from pandapen.robot.loading import load_model
from pandapen.run.preflight import RunStream

__all__ = ["DWELL_S", "RAMP_S", "resumed_stream", "stroke_start"]

DWELL_S = 0.05
"""How long the pen rests on the board before it goes on, its force ramping [s]."""
RAMP_S = 0.3
"""How long the time law takes to reach the plan's own rate from rest [s]."""


def stroke_start(plan: PlannedTrajectory, stroke: int) -> int:
    """The drawing's first sample of a stroke.

    Raises:
        InvalidParameterError: If the folder has no strokes, or not this one.
    """
    if plan.stroke is None:
        raise InvalidParameterError("--from-stroke", stroke, "a folder with its strokes")
    samples = np.flatnonzero(plan.stroke == stroke)
    if not samples.size:
        count = int(plan.stroke.max()) + 1
        raise InvalidParameterError("--from-stroke", stroke, f"0 to {count - 1}")
    return int(samples[0])


def _entered(plan: PlannedTrajectory, start: int) -> FloatArray:
    """Fractional plan samples from ``start``: the rate ramps from 0 to 1 sample per ms."""
    ramp = max(round(RAMP_S * ROBOT_RATE_HZ), 1)
    u = np.arange(ramp) / ramp
    rate = u**3 * (10.0 - 15.0 * u + 6.0 * u**2)  # samples per cycle
    first = start + np.concatenate([[0.0], np.cumsum(rate[:-1])])
    last = len(plan.q_rad) - 1
    rest = np.arange(first[-1] + rate[-1], last, 1.0)
    index = np.concatenate([first, rest, [float(last)]])
    return np.asarray(np.minimum(index, last), dtype=np.float64)


def _first_rate_break(q: FloatArray, robot: str) -> str | None:
    """The first joint rate limit a 1 kHz motion breaks, in words (None when none)."""
    limits = published_limits(robot)
    motion = rest_to_rest(np.arange(len(q)) / ROBOT_RATE_HZ, q)
    checks = (
        ("velocity", motion.qd_rad_s, limits.qd_max_rad_s, "rad/s"),
        ("acceleration", motion.qdd_rad_s2, limits.qdd_max_rad_s2, "rad/s^2"),
        ("jerk", motion.jerk_rad_s3, limits.jerk_max_rad_s3, "rad/s^3"),
    )
    for name, values, bound, unit in checks:
        over = np.abs(values) > bound
        if over.any():
            k, j = np.argwhere(over)[0]
            return (
                f"q{j + 1} {name} reaches {values[k, j]:.3g} {unit} (limit {bound[j]:g}) at "
                f"{k / ROBOT_RATE_HZ:.3f} s of the resumed drawing"
            )
    return None


def resumed_stream(
    plan: PlannedTrajectory, q_now_rad: FloatArray, start: int, *, speed_factor: float
) -> tuple[RunStream, Move]:
    """The run that goes on from the drawing's sample ``start``: approach, rest, drawing.

    Returns:
        The stream (its ``plan_sample`` names the drawing's sample of each row) and the
        approach to the sample, checked (check ``move.feasible`` before running).

    Raises:
        InvalidParameterError: If ``start`` is not a sample of the drawing.
        InfeasibleError: If the folder has no board, or the resumed drawing breaks a rate.
    """
    if not 0 <= start < len(plan.q_rad):
        raise InvalidParameterError("resume sample", start, f"0 to {len(plan.q_rad) - 1}")
    if plan.board is None:
        raise InfeasibleError("the drawing folder has no board: plan it again with draw")
    model = load_model(plan.pen_length_m, plan.pen_mass_kg, {}, robot=plan.robot)
    approach = plan_approach(
        model, q_now_rad, plan.q_rad[start], plan.board, lift_m=0.0,
        speed_factor=speed_factor, rate_hz=ROBOT_RATE_HZ, floor_z_m=plan.floor_z_m,
    )  # fmt: skip
    index = _entered(plan, start)
    samples = np.arange(len(plan.q_rad))
    drawn = np.column_stack([np.interp(index, samples, plan.q_rad[:, j]) for j in range(7)])
    dwell = round(DWELL_S * ROBOT_RATE_HZ)
    drawn = np.vstack([np.repeat(drawn[:1], dwell, axis=0), drawn])
    index = np.concatenate([np.full(dwell, float(start)), index])
    broken = _first_rate_break(drawn, plan.robot)
    if broken is not None:
        raise InfeasibleError(f"nothing moved: resuming there, {broken}")
    build = np.concatenate([np.linspace(0.0, 1.0, dwell), np.ones(len(drawn) - dwell)])
    contact = np.zeros(len(drawn))
    if plan.contact is not None:
        contact = np.interp(index, samples, plan.contact) * build
    torque = None
    if plan.contact_torque_Nm is not None:
        columns = [np.interp(index, samples, plan.contact_torque_Nm[:, j]) for j in range(7)]
        torque = np.column_stack(columns) * build[:, None]
    pieces = [approach.q_rad[:-1], drawn]
    phases = [np.zeros(len(approach.q_rad) - 1), np.ones(len(drawn))]
    plan_sample = [np.full(len(approach.q_rad) - 1, -1), np.floor(index).astype(np.int64)]
    if plan.retreat_q_rad is not None:
        pieces.append(plan.retreat_q_rad[1:])
        phases.append(np.full(len(plan.retreat_q_rad) - 1, 2.0))
        plan_sample.append(np.full(len(plan.retreat_q_rad) - 1, len(plan.q_rad) - 1))
    q = np.vstack(pieces)
    first = len(approach.q_rad) - 1
    rows = slice(first, first + len(drawn))
    full_contact = np.zeros(len(q))
    full_contact[rows] = contact
    full_torque = None
    if torque is not None:
        full_torque = np.zeros_like(q)
        full_torque[rows] = torque
    stream = RunStream(
        q, np.concatenate(phases), first, full_torque, full_contact,
        np.concatenate(plan_sample).astype(np.int64),
    )  # fmt: skip
    return stream, approach
