"""The seven-joint start search: over the pen's roll and the arm's self-motion, margins first."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pandapen as pp
from pandapen.planning import drawing_start as search
from pandapen.planning.start_candidates import ROLLS_RAD, start_candidates

LOGO = Path(__file__).resolve().parents[1] / "examples" / "svg" / "logo.svg"


@pytest.mark.parametrize(
    ("where", "origin", "normal", "up"),
    [
        ("a whiteboard at x = 0.7 m, centred at z = 0.6 m", (0.7, 0, 0.6), (-1, 0, 0), (0, 0, 1)),
        ("a desk tilted 45 degrees", (0.5, 0, 0.3), (-1, 0, 1), (1, 0, 1)),
        ("a board beside the robot", (0.3, 0.45, 0.45), (0, -1, 0), (0, 0, 1)),
    ],
)
def test_where_people_put_boards_a_0_2_m_logo_draws_by_default(
    where: str, origin: tuple[float, ...], normal: tuple[float, ...], up: tuple[float, ...]
) -> None:
    board = pp.Board(origin, normal, up)
    plan = pp.plan_drawing(pp.svg_drawing(LOGO, width_m=0.2), board)
    assert plan.feasible, f"{where}: {plan.first_failure}"
    assert plan.start is not None
    assert "all seven joints" in plan.start.reason
    assert plan.trace.max_position_error_m < 1e-9
    # The same boards planned the seed's way (joint 3 locked, roll held) for comparison:
    # the seven-joint plan keeps a margin to the position limits.
    q = plan.trace.q_rad
    model = plan.model
    margin = np.minimum(q - model.lower_limits_rad, model.upper_limits_rad - q).min()
    assert margin > 0.05


def test_a_board_no_arm_pose_reaches_is_refused_saying_where_it_stops() -> None:
    # A wall low and close: the pen held level at z = 0.4 m, 0.55 m ahead, is at the edge of
    # the arm's workspace (q5 at its limit).
    board = pp.Board((0.55, 0, 0.5), (-1, 0, 0), (0, 0, 1))
    with pytest.raises(pp.InfeasibleError, match=r"stops at \(u, v\) = \(-?\d+, -\d+\) mm"):
        pp.plan_drawing(pp.svg_drawing(LOGO, width_m=0.2), board)


@pytest.fixture(scope="module")
def screening() -> tuple[Any, ...]:
    """The start search's screening of a 16-character text: its arguments, every start."""
    from pandapen.path.drawing_path import geometric_path, segments

    model = pp.load_model(locked_joints={})
    board, timing = pp.Board(), pp.StrokeTiming(law="optimal")
    drawing = pp.text_drawing("Sphinx of quartz", height_m=0.03)
    pieces = segments(board, drawing, timing)
    coarse = geometric_path(board, drawing, timing, 0.0, search.COARSE_STEP_M, pieces)
    rest = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])
    candidates = start_candidates(model, board, coarse, ROLLS_RAD, rest, 0)
    return (model, coarse, candidates, pieces, timing, rest, 100.0)


def test_screening_that_stops_at_a_joint_bound_keeps_the_same_best_starts(
    screening: tuple[Any, ...],
) -> None:
    model, coarse, candidates, pieces, timing, rest, halt = screening
    args = (model, coarse, candidates, pieces, timing, rest, halt)
    stopped, _, held = search._screen(*args, stop_early=True)
    whole, _, _ = search._screen(*args, stop_early=False)
    assert held  # some starts run into a joint's bound, and are not followed further
    best = sorted(whole, key=lambda item: item[0], reverse=True)[: search.CONFIRMED]
    kept = sorted(stopped, key=lambda item: item[0], reverse=True)[: search.CONFIRMED]
    assert [item[0] for item in kept] == [item[0] for item in best]
    for (_, q_kept, _), (_, q_best, _) in zip(kept, best, strict=True):
        np.testing.assert_array_equal(q_kept, q_best)


def test_screening_in_batches_scores_every_start_as_screening_them_at_once(
    screening: tuple[Any, ...], monkeypatch: pytest.MonkeyPatch
) -> None:
    # A long drawing's candidates are followed a batch at a time (their traces let go in
    # between): each start's outcome is its own, whatever batch it is followed in.
    model, coarse, candidates, pieces, timing, rest, halt = screening
    args = (model, coarse, candidates, pieces, timing, rest, halt)
    at_once, furthest, held = search._screen(*args, stop_early=True)
    three = 3 * coarse.samples * search.TRACE_BYTES_PER_SAMPLE
    monkeypatch.setattr(search, "SCREEN_BYTES", three)  # three starts per batch
    batched, furthest_batched, held_batched = search._screen(*args, stop_early=True)
    assert len(candidates) > 3
    # The same starts scored alike (a batch's own arithmetic differs by rounding only).
    assert [key[:2] for key, _, _ in batched] == [key[:2] for key, _, _ in at_once]
    np.testing.assert_allclose([key[2] for key, _, _ in batched],
                               [key[2] for key, _, _ in at_once], rtol=1e-9)  # fmt: skip
    for (_, q_batched, _), (_, q, _) in zip(batched, at_once, strict=True):
        np.testing.assert_array_equal(q_batched, q)
    assert [q.tolist() for q, _ in held_batched] == [q.tolist() for q, _ in held]
    assert str(furthest_batched) == str(furthest)
    assert furthest is not None
    # Returned as a value, a failure holds no frames (they would hold its batch's arrays).
    assert furthest.__traceback__ is None


