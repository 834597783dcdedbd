"""Fixtures that load the model and trace the seed's circle once per session."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp


@pytest.fixture(scope="session")
def model() -> pp.PenModel:
    return pp.load_model()


@pytest.fixture(scope="session")
def seed_trace(model: pp.PenModel) -> pp.Trace:
    return pp.trace_circle(model, pp.CircleSpec(radius_m=0.1, period_s=5.0, steps=1000))


@pytest.fixture(scope="session")
def seed_profile(model: pp.PenModel, seed_trace: pp.Trace) -> pp.TorqueProfile:
    return pp.torque_profile(model, seed_trace, pp.Wrench([-5.0, 0.0, 0.0]))


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)


def random_configuration(model: pp.PenModel, rng: np.random.Generator) -> np.ndarray:
    """A random full configuration inside the joint limits, locked joints at their values."""
    q = rng.uniform(model.lower_limits_rad, model.upper_limits_rad)
    for name, value in model.locked_joints:
        q[pp.JOINT_NAMES.index(name)] = value
    return q
