"""How well conditioned the pen-tip Jacobian is along a trace, judged like MoveIt Servo.

A servo controller slows down as the Jacobian's condition number enters a band (from
about 17) and halts at its top (about 30); a trace is judged by the first time it enters
each.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray, positive_float
from pandapen.errors import InvalidParameterError
from pandapen.tracking.trace import Trace

__all__ = [
    "DEFAULT_HALT_CONDITION",
    "DEFAULT_SLOWDOWN_CONDITION",
    "DRAWING_HALT_CONDITION",
    "DRAWING_SLOWDOWN_CONDITION",
    "Conditioning",
    "condition_band",
    "conditioning",
]

DEFAULT_SLOWDOWN_CONDITION = 17.0
"""Condition number from which a MoveIt-Servo-like controller slows down."""

DEFAULT_HALT_CONDITION = 30.0
"""Condition number at which it halts."""

DRAWING_SLOWDOWN_CONDITION = 40.0
"""Where a seven-joint drawing slows down: the task Jacobian's scale-free condition
number (``redundant.task_jacobian``: the tip's velocity and the pen's tilt, the angular
rows times 0.2 m; the roll, free, is not part of it)."""

DRAWING_HALT_CONDITION = 100.0
"""Where a seven-joint drawing halts, on the same measure."""


@dataclass(frozen=True)
class Conditioning:
    """The pen-tip Jacobian along the path.

    Attributes:
        sigma_min: Smallest singular value over the path.
        sigma_min_time_s: When it is reached [s].
        condition_max: Largest condition number over the path.
        condition_max_time_s: When it is reached [s].
        slowdown_condition: Start of the slow-down band.
        halt_condition: Condition number at which a controller halts.
        first_slowdown_time_s: First time in the slow-down band or beyond, or None.
        first_halt_time_s: First time at or beyond the halt threshold, or None.
        condition_number: Condition number at each sample, (N + 1,).
        smallest_singular_value: Smallest singular value at each sample, (N + 1,).
    """

    sigma_min: float
    sigma_min_time_s: float
    condition_max: float
    condition_max_time_s: float
    slowdown_condition: float
    halt_condition: float
    first_slowdown_time_s: float | None
    first_halt_time_s: float | None
    condition_number: FloatArray
    smallest_singular_value: FloatArray

    @property
    def sigma_at_condition_max(self) -> float:
        """The smallest singular value where the condition number peaks.

        The condition number is the largest singular value over the smallest, so its peak
        need not fall where the smallest singular value is least.
        """
        return float(self.smallest_singular_value[int(np.argmax(self.condition_number))])


def condition_band(slowdown_condition: float, halt_condition: float) -> tuple[float, float]:
    """Validate a slow-down and halt pair of condition numbers.

    Returns:
        ``(slowdown, halt)`` as floats.

    Raises:
        InvalidParameterError: If either is not positive or slow-down exceeds halt.
    """
    slowdown = positive_float("slowdown_condition", slowdown_condition)
    halt = positive_float("halt_condition", halt_condition)
    if slowdown > halt:
        raise InvalidParameterError(
            "slowdown_condition", slowdown, f"at most the halt condition {halt:g}"
        )
    return slowdown, halt


def conditioning(trace: Trace, slowdown: float, halt: float) -> Conditioning:
    """The Jacobian's conditioning along a trace, against a slow-down and a halt band.

    Args:
        trace: The trace.
        slowdown: Condition number where the slow-down band starts.
        halt: Condition number where a controller halts.

    Returns:
        The smallest singular value, the largest condition number, the first crossings.
    """
    sigma = trace.task_singular_values[:, -1]
    condition = trace.task_condition_number
    t = trace.t_s

    def first(mask: npt.NDArray[np.bool_]) -> float | None:
        hits = np.flatnonzero(mask)
        return float(t[hits[0]]) if hits.size else None

    k_sigma, k_condition = int(np.argmin(sigma)), int(np.argmax(condition))
    return Conditioning(
        sigma_min=float(sigma[k_sigma]),
        sigma_min_time_s=float(t[k_sigma]),
        condition_max=float(condition[k_condition]),
        condition_max_time_s=float(t[k_condition]),
        slowdown_condition=slowdown,
        halt_condition=halt,
        first_slowdown_time_s=first(condition >= slowdown),
        first_halt_time_s=first(condition >= halt),
        condition_number=condition,
        smallest_singular_value=sigma,
    )