def test_a_screening_trace_stops_early_with_the_whole_trace_s_outcome(
    screening: tuple[Any, ...],
) -> None:
    model, coarse, candidates = screening[:3]
    outcomes = {"traced": 0, "failed alike": 0, "held": 0}
    for q, _ in candidates:
        whole = search._trace(model, coarse, q, correct=False)
        early = search._trace(model, coarse, q, correct=False, stop_early=True)
        if isinstance(early, pp.BoundHeldError):
            outcomes["held"] += 1
            assert early.joints
            assert all(name in pp.JOINT_NAMES for name in early.joints)
            if isinstance(whole, pp.Trace):  # it got through, but at a joint's bound
                gap = np.minimum(whole.q_rad - model.lower_limits_rad,
                                 model.upper_limits_rad - whole.q_rad)  # fmt: skip
                assert gap.min() < 0.05
        elif isinstance(whole, pp.Trace):
            assert isinstance(early, pp.Trace)
            np.testing.assert_array_equal(early.q_rad, whole.q_rad)
            outcomes["traced"] += 1
        else:  # the same error, raised where the pen left the path
            assert type(early) is type(whole)
            assert str(early) == str(whole)
            outcomes["failed alike"] += 1
    assert all(count > 0 for count in outcomes.values()), outcomes


@pytest.mark.parametrize(("correct", "stop_early"), [(False, True), (False, False), (True, False)])
def test_all_starts_followed_at_once_give_each_start_s_own_trace(
    screening: tuple[Any, ...], correct: bool, stop_early: bool
) -> None:
    # The batched traces against each start followed alone (a batch of one takes the
    # scalar SNS step and Cholesky solve): the same outcome, the same error message,
    # joints within 1e-10 rad. Corrected (the confirmation's), a dozen of the starts.
    model, coarse, candidates = screening[:3]
    starts = [q for q, _ in candidates][: 12 if correct else None]
    together = search._traces(model, coarse, starts, correct=correct, stop_early=stop_early)
    kinds = set()
    near_singular = 0
    for q, batched in zip(starts, together, strict=True):
        alone = search._trace(model, coarse, q, correct=correct, stop_early=stop_early)
        assert type(batched) is type(alone)
        kinds.add(type(alone).__name__)
        if isinstance(alone, pp.Trace):
            assert isinstance(batched, pp.Trace)
            np.testing.assert_allclose(batched.q_rad, alone.q_rad, rtol=0, atol=1e-10)
            np.testing.assert_allclose(
                batched.position_error_m, alone.position_error_m, rtol=0, atol=1e-10
            )
        elif str(batched).split(":")[0] != str(alone).split(":")[0]:
            # Both fail, at different samples: only where the pen leaves the path near a
            # singular configuration, where the scalar Cholesky and the batched numpy
            # least-squares corrections (equal to 1e-16 elsewhere) may go either way.
            for failure in (alone, batched):
                assert "runs into a singular configuration" in str(failure), failure
                assert float(str(failure).split("condition number is ")[1].split(":")[0]) > 17
            near_singular += 1
    assert near_singular <= 1, near_singular
    assert "Trace" in kinds
    assert len(kinds) >= 2, kinds


GEAR = LOGO.parent / "gear.svg"


def test_a_drawing_no_joint3_sampled_start_holds_is_searched_with_every_joint_free() -> None:
    # The 80 mm gear on a 45 degree desk: every start the joint-3 sweep finds runs into
    # the condition number's halt band near the board's centre (joints 1 and 3 nearly in
    # line); starts solved with all seven joints from random guesses draw it at about 11.
    board = pp.Board((0.55, 0.0, 0.3), (-1, 0, 1), (1, 0, 1))
    drawing = pp.svg_drawing(GEAR, width_m=0.08, fills="outline")  # the gear's outline
    model = pp.load_model(locked_joints={})
    timing = pp.StrokeTiming()
    from pandapen.path.drawing_path import geometric_path, segments

    coarse = geometric_path(board, drawing, timing, 0.0, search.COARSE_STEP_M,
                            segments(board, drawing, timing))  # fmt: skip
    swept = start_candidates(model, board, coarse, ROLLS_RAD, None, 0)
    found = search.search_drawing_start(
        model, board, drawing, timing, rest_rad=None, halt_condition=100.0
    )
    assert found.feasible
    assert found.choice.condition_max < 40.0
    assert not any(np.abs(found.q_rad - q).max() < 1e-3 for q, _ in swept)  # a wider one
    assert found.choice.candidates > len(swept)
