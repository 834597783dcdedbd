"""The push felt from the joint torques: the seed's statics read backwards."""

from __future__ import annotations

import numpy as np

import pandapen as pp
from conftest import random_configuration
from pandapen.touch import PushEstimator


def test_the_push_is_recovered_from_the_seeds_torques(rng: np.random.Generator) -> None:
    model = pp.load_model(0.1, 0.2, {}, robot="fr3")
    estimator = PushEstimator(model)
    for _ in range(20):
        q = random_configuration(model, rng)
        force = rng.uniform(-10.0, 10.0, 3)
        # tau = g(q) - J^T F (the seed's statics, pandapen's quasi_static_torques).
        tau, _, _ = pp.quasi_static_torques(model, q, pp.Wrench(force))
        np.testing.assert_allclose(estimator.force_in_world(q, tau), force, atol=1e-8)


def test_gravity_alone_is_no_push(rng: np.random.Generator) -> None:
    model = pp.load_model(0.1, 0.0, {})
    q = random_configuration(model, rng)
    tau, gravity, _ = pp.quasi_static_torques(model, q, pp.Wrench([0.0, 0.0, 0.0]))
    np.testing.assert_allclose(tau, gravity, atol=1e-12)
    np.testing.assert_allclose(PushEstimator(model).force_in_world(q, tau), 0.0, atol=1e-9)
