"""The seed's circle as one ``Plan``: the start, the model, the tracker, its time law.

The command line's choices for ``trace``, ``torques`` and ``check`` in one call, as
``drawing_plan.plan_drawing`` makes them for a drawing.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

from pandapen._validation import of_type
from pandapen.checks.statics import Wrench
from pandapen.errors import InvalidParameterError
from pandapen.path.circle_spec import CircleSpec
from pandapen.planning.result import Plan
from pandapen.planning.start_search import find_start
from pandapen.robot.loading import load_model
from pandapen.tracking.start import given_start
from pandapen.tracking.track import trace_circle

__all__ = ["plan_circle"]


def plan_circle(
    spec: CircleSpec | None = None,
    *,
    start: str | Sequence[float] = "seed",
    free_joint3: bool = False,
    closed_loop: bool = True,
    pen_length_m: float = 0.1,
    pen_mass_kg: float = 0.0,
    geometry: str = "urdf",
    wrench: Wrench | None = None,
    speed_factor: float = 0.5,
    rate_hz: float = 1000.0,
    robot: str = "panda",
) -> Plan:
    """The seed's circle, from the start asked for, with the tracker asked for.

    Args:
        spec: Radius, period, steps and timing; ``CircleSpec()`` by default.
        start: ``"seed"`` (the seed's pose), ``"auto"`` (``find_start``) or a full
            configuration that puts the pen at S pointing along +x [rad].
        free_joint3: Track with all seven joints (from the same start).
        closed_loop: The closed-loop tracker (False: the seed's pure integration).
        pen_length_m: Pen length [m].
        pen_mass_kg: Pen mass [kg].
        geometry: ``"urdf"`` or ``"seed-dh"``.
        wrench: The board's wrench on the pen; the seed's F = (-5, 0, 0) N by default.
        speed_factor: With ``spec.timing == "optimal"``: the scale of every joint rate
            limit, 0 < k <= 1. The period is then the law's, sampled at ``rate_hz``
            (``spec.period_s`` and ``spec.steps`` are not used).
        rate_hz: Sample rate of the optimal law [Hz].
        robot: ``"panda"`` or ``"fr3"``: whose limits the plan keeps.

    Raises:
        InvalidParameterError: On a bad option or combination.
        InfeasibleError: If ``start="auto"`` finds no feasible start.
        TrackingError: If the circle cannot be followed.
    """
    if free_joint3 and not closed_loop:
        raise InvalidParameterError(
            "--open-loop", True, "not with --free-joint3 (it tracks in closed loop)"
        )
    spec = CircleSpec() if spec is None else of_type("spec", spec, CircleSpec)
    choice = None
    q_start = None
    if isinstance(start, str) and start == "seed":
        model = load_model(
            pen_length_m=pen_length_m, pen_mass_kg=pen_mass_kg, geometry=geometry, robot=robot
        )
    elif isinstance(start, str) and start == "auto":
        # The optimal law is found from the start: the start is searched on the smooth one.
        searched = dataclasses.replace(spec, timing="smooth") if spec.timing == "optimal" else spec
        model, choice = find_start(
            searched,
            pen_length_m=pen_length_m,
            pen_mass_kg=pen_mass_kg,
            geometry=geometry,
            robot=robot,
        )
        q_start = choice.q_rad
    elif isinstance(start, str):
        raise InvalidParameterError("start", start, "seed, auto or seven joint angles [rad]")
    else:
        model, q_start = given_start(
            start,
            pen_length_m=pen_length_m,
            pen_mass_kg=pen_mass_kg,
            geometry=geometry,
            robot=robot,
        )
    wrench = wrench or Wrench()
    if free_joint3:
        q_start = model.seed_start() if q_start is None else q_start
        model = load_model(
            pen_length_m=pen_length_m,
            pen_mass_kg=pen_mass_kg,
            locked_joints={},
            geometry=geometry,
            robot=robot,
        )
    if spec.timing == "optimal":
        from pandapen.timing.circle import optimal_circle

        trace = optimal_circle(model, spec, q_start, wrench, speed_factor, rate_hz)
    else:
        trace = trace_circle(model, spec, q_start=q_start, closed_loop=closed_loop)
    return Plan(model, trace, choice, wrench)
