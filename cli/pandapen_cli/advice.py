"""What helps when a motion is refused: the kinds of change that help its first failure."""

from __future__ import annotations

import pandapen as pp

__all__ = ["REMEDIES", "what_helps"]

REMEDIES: dict[str, str] = {
    "position": (
        "a joint reaches its range's end: a smaller drawing (--width, --height), the board "
        "nearer the middle of the arm's reach (nearer, higher, or tilted to face the arm), "
        "or all seven joints (--free-joint3)"
    ),
    "velocity": "a joint is too fast: a lower --speed-factor or --pen-speed",
    "acceleration": "a joint accelerates too hard: a lower --speed-factor or --pen-speed",
    "jerk": "a joint's jerk is too high: a lower --speed-factor",
    "effort": "a joint's torque is too high: a lower --pen-force, a lighter pen, the board lower",
    "effort rate": (
        "a joint's torque changes too fast: a lower --speed-factor, or a lower --pen-force "
        "(the force ramps up and down at each stroke's ends, 20 ms, or 2 ms per newton "
        "beyond 10 N)"
    ),
    "conditioning": (
        "the arm is near a singular pose: the board nearer (not at the edge of the arm's "
        "reach), tilted to face the arm, or a raised --halt-condition"
    ),
    "floor collision": "the arm reaches the floor: the board higher, or the right --floor-z",
    "self collision": "the arm folds onto itself: the board further out or to the side",
    "board collision": (
        "the arm or the pen meets the board: a larger --hover, a longer --pen-length, or "
        "another --from pose"
    ),
}
"""The kinds of change that help, per kind of first failure."""


def what_helps(plan: pp.Plan) -> str:
    """The kinds of change that help the plan's first failure, in words."""
    kind = plan.first_failure_kind
    return REMEDIES.get(kind or "", "another board placement or a smaller drawing")
