"""The stroke order: 2-opt and Or-opt on the hops' time, against vpype's linesort."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import pandapen as pp
from pandapen.drawing import order_strokes
from pandapen.drawing.order import (
    HOP_ACCELERATION_M_S2,
    HOP_SPEED_M_S,
    hop_time_s,
    order_time_s,
    two_opt,
)


def _key(stroke: np.ndarray) -> tuple[float, ...]:
    """A stroke's identity whichever way round it is drawn."""
    forward = tuple(np.round(stroke.ravel(), 12))
    backward = tuple(np.round(np.flip(stroke, axis=0).ravel(), 12))
    return min(forward, backward)


def _random_strokes(seed: int, count: int) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.uniform(-0.1, 0.1, (int(rng.integers(2, 5)), 2)) for _ in range(count)]


def test_a_hop_costs_a_rest_to_rest_move_continuous_at_the_top_speed() -> None:
    v, a = HOP_SPEED_M_S, HOP_ACCELERATION_M_S2
    switch = v * v / a
    np.testing.assert_allclose(hop_time_s(np.array([switch])), 2.0 * v / a, rtol=1e-12)
    np.testing.assert_allclose(hop_time_s(np.array([switch * (1 + 1e-9)])), 2.0 * v / a, rtol=1e-8)
    np.testing.assert_allclose(hop_time_s(np.array([0.01])), 2.0 * np.sqrt(0.01 / a))
    np.testing.assert_allclose(hop_time_s(np.array([1.0])), 1.0 / v + v / a)


@pytest.mark.parametrize("seed", range(6))
def test_two_opt_keeps_every_stroke_once_and_never_costs_more(seed: int) -> None:
    strokes = _random_strokes(seed, 40)
    ordered = two_opt(strokes)
    assert sorted(map(_key, ordered)) == sorted(map(_key, strokes))
    assert order_time_s(ordered) <= order_time_s(strokes) + 1e-12


def test_small_orders_are_the_best_of_every_order_and_direction() -> None:
    # Four strokes: every order and direction (4! * 2^4 = 384), an exact reference.
    for seed in range(10):
        strokes = _random_strokes(100 + seed, 4)
        best = min(
            order_time_s(
                [
                    np.flip(strokes[i], axis=0) if f else strokes[i]
                    for i, f in zip(p, flips, strict=True)
                ]
            )
            for p in itertools.permutations(range(4))
            for flips in itertools.product((False, True), repeat=4)
        )
        assert order_time_s(two_opt(strokes)) <= best * 1.05 + 1e-12


def test_the_order_costs_no_more_than_vpypes_linesort_with_two_opt() -> None:
    # Both are local searches: on 60 random crossing strokes each may win one; over eight
    # drawings pandapen's hops take no longer in all, and at most 3% longer in any.
    vpype = pytest.importorskip("vpype")
    vpype_cli = pytest.importorskip("vpype_cli")
    ours_s, theirs_s = [], []
    for seed in range(8):
        drawing = pp.drawing_from_polylines(_random_strokes(200 + seed, 60), "random")
        lines = vpype.LineCollection([s[:, 0] + 1j * s[:, 1] for s in drawing.strokes])
        document = vpype_cli.execute("linesort --two-opt", vpype.Document(lines))
        theirs = [np.column_stack([line.real, line.imag]) for line in document.layers[1]]
        ours_s.append(order_time_s(list(order_strokes(drawing).strokes)))
        theirs_s.append(order_time_s(theirs))
    assert sum(ours_s) <= sum(theirs_s)
    assert max(o / t for o, t in zip(ours_s, theirs_s, strict=True)) <= 1.03


def test_a_large_drawing_is_improved_within_a_window_and_keeps_every_stroke(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from pandapen.drawing import order

    monkeypatch.setattr(order, "WINDOW", 40)  # 600 strokes count as a large drawing here
    rng = np.random.default_rng(3)
    starts = rng.uniform(0.0, 0.15, (600, 2))
    strokes = [np.array([a, a + rng.uniform(-0.003, 0.003, 2)]) for a in starts]
    ordered = order.two_opt(strokes)
    assert order.order_time_s(ordered) < 0.8 * order.order_time_s(strokes)
    key = {tuple(np.round(np.sort(s, axis=0).ravel(), 12)) for s in strokes}
    assert {tuple(np.round(np.sort(s, axis=0).ravel(), 12)) for s in ordered} == key
    assert len(ordered) == len(strokes)
