"""The search for a start configuration from which a whole path stays inside the limits.

With joint 3 locked, each lock value leaves a handful of inverse-kinematics branches
that put the pen at the path's first pose; a drawing also leaves the pen's roll about its
own axis free. ``find_path_start`` solves the pose for a grid of joint-3 lock values (and
rolls) from several initial guesses, traces a coarse version of the path from every
distinct solution, and keeps the one that stays inside every position and velocity limit
with the largest margin, preferring a well-conditioned Jacobian; the best candidates are
confirmed on the full path.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray, of_type
from pandapen.checks.limits import LimitViolation
from pandapen.errors import InfeasibleError, InvalidParameterError
from pandapen.path.circle import circle_path
from pandapen.path.circle_spec import CircleSpec
from pandapen.path.pen_path import PenPath
from pandapen.planning.start_screening import screen_start
from pandapen.robot.loading import load_model
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.conditioning import DEFAULT_HALT_CONDITION
from pandapen.tracking.start import pen_pose_target, solve_start

__all__ = ["StartChoice", "find_path_start", "find_start"]

_Q3 = JOINT_NAMES.index("q3")
WIDE_LOCK_VALUES = 41
"""Joint-3 lock values of the denser search, across its range."""
WIDE_GUESS_FACTOR = 4
"""The denser search tries this many times the guesses per lock value."""


@dataclass(frozen=True)
class StartChoice:
    """A start configuration chosen by the search, and why.

    Attributes:
        q_rad: The full start configuration [rad], q3 at its lock value.
        path_index: Which of the candidate paths (pen rolls) it starts.
        margin_rad: Smallest distance to a position limit along the path [rad].
        margin_joint: The joint that comes closest to its position limits.
        peak_speed_use: Largest |qd| / velocity limit along the path.
        condition_max: Largest Jacobian condition number along the path.
        candidates: Distinct configurations that reach the pen pose and were traced.
        feasible: How many of them keep the path inside every position and velocity limit.
        reason: One sentence for the user.
    """

    q_rad: FloatArray
    path_index: int
    margin_rad: float
    margin_joint: str
    peak_speed_use: float
    condition_max: float
    candidates: int
    feasible: int
    reason: str


def find_start(
    spec: CircleSpec | None = None,
    *,
    pen_length_m: float = 0.1,
    pen_mass_kg: float = 0.0,
    geometry: str = "urdf",
    robot: str = "panda",
    lock_values_rad: Sequence[float] | None = None,
    guesses_per_lock: int = 8,
    halt_condition: float = DEFAULT_HALT_CONDITION,
    seed: int = 0,
    widen: bool = True,
) -> tuple[PenModel, StartChoice]:
    """A start for the seed's circle: the pen at S pointing along +x, the circle feasible.

    Args:
        spec: The circle to draw; defaults to ``CircleSpec()``.
        pen_length_m: Pen length [m].
        pen_mass_kg: Pen mass [kg].
        geometry: ``"urdf"`` or ``"seed-dh"``.
        robot: ``"panda"`` or ``"fr3"`` (whose limits).
        lock_values_rad: Joint-3 lock values to try [rad]; by default 15 across its range.
        guesses_per_lock: Random initial guesses per lock value, besides the seed's pose.
        halt_condition: Condition numbers below this are preferred.
        seed: Seed of the random guesses (the search is deterministic).
        widen: When no start is found, search once more, denser (``find_path_start``).

    Returns:
        The model to trace with (joint 3 locked at the chosen value; the returned
        ``q_rad`` is a configuration of it) and the choice.

    Raises:
        InfeasibleError: If no start keeps the circle inside the limits.
    """
    spec = CircleSpec() if spec is None else of_type("spec", spec, CircleSpec)
    reference = load_model(pen_length_m, pen_mass_kg, geometry=geometry, robot=robot)
    position, rotation = pen_pose_target(reference)
    screening = CircleSpec(spec.radius_m, spec.period_s, min(spec.steps, 250), spec.timing)
    model, choice = find_path_start(
        [circle_path(position, spec, rotation)],
        [circle_path(position, screening, rotation)],
        pen_length_m=pen_length_m,
        pen_mass_kg=pen_mass_kg,
        geometry=geometry,
        robot=robot,
        lock_values_rad=lock_values_rad,
        guesses_per_lock=guesses_per_lock,
        halt_condition=halt_condition,
        seed=seed,
        what="the circle",
        pose="at S pointing along +x",
        widen=widen,
    )
    return model, choice


def find_path_start(
    paths: Sequence[PenPath],
    screening_paths: Sequence[PenPath] | None = None,
    *,
    pen_length_m: float = 0.1,
    pen_mass_kg: float = 0.0,
    geometry: str = "urdf",
    robot: str = "panda",
    lock_values_rad: Sequence[float] | None = None,
    guesses_per_lock: int = 8,
    halt_condition: float = DEFAULT_HALT_CONDITION,
    seed: int = 0,
    what: str = "the path",
    pose: str = "at the path's start pose",
    widen: bool = True,
) -> tuple[PenModel, StartChoice]:
    """Search the configurations that start one of ``paths`` for one that keeps it feasible.

    When none does, the search is run once more, denser (``WIDE_GUESS_FACTOR`` times the
    guesses, and ``WIDE_LOCK_VALUES`` lock values across joint 3's range unless
    ``lock_values_rad`` names them), unless ``widen`` is False.

    Args:
        paths: Alternatives for the same task (a drawing with different pen rolls); the
            choice says which one it starts.
        screening_paths: Coarser versions of ``paths`` (fewer samples) traced for every
            candidate; the best are then confirmed on ``paths``. Defaults to ``paths``.
        pen_length_m: Pen length [m].
        pen_mass_kg: Pen mass [kg].
        geometry: ``"urdf"`` or ``"seed-dh"``.
        robot: ``"panda"`` or ``"fr3"`` (whose limits).
        lock_values_rad: Joint-3 lock values to try [rad]; by default 15 values across
            its range.
        guesses_per_lock: Random initial guesses per lock value and path, besides the
            seed's pose.
        halt_condition: Condition numbers below this are preferred.
        seed: Seed of the random guesses (the search is deterministic).
        what: The task's name, for the messages.
        pose: The start pose in words, for the messages.
        widen: Search denser before giving up.

    Returns:
        The model with joint 3 locked at the chosen value, and the choice.

    Raises:
        InvalidParameterError: If the two path lists differ in length or are empty.
        InfeasibleError: If no start keeps a path inside the position and velocity
            limits; the message names the limit that fails first for the best candidate.
    """
    screening = list(paths if screening_paths is None else screening_paths)
    if not paths or len(screening) != len(paths):
        raise InvalidParameterError(
            "screening_paths", len(screening), f"one per path ({len(paths)}), at least one"
        )
    reference = load_model(pen_length_m, pen_mass_kg, geometry=geometry, robot=robot)
    q3_lower = reference.full.lowerPositionLimit[_Q3]
    q3_upper = reference.full.upperPositionLimit[_Q3]
    values = (
        np.linspace(q3_lower + 0.1, q3_upper - 0.1, 15)
        if lock_values_rad is None
        else np.asarray(lock_values_rad, dtype=np.float64)
    )
    search = functools.partial(
        _search,
        list(paths),
        screening,
        (pen_length_m, pen_mass_kg, geometry, robot),
        halt_condition=halt_condition,
        what=what,
        pose=pose,
    )
    try:
        return search(values, guesses_per_lock, seed)
    except InfeasibleError:
        if not widen:
            raise
    # A denser search before giving up: more guesses for each lock value, and more lock
    # values unless the caller named its own (joint 3 stays where it was asked to be).
    wide = (
        np.linspace(q3_lower + 0.1, q3_upper - 0.1, WIDE_LOCK_VALUES)
        if lock_values_rad is None
        else values
    )
    guesses = guesses_per_lock * WIDE_GUESS_FACTOR
    try:
        return search(wide, guesses, seed + 1)
    except InfeasibleError as error:
        raise InfeasibleError(
            f"{error} (in a second, denser search: {len(wide)} joint-3 lock values, "
            f"{guesses} guesses each)"
        ) from None


def _search(
    paths: list[PenPath],
    screening: list[PenPath],
    arm: tuple[float, float, str, str],
    values: FloatArray,
    guesses_per_lock: int,
    seed: int,
    *,
    halt_condition: float,
    what: str,
    pose: str,
) -> tuple[PenModel, StartChoice]:
    """One pass of the search over ``values`` of joint 3, ``guesses_per_lock`` each."""
    pen_length_m, pen_mass_kg, geometry, robot = arm
    rng = np.random.default_rng(seed)
    found: list[tuple[tuple[bool, float, float], PenModel, int, FloatArray]] = []
    closest: tuple[float, LimitViolation] | None = None
    tried = 0
    for value in values:
        try:
            model = load_model(
                pen_length_m, pen_mass_kg, {"q3": float(value)}, geometry, robot=robot
            )
        except InvalidParameterError:
            continue
        guesses = [model.seed_start()] + [
            rng.uniform(model.lower_limits_rad, model.upper_limits_rad)
            for _ in range(guesses_per_lock)
        ]
        for index, path in enumerate(screening):
            solutions: list[FloatArray] = []
            for guess in guesses:
                guess[_Q3] = value
                q = solve_start(model, guess, path.position_in_world[0], path.rotation_in_world)
                if q is None or any(np.abs(q - other).max() < 1e-3 for other in solutions):
                    continue
                solutions.append(q)
            for q in solutions:
                tried += 1
                screened = screen_start(model, path, q, correct=False)
                if screened is None:
                    continue
                if screened.violations:
                    first = min(screened.violations, key=lambda v: v.first_time_s)
                    if closest is None or first.first_time_s > closest[0]:
                        closest = (first.first_time_s, first)
                    continue
                condition = screened.condition_max
                key = (condition < halt_condition, screened.margin_rad, -condition)
                found.append((key, model, index, q))
    # The best candidates first; each is confirmed on the full path.
    for _, model, index, q in sorted(found, key=lambda item: item[0], reverse=True):
        confirmed = screen_start(model, paths[index], q)
        if confirmed is None or confirmed.violations:
            continue
        reason = (
            f"joint 3 locked at {q[_Q3]:+.3f} rad: of {tried} configurations that put the pen "
            f"{pose}, {len(found)} {'keeps' if len(found) == 1 else 'keep'} {what} inside every "
            "position and velocity limit; this "
            f"one has the largest margin to the position limits ({confirmed.margin_rad:.3f} "
            f"rad, {confirmed.margin_joint}), peak speed {confirmed.peak_speed_use:.0%} of "
            f"the limit and condition number at most {confirmed.condition_max:.3g}"
        )
        return model, StartChoice(
            q,
            index,
            confirmed.margin_rad,
            confirmed.margin_joint,
            confirmed.peak_speed_use,
            confirmed.condition_max,
            tried,
            len(found),
            reason,
        )
    detail = "" if closest is None else f"; the best start fails first: {closest[1].describe()}"
    raise InfeasibleError(
        f"no start configuration keeps {what} inside the position and velocity limits: "
        f"{tried} configurations reaching the pen pose tried{detail}"
    )
