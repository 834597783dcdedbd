"""From a pen path to joint motion: the tracker, the start pose, the Trace it returns.

``track`` follows any ``PenPath`` (the square 6x6 law with one joint locked, or all seven
joints); ``trace_circle`` is it on the seed's circle. ``start`` solves the inverse
kinematics of one pen pose; ``checks`` stop a trace that would be wrong (reach,
singularity, error); ``conditioning`` judges the Jacobian against a slow-down and a halt
band. Uses ``robot``, ``drawing`` and ``path``.
"""

from pandapen.tracking.conditioning import (
    DEFAULT_HALT_CONDITION,
    DEFAULT_SLOWDOWN_CONDITION,
    Conditioning,
    condition_band,
    conditioning,
)
from pandapen.tracking.start import given_start, pen_pose_target, solve_start
from pandapen.tracking.trace import Trace
from pandapen.tracking.track import (
    trace_circle,
    trace_circle_redundant,
    trace_path,
    trace_path_redundant,
    track,
)

__all__ = [
    "DEFAULT_HALT_CONDITION",
    "DEFAULT_SLOWDOWN_CONDITION",
    "Conditioning",
    "Trace",
    "condition_band",
    "conditioning",
    "given_start",
    "pen_pose_target",
    "solve_start",
    "trace_circle",
    "trace_circle_redundant",
    "trace_path",
    "trace_path_redundant",
    "track",
]
