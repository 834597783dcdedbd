"""Joint motions from rest to rest: straight lines in joint space, timed by ruckig.

A joint motion is a straight line in joint space timed by ruckig (one jerk-limited law
along it, within every joint's velocity, acceleration and jerk limits times the speed
factor, slowed where an FR3's position-dependent envelope lowers its velocity limits,
its jerk softened until the torque rate keeps within its limit). ``routes`` are the
straight ones a move tries first; ``planned_route`` times a motion planner's waypoints
(``free_space.free_path``) the same way.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from pandapen._validation import FloatArray, finite_vector, positive_float
from pandapen.checks.limits import torque_rate_of
from pandapen.checks.move import full_dynamics
from pandapen.drawing.board import Board
from pandapen.planning.free_space import free_path
from pandapen.robot.limits import published_limits
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.robot.velocity_limits import robot_velocity_bounds
from pandapen.timing.travel import rest_to_rest_1d

__all__ = ["joint_move", "planned_route", "routes"]

ENVELOPE_SLOWDOWN = 0.7
"""A joint motion breaking an FR3's position-dependent velocity limits is slowed by this."""
TORQUE_RATE_SHARE = 0.8
"""A joint motion's jerk is softened until its torque rate is at most this share of the limit."""
MAX_ATTEMPTS = 10
"""Times a joint motion is planned again, slower or softer, before it is checked as is."""

SAMPLED_MARGIN = 0.95
"""Share of the (scaled) acceleration and jerk limits a joint move is planned to: at
speed factor 1 its samples at 1 kHz must keep within the limits themselves."""


def joint_move(
    model: PenModel,
    q_from_rad: Sequence[float] | FloatArray,
    q_to_rad: Sequence[float] | FloatArray,
    *,
    speed_factor: float,
    rate_hz: float,
) -> FloatArray:
    """A jerk-limited joint motion from rest to rest, every joint on one straight line.

    Args:
        model: The model (its robot's limits).
        q_from_rad: Full start configuration [rad].
        q_to_rad: Full end configuration [rad].
        speed_factor: Share of the velocity, acceleration and jerk limits, 0 < k <= 1.
        rate_hz: Sample rate [Hz].

    Returns:
        The samples, (K, 7) [rad], the first ``q_from``, the last ``q_to``.

    Raises:
        MissingDependencyError: If ruckig is not installed.
        InfeasibleError: If ruckig finds no motion.
    """
    start = finite_vector("q_from", q_from_rad, len(JOINT_NAMES))
    end = finite_vector("q_to", q_to_rad, len(JOINT_NAMES))
    k = positive_float("speed_factor", speed_factor)
    published = published_limits(model.robot)
    span = np.abs(end - start)
    if not span.max() > 0.0:
        return np.vstack([start, end])
    moving = span > 0.0
    # One law s(t) from 0 to 1 along the line q = start + s (end - start): each joint's
    # limit divided by its share of the line bounds s's rate, acceleration and jerk.
    velocity = k * np.asarray(model.velocity_limits_rad_s)
    # ruckig's law reaches its limits exactly; sampled, its finite differences overshoot.
    acceleration = SAMPLED_MARGIN * k * np.asarray(published.qdd_max_rad_s2)
    jerk = SAMPLED_MARGIN * k * np.asarray(published.jerk_max_rad_s3)
    q = np.vstack([start, end])
    for _ in range(MAX_ATTEMPTS):
        law = rest_to_rest_1d(
            1.0,
            float((velocity[moving] / span[moving]).min()),
            float((acceleration[moving] / span[moving]).min()),
            float((jerk[moving] / span[moving]).min()),
        )
        count = math.ceil(law.duration * rate_hz - 1e-9) + 1
        t = np.minimum(np.arange(count) / rate_hz, law.duration)
        s = np.clip([law.at_time(float(time))[0][0] for time in t], 0.0, 1.0)
        s[-1] = 1.0
        q = start + np.outer(s, end - start)
        q[0], q[-1] = start, end
        # An FR3 lowers its velocity limits near its position limits: slow down there.
        step = np.diff(q, axis=0) * rate_hz
        low, high = robot_velocity_bounds(model.robot, q[:-1], published.qd_max_rad_s)
        if ((step < low) | (step > high)).any():
            velocity = ENVELOPE_SLOWDOWN * velocity
            continue
        # The torque's rate follows the jerk (the inertia times it, and more): soften
        # the jerk until the torque rate keeps within its limits.
        if not model.has_inertia or len(q) < 3:
            break
        rate = torque_rate_of(t, full_dynamics(model, t, q))
        peak = float((np.abs(rate) / published.tau_rate_max_Nm_s).max())
        if peak <= TORQUE_RATE_SHARE:
            break
        jerk = jerk * TORQUE_RATE_SHARE / peak
    return np.asarray(q, dtype=np.float64)


def routes(
    model: PenModel,
    rest: FloatArray,
    top: FloatArray,
    name: str,
    *,
    speed_factor: float,
    rate_hz: float,
) -> list[FloatArray]:
    """The joint motions tried between the rest pose and the normal, in order.

    Straight from one to the other; then, turning the base first at the rest pose (the
    arm folded, far from the board) and reaching out after (for a retreat: drawing back
    first, then turning): the arm then comes at the board from the front, not across it.

    Args:
        model: The model.
        rest: The rest pose [rad].
        top: Where the move meets the board's normal [rad].
        name: ``"approach"`` (rest to top) or ``"retreat"`` (top to rest).
        speed_factor: Share of the joint limits.
        rate_hz: Sample rate [Hz].

    Returns:
        Each motion's samples, (K, 7), from its first configuration to its last.
    """
    turned = rest.copy()
    turned[0] = top[0]
    legs = [[rest, top]]
    if abs(turned[0] - rest[0]) > 1e-6:
        legs.append([rest, turned, top])
    found = []
    for leg in legs:
        points = leg if name == "approach" else leg[::-1]
        pieces = [
            joint_move(model, a, b, speed_factor=speed_factor, rate_hz=rate_hz)
            for a, b in itertools.pairwise(points)
        ]
        found.append(np.vstack([pieces[0], *(piece[1:] for piece in pieces[1:])]))
    return found


def planned_route(
    model: PenModel,
    q_from: FloatArray,
    q_to: FloatArray,
    board: Board | None,
    *,
    speed_factor: float,
    rate_hz: float,
    floor_z_m: float,
) -> FloatArray:
    """A joint motion around what is in the way: the planner's waypoints, timed.

    ``free_space.free_path``'s waypoints joined by rest-to-rest straight joint motions
    (``joint_move``), so the samples lie on the planner's checked edges.

    Raises:
        InfeasibleError: If the planner finds no path (naming what is in the way).
        MissingDependencyError: If OMPL or ruckig is not installed.
    """
    waypoints = free_path(model, q_from, q_to, board, floor_z_m=floor_z_m)
    pieces = [
        joint_move(model, a, b, speed_factor=speed_factor, rate_hz=rate_hz)
        for a, b in itertools.pairwise(waypoints)
    ]
    return np.vstack([pieces[0], *(piece[1:] for piece in pieces[1:])])
