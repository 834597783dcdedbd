"""Moves that find their way: a sampling-based motion planner in the arm's joint space.

Where a straight joint motion between two configurations collides (the arm's links
sweeping through the board, the floor or the arm itself), OMPL's RRT-Connect looks for a
path through the seven joints' position ranges whose every state keeps a margin clear of
everything ``checks.clearance.Scene`` knows (the floor, the board's plate, the arm, the
pen, and the pen tip in front of the board), each edge checked every
``EDGE_RESOLUTION_RAD``; OMPL's simplifier then shortens it (shortcuts and smoothing, the
same checks). The waypoints are joined by straight joint motions timed from rest to rest
(``planning.joint_moves.joint_move``: every velocity, acceleration, jerk and torque-rate
limit), so the timed motion runs exactly along the checked edges; the caller checks the
timed motion as every move is checked (``checks.move``).
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from functools import cache

import numpy as np

from pandapen._validation import FloatArray, finite_vector, positive_float
from pandapen.checks.clearance import DEFAULT_FLOOR_Z_M, Scene
from pandapen.drawing.board import Board
from pandapen.errors import InfeasibleError, MissingDependencyError
from pandapen.robot.model import JOINT_NAMES, PenModel

__all__ = [
    "DEFAULT_BUDGET_S",
    "DEFAULT_MARGIN_M",
    "EDGE_RESOLUTION_RAD",
    "free_path",
]

DEFAULT_MARGIN_M = 0.01
"""How far every planned state keeps from anything it could touch [m]."""
MIN_MARGIN_M = 0.002
"""The margin is lowered to half the ends' own clearance, never below this [m]."""
DEFAULT_BUDGET_S = 5.0
"""How long the planner looks for a path, and again how long it may shorten it [s]."""
EDGE_RESOLUTION_RAD = 0.01
"""The largest joint step between two checked states of an edge [rad]."""
LIMIT_MARGIN_RAD = 0.02
"""How far inside each joint's position range the planner keeps [rad]."""


def free_path(
    model: PenModel,
    q_from_rad: Sequence[float] | FloatArray,
    q_to_rad: Sequence[float] | FloatArray,
    board: Board | None,
    *,
    floor_z_m: float = DEFAULT_FLOOR_Z_M,
    margin_m: float = DEFAULT_MARGIN_M,
    budget_s: float = DEFAULT_BUDGET_S,
) -> FloatArray:
    """A collision-free joint path between two configurations, shortened.

    Args:
        model: The model (``urdf`` geometry); every joint may move.
        q_from_rad: Full start configuration [rad].
        q_to_rad: Full goal configuration [rad].
        board: The board to keep clear of (None: none).
        floor_z_m: Height of the floor [m].
        margin_m: Clearance every state keeps [m]; lowered to half of the ends' own
            clearance where they are nearer than that (never below ``MIN_MARGIN_M``).
        budget_s: How long to look for a path, and then to shorten it [s].

    Returns:
        The waypoints, (N, 7) [rad], the first ``q_from``, the last ``q_to``; every
        straight joint line between two of them keeps the margin.

    Raises:
        MissingDependencyError: If OMPL is not installed.
        InfeasibleError: If an end touches something, or no path is found in the budget
            (naming what is in the way of the straight line).
    """
    try:
        from ompl import base as ob
        from ompl import geometric as og
    except ImportError:
        raise MissingDependencyError("ompl", "plan", "a planned move") from None
    start = finite_vector("q_from", q_from_rad, len(JOINT_NAMES))
    goal = finite_vector("q_to", q_to_rad, len(JOINT_NAMES))
    budget = positive_float("planner budget", budget_s)
    scene = Scene(model, board, floor_z_m=floor_z_m)
    margin = _margin(scene, start, goal, positive_float("margin", margin_m))
    low, high = _bounds(model, start, goal)
    _quiet_and_seeded()
    space = ob.RealVectorStateSpace(len(JOINT_NAMES))
    bounds = ob.RealVectorBounds(len(JOINT_NAMES))
    for j in range(len(JOINT_NAMES)):
        bounds.setLow(j, float(low[j]))
        bounds.setHigh(j, float(high[j]))
    space.setBounds(bounds)
    setup = og.SimpleSetup(space)

    def valid(state: object) -> bool:
        q = np.array([state[j] for j in range(len(JOINT_NAMES))])  # type: ignore[index]
        return scene.clearance_m(q) > margin

    setup.setStateValidityChecker(valid)
    information = setup.getSpaceInformation()
    # OMPL's resolution is a share of the space's extent; an edge's states at most a
    # joint step apart (the Euclidean step bounds every joint's).
    information.setStateValidityCheckingResolution(EDGE_RESOLUTION_RAD / space.getMaximumExtent())
    ends = []
    for q in (start, goal):
        state = information.allocState()
        for j in range(len(JOINT_NAMES)):
            state[j] = float(q[j])
        ends.append(state)
    setup.setStartAndGoalStates(ends[0], ends[1])
    setup.setPlanner(og.RRTConnect(information))
    solved = setup.solve(budget)
    if not solved or "Exact" not in str(solved):
        straight = _first_obstacle(scene, start, goal)
        raise InfeasibleError(
            f"no collision-free move found in {budget:g} s (a straight one: {straight})"
        )
    setup.simplifySolution(budget)
    path = setup.getSolutionPath()
    waypoints = np.array(
        [
            [path.getState(i)[j] for j in range(len(JOINT_NAMES))]
            for i in range(path.getStateCount())
        ]
    )
    waypoints[0], waypoints[-1] = start, goal
    return _without_repeats(waypoints)


