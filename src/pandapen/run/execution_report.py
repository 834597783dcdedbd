"""How an executed drawing compares with its plan: deviations, lag, where the arm ended.

The robot records, at each control cycle, the joints it measured and the joints it was
commanded (``execution.ExecutionRecord``). Against the planned samples (one per cycle at
the robot's rate) that gives: how far the command strayed from the plan at the same
instant and from the plan's path whatever the timing, how far behind the command the arm
followed (the delay that best aligns the two) and what error is left once aligned, and
how far from the plan's end the arm settled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.errors import InvalidParameterError
from pandapen.robot.model import PenModel

__all__ = [
    "ExecutionComparison",
    "PenDepth",
    "best_lag",
    "compare_execution",
    "path_deviation",
    "pen_depth",
]

MAX_LAG_SAMPLES = 400
"""The longest delay searched between command and measurement [samples]."""
PATH_WINDOW = 500
"""A commanded sample is matched within this many planned samples of its own [samples]."""


@dataclass(frozen=True)
class ExecutionComparison:
    """An execution against its plan; every deviation is the largest over the joints.

    Attributes:
        cycles: Control cycles recorded.
        planned_samples: Samples planned.
        commanded_deviation_rad: Command against the plan at the same instant [rad].
        commanded_path_deviation_rad: Command against the plan's path, whatever the
            timing along it [rad].
        measured_deviation_rad: Measured against commanded, at the same instant [rad].
        lag_s: The delay that best aligns measured with commanded [s].
        aligned_deviation_rad: Measured against commanded once aligned [rad].
        final_deviation_rad: Where the arm settled against the plan's end [rad].
    """

    cycles: int
    planned_samples: int
    commanded_deviation_rad: float
    commanded_path_deviation_rad: float
    measured_deviation_rad: float
    lag_s: float
    aligned_deviation_rad: float
    final_deviation_rad: float


def compare_execution(
    planned_q_rad: FloatArray,
    measured_q_rad: FloatArray,
    commanded_q_rad: FloatArray,
    final_q_rad: FloatArray,
    dt_s: float,
) -> ExecutionComparison:
    """Compare a recorded execution with its plan.

    Args:
        planned_q_rad: The planned joints, one row per control cycle, (N, 7) [rad].
        measured_q_rad: The measured joints, (M, 7) [rad].
        commanded_q_rad: The commanded joints, (M, 7) [rad].
        final_q_rad: The joints once the arm settled after the end, (7,) [rad].
        dt_s: The control period [s].

    Returns:
        The comparison.

    Raises:
        InvalidParameterError: If the arrays do not have seven columns, the recording is
            empty, or the measured and commanded rows differ in number.
    """
    planned, measured, commanded = (
        np.asarray(a, dtype=np.float64) for a in (planned_q_rad, measured_q_rad, commanded_q_rad)
    )
    for name, array in (("planned", planned), ("measured", measured), ("commanded", commanded)):
        if array.ndim != 2 or array.shape[1] != 7 or len(array) == 0:
            raise InvalidParameterError(
                f"{name}_q_rad", f"shape {array.shape}", "(rows >= 1, 7) [rad]"
            )
    if measured.shape != commanded.shape:
        raise InvalidParameterError(
            "commanded_q_rad", f"shape {commanded.shape}", f"the measured shape {measured.shape}"
        )
    count = min(len(measured), len(planned))
    lag_s, aligned = best_lag(measured[:count], commanded[:count], dt_s)
    final = np.asarray(final_q_rad, dtype=np.float64)
    return ExecutionComparison(
        cycles=len(measured),
        planned_samples=len(planned),
        commanded_deviation_rad=float(np.abs(commanded[:count] - planned[:count]).max()),
        commanded_path_deviation_rad=path_deviation(commanded, planned),
        measured_deviation_rad=float(np.abs(measured[:count] - planned[:count]).max()),
        lag_s=lag_s,
        aligned_deviation_rad=aligned,
        final_deviation_rad=float(np.abs(final - planned[-1]).max()),
    )


@dataclass(frozen=True)
class PenDepth:
    """How far the measured pen tip went beyond the planned one, into the board.

    Attributes:
        median_m: Median over the samples where the pen presses fully [m]; negative:
            short of the board.
        largest_m: The largest [m].
        samples: How many samples were compared.
    """

    median_m: float
    largest_m: float
    samples: int


def pen_depth(
    model: PenModel,
    planned_q_rad: FloatArray,
    measured_q_rad: FloatArray,
    contact: FloatArray,
    normal_in_world: FloatArray,
    lag_samples: int,
    stride: int = 5,
) -> PenDepth | None:
    """The measured pen tip against the planned one along the board's normal, drawing.

    Measured sample k + lag is compared with planned sample k (the lag from
    ``best_lag``), at every ``stride``-th sample where ``contact`` is 1; the depth is the
    tip's displacement into the board (against the normal, which points at the robot).

    Args:
        model: The model of the arm and pen (its full seven joints).
        planned_q_rad: The planned joints, (N, 7) [rad].
        measured_q_rad: The measured joints, (M, 7) [rad].
        contact: The share of the pen's force at each planned sample, (N,).
        normal_in_world: The board's normal, towards the robot.
        lag_samples: How many samples the measurement is behind the plan.
        stride: Every how many samples to compare.

    Returns:
        The depth, or None when no sample presses fully within the recording.
    """
    normal = np.asarray(normal_in_world, dtype=np.float64)
    normal = normal / np.linalg.norm(normal)
    last = len(measured_q_rad) - 1 - lag_samples
    pressing = np.flatnonzero(np.asarray(contact)[: max(last + 1, 0)] >= 1.0)[::stride]
    if pressing.size == 0:
        return None
    depth = np.array(
        [
            -normal
            @ (
                model.pen_tip_pose(measured_q_rad[k + lag_samples])[0]
                - model.pen_tip_pose(planned_q_rad[k])[0]
            )
            for k in pressing
        ]
    )
    return PenDepth(float(np.median(depth)), float(depth.max()), int(depth.size))


def best_lag(measured: FloatArray, commanded: FloatArray, dt_s: float) -> tuple[float, float]:
    """The delay that best aligns ``measured`` with ``commanded``, and the error left.

    Args:
        measured: Measured rows, (M, n).
        commanded: Commanded rows, (M, n).
        dt_s: Time between rows [s].

    Returns:
        ``(lag [s], largest error once shifted)``: the shift of at most
        ``MAX_LAG_SAMPLES`` rows (and half the rows) with the smallest largest error.
    """
    best = (0.0, float(np.abs(measured - commanded).max()))
    for shift in range(1, min(MAX_LAG_SAMPLES, len(measured) // 2)):
        error = float(np.abs(measured[shift:] - commanded[:-shift]).max())
        if error < best[1]:
            best = (shift * dt_s, error)
    return best


def path_deviation(commanded: FloatArray, planned: FloatArray, stride: int = 5) -> float:
    """The largest distance of a commanded row from the planned path [rad].

    Every ``stride``-th commanded row is compared with its nearest planned row within
    ``PATH_WINDOW`` rows of its own, whatever the timing along the path.
    """
    worst = 0.0
    last = len(planned) - 1
    for i in range(0, len(commanded), stride):
        centre = min(i, last)
        near = planned[max(0, centre - PATH_WINDOW) : centre + PATH_WINDOW + 1]
        worst = max(worst, float(np.abs(near - commanded[i]).max(axis=1).min()))
    return worst
