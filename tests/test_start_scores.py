"""How starts rank: inside the limits, then below the halt band, then margins and rest."""

from __future__ import annotations

from pandapen.planning.start_scores import StartScore


def score(margin: float, speed: float, condition: float, distance: float = 0.0) -> StartScore:
    return StartScore(margin, "q1", speed, condition, distance)


def test_a_start_beyond_the_halt_band_never_wins_over_one_below_it() -> None:
    halt = 100.0
    below = score(0.05, 0.9, 90.0)  # a thin margin, fast, near the band: still below it
    beyond = score(0.8, 0.1, 120.0)  # wide margins, beyond the band
    outside = score(-0.1, 0.1, 10.0)  # beyond a position limit
    ranked = sorted([beyond, outside, below], key=lambda s: s.key(halt), reverse=True)
    assert ranked == [below, beyond, outside]


def test_among_alike_margins_the_start_nearer_the_rest_pose_wins() -> None:
    near, far = score(0.4, 0.2, 10.0, distance=0.5), score(0.42, 0.2, 10.0, distance=2.5)
    assert near.key(100.0) > far.key(100.0)
    wide, narrow = score(0.5, 0.2, 10.0, distance=2.0), score(0.05, 0.2, 10.0, distance=0.0)
    assert wide.key(100.0) > narrow.key(100.0)  # but a much wider margin wins from afar