def _margin(scene: Scene, start: FloatArray, goal: FloatArray, asked: float) -> float:
    """The clearance to keep: the asked one, or half the ends' where they are nearer."""
    for name, q in (("start", start), ("goal", goal)):
        closest = scene.closest(q)
        if closest.distance_m <= MIN_MARGIN_M:
            raise InfeasibleError(f"no move can be planned: at its {name}, {closest.describe()}")
    ends = min(scene.clearance_m(start), scene.clearance_m(goal))
    return max(min(asked, 0.5 * ends), MIN_MARGIN_M)


def _bounds(model: PenModel, start: FloatArray, goal: FloatArray) -> tuple[FloatArray, FloatArray]:
    """The joints' ranges less a margin, widened to hold both ends."""
    low = np.asarray(model.full.lowerPositionLimit, dtype=np.float64) + LIMIT_MARGIN_RAD
    high = np.asarray(model.full.upperPositionLimit, dtype=np.float64) - LIMIT_MARGIN_RAD
    return np.minimum(low, np.minimum(start, goal)), np.maximum(high, np.maximum(start, goal))


@cache
def _quiet_and_seeded() -> None:
    """OMPL silent, its sampler seeded once per process (its generators come from it)."""
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(1)


def _first_obstacle(scene: Scene, start: FloatArray, goal: FloatArray) -> str:
    """What the straight joint line between two configurations runs into, in words."""
    steps = max(int(np.ceil(np.abs(goal - start).max() / EDGE_RESOLUTION_RAD)), 1)
    nearest = None
    for s in np.linspace(0.0, 1.0, steps + 1):
        closest = scene.closest(start + s * (goal - start))
        if closest.distance_m <= 0.0:
            return closest.describe()
        if nearest is None or closest.distance_m < nearest.distance_m:
            nearest = closest
    return "nothing in the way" if nearest is None else nearest.describe()


def _without_repeats(waypoints: FloatArray) -> FloatArray:
    """The waypoints without consecutive repeats."""
    kept = [waypoints[0]]
    for a, b in itertools.pairwise(waypoints):
        if np.abs(b - a).max() > 1e-9:
            kept.append(b)
    if len(kept) == 1:
        kept.append(waypoints[-1])
    return np.array(kept)
