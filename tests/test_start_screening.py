"""A candidate start screened: its trace's margin, speed and conditioning, or no trace."""

from __future__ import annotations

import numpy as np

import pandapen as pp
from pandapen.path.circle import circle_path
from pandapen.planning.start_screening import screen_start
from pandapen.tracking.start import pen_pose_target


def test_the_screened_margin_speed_and_conditioning_are_the_traces_own() -> None:
    model = pp.load_model()  # joint 3 locked at 0, as the seed has it
    position, rotation = pen_pose_target(model)
    path = circle_path(position, pp.CircleSpec(steps=200), rotation)
    start = model.seed_start()
    screened = screen_start(model, path, start)
    assert screened is not None
    trace = pp.trace_circle(model, pp.CircleSpec(steps=200), q_start=start)
    free = list(model.free_indices)
    q = trace.q_rad[:, free]
    gap = np.minimum(q - model.lower_limits_rad[free], model.upper_limits_rad[free] - q)
    np.testing.assert_allclose(screened.margin_rad, gap.min(), atol=1e-9)
    assert screened.margin_joint == pp.JOINT_NAMES[free[int(np.argmin(gap.min(axis=0)))]]
    np.testing.assert_allclose(screened.condition_max, trace.condition_number.max(), rtol=1e-9)
    assert screened.peak_speed_use > 0.0


def test_a_start_the_path_cannot_be_traced_from_screens_to_none() -> None:
    model = pp.load_model()
    position, rotation = pen_pose_target(model)
    path = circle_path(position + np.array([0.0, 0.0, 5.0]), pp.CircleSpec(steps=50), rotation)
    assert screen_start(model, path, model.seed_start()) is None  # 5 m above: out of reach
