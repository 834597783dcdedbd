"""One tracker for every pen path: the seed's square 6x6 law or all seven joints.

The model decides which: with one joint locked (the seed's q3) the pen-tip Jacobian is
square and ``square.track_square`` inverts it (closed loop, or the seed's open loop);
with none locked, ``redundant.track_redundant`` resolves the redundancy within the joint
limits. The seed's circle is one more path (``path.circle.circle_path``).
"""

from __future__ import annotations

from collections.abc import Sequence

from pandapen._validation import FloatArray, of_type
from pandapen.errors import InvalidParameterError
from pandapen.path.circle import circle_path
from pandapen.path.circle_spec import CircleSpec
from pandapen.path.pen_path import PenPath
from pandapen.robot.model import JOINT_NAMES, PenModel
from pandapen.tracking.redundant import DEFAULT_NULL_SPACE_GAIN, track_redundant
from pandapen.tracking.square import (
    DEFAULT_MAX_CONDITION_NUMBER,
    DEFAULT_MAX_POSITION_ERROR_M,
    track_square,
)
from pandapen.tracking.trace import Trace

__all__ = [
    "trace_circle",
    "trace_circle_redundant",
    "trace_path",
    "trace_path_redundant",
    "track",
]


def track(
    model: PenModel,
    path: PenPath,
    *,
    q_start: Sequence[float] | FloatArray | None = None,
    closed_loop: bool = True,
    correct: bool = True,
    null_space_gain: float = DEFAULT_NULL_SPACE_GAIN,
    max_position_error_m: float = DEFAULT_MAX_POSITION_ERROR_M,
    max_condition_number: float = DEFAULT_MAX_CONDITION_NUMBER,
    velocity_limited: bool = True,
    stop_early: bool = False,
) -> Trace:
    """Follow a pen path from ``q_start``, every sample checked.

    Args:
        model: The model; one joint locked (square Jacobian, ``square.track_square``) or
            none (seven joints, ``redundant.track_redundant``).
        path: The pen path; its first pose must be the pen's pose at ``q_start``.
        q_start: Full start configuration [rad]; defaults to the seed's start pose.
        closed_loop: Pose feedback and per-sample correction (True), or the seed's pure
            integration (False; square Jacobian only).
        correct: With ``closed_loop`` and the square Jacobian, correct each sample onto
            the path (False: the feedback alone, a quick coarse trace).
        null_space_gain: With seven joints, the gain of the pull to mid-range [1/s].
        max_position_error_m: Largest position error accepted before correction [m].
        max_condition_number: Largest Jacobian condition number accepted.
        velocity_limited: With seven joints, hold each step within the velocity limits
            times the sample period (False for a path sampled on its arc length).
        stop_early: With seven joints, a screening trace: stop where the task cannot be
            met within the joint bounds (``BoundHeldError``) or the pen leaves the path.

    Returns:
        The trace.

    Raises:
        InvalidParameterError: If a parameter is out of range, the model locks other
            than one joint or none, or the path does not start at the pen's pose.
        SingularityError: If the Jacobian becomes near-singular along the path.
        TrackingError: If the pen leaves the path.
    """
    free = len(model.free_indices)
    if free == len(JOINT_NAMES) - 1:
        return track_square(
            model,
            path,
            q_start=q_start,
            closed_loop=closed_loop,
            correct=correct,
            max_position_error_m=max_position_error_m,
            max_condition_number=max_condition_number,
        )
    if free != len(JOINT_NAMES):
        raise InvalidParameterError(
            "locked_joints", dict(model.locked_joints), "one locked joint, or none"
        )
    if not closed_loop:
        raise InvalidParameterError(
            "closed_loop", False, "True with seven joints (the open loop needs a square Jacobian)"
        )
    return track_redundant(
        model,
        path,
        q_start=q_start,
        null_space_gain=null_space_gain,
        max_position_error_m=max_position_error_m,
        max_condition_number=max_condition_number,
        correct=correct,
        velocity_limited=velocity_limited,
        stop_early=stop_early,
    )


def trace_circle(
    model: PenModel,
    spec: CircleSpec | None = None,
    *,
    q_start: Sequence[float] | FloatArray | None = None,
    closed_loop: bool = True,
    null_space_gain: float = DEFAULT_NULL_SPACE_GAIN,
    max_position_error_m: float = DEFAULT_MAX_POSITION_ERROR_M,
    max_condition_number: float = DEFAULT_MAX_CONDITION_NUMBER,
) -> Trace:
    """Draw the seed's circle from ``q_start``: ``track`` on ``circle_path``.

    The circle lies in the vertical plane x = S_x through the pen tip's start point S
    (its top), with the pen held at its start orientation: any ``q_start`` defines its
    own board this way (the command line accepts only starts at the seed's S).

    Args:
        model: The model (one joint locked, or none for seven joints).
        spec: Circle radius, period, steps and timing; defaults to ``CircleSpec()``.
        q_start: Full start configuration [rad]; defaults to the seed's start pose.
        closed_loop: Pose feedback (True) or the seed's pure integration (False).
        null_space_gain: With seven joints, the gain of the pull to mid-range [1/s].
        max_position_error_m: Largest position error accepted at any sample [m].
        max_condition_number: Largest Jacobian condition number accepted.

    Returns:
        The trace, every sample checked.
    """
    spec = CircleSpec() if spec is None else of_type("spec", spec, CircleSpec)
    q_full = model.check_configuration(model.seed_start() if q_start is None else q_start)
    position, rotation = model.pen_tip_pose(q_full)
    return track(
        model,
        circle_path(position, spec, rotation),
        q_start=q_full,
        closed_loop=closed_loop,
        null_space_gain=null_space_gain,
        max_position_error_m=max_position_error_m,
        max_condition_number=max_condition_number,
    )


trace_path = track
"""The former name of ``track``, kept for users' code."""
trace_path_redundant = track
"""The former name of ``track`` for seven joints, kept for users' code."""
trace_circle_redundant = trace_circle
"""The former name of ``trace_circle`` for seven joints, kept for users' code."""
