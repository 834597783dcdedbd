"""An execution against its plan: deviations, the lag and the end, on signals built to know them."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp
from pandapen.run.execution_report import best_lag, compare_execution, path_deviation

DT = 1e-3


def planned(samples: int = 3000) -> np.ndarray:
    t = np.arange(samples) * DT
    return np.column_stack([0.3 * np.sin(2.0 * t + j) for j in range(7)])


def test_a_delayed_copy_gives_its_delay_and_no_error_once_aligned() -> None:
    command = planned()
    delay = 13
    measured = np.vstack([np.repeat(command[:1], delay, axis=0), command[:-delay]])
    lag_s, aligned = best_lag(measured, command, DT)
    assert lag_s == pytest.approx(delay * DT, abs=1e-12)
    assert aligned == 0.0
    # Unaligned, the error is the motion during the delay: at most 0.6 rad/s x 13 ms.
    assert np.abs(measured - command).max() <= 0.6 * delay * DT + 1e-12


def test_a_command_slower_along_the_same_path_is_on_the_path() -> None:
    plan = planned()
    # At 80% of the speed along the plan (at most 200 samples behind, inside the
    # 500-sample window): off in time, on the path.
    slow = plan[np.arange(1000) * 4 // 5]
    assert np.abs(slow - plan[: len(slow)]).max() > 0.1
    assert path_deviation(slow, plan, stride=1) == 0.0


def test_a_command_beside_the_path_is_as_far_as_it_is_beside() -> None:
    # A straight path along q1; the command 0.01 rad beside it in q2, slower.
    plan = np.zeros((3000, 7))
    plan[:, 0] = np.linspace(0.0, 1.0, 3000)
    command = plan[np.arange(1000) * 4 // 5].copy()
    command[:, 1] += 0.01
    np.testing.assert_allclose(path_deviation(command, plan, stride=1), 0.01, rtol=1e-12)


def test_the_comparison_collects_each_figure() -> None:
    plan = planned()
    command = plan + 1e-4
    measured = np.vstack([np.repeat(command[:1], 5, axis=0), command[:-5]])
    result = compare_execution(plan, measured, command, plan[-1] + 2e-3, DT)
    assert (result.cycles, result.planned_samples) == (3000, 3000)
    np.testing.assert_allclose(result.commanded_deviation_rad, 1e-4, rtol=1e-9)
    assert result.lag_s == pytest.approx(5 * DT)
    assert result.aligned_deviation_rad == 0.0
    np.testing.assert_allclose(result.final_deviation_rad, 2e-3, rtol=1e-9)


def test_recordings_of_the_wrong_shape_are_refused() -> None:
    plan = planned()
    with pytest.raises(pp.InvalidParameterError, match="measured_q_rad"):
        compare_execution(plan, np.zeros((0, 7)), np.zeros((0, 7)), plan[-1], DT)
    with pytest.raises(pp.InvalidParameterError, match="commanded_q_rad"):
        compare_execution(plan, plan, plan[:10], plan[-1], DT)
