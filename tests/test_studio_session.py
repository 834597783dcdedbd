"""The studio without a page: the drawing, the board, the plan, and its preview timeline."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

import pandapen as pp
from pandapen.studio import PHASES, StudioSession, Timeline

pytest.importorskip("vpype")
pytest.importorskip("defusedxml")

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "svg"


@pytest.fixture(scope="module")
def planned() -> Iterator[StudioSession]:
    session = StudioSession("fr3")
    session.set_text("Hi")
    session.set_size(0.03, 0.0)
    verdict = session.make_plan()
    assert verdict.feasible, verdict.headline
    yield session
    session.close()


def test_a_text_plans_feasible_at_the_robots_rate(planned: StudioSession) -> None:
    plan = planned.plan
    assert plan is not None
    assert plan.timing is not None
    assert plan.timing.rate_hz == 1000.0
    assert plan.model.robot == "fr3"


def test_the_timeline_joins_approach_drawing_and_retreat_on_one_clock(
    planned: StudioSession,
) -> None:
    plan = planned.plan
    assert plan is not None
    assert plan.approach is not None
    assert plan.retreat is not None
    timeline = Timeline.from_plan(plan)
    counts = [int(np.count_nonzero(timeline.phase == k)) for k in range(len(PHASES))]
    assert counts == [len(plan.approach.t_s), len(plan.trace.t_s), len(plan.retreat.t_s)]
    assert np.all(np.diff(timeline.t_s) > 0.0)
    expected = (
        plan.approach.t_s[-1] - plan.approach.t_s[0] + plan.trace.t_s[-1] - plan.trace.t_s[0]
        + plan.retreat.t_s[-1] - plan.retreat.t_s[0] + 2e-3
    )  # fmt: skip
    np.testing.assert_allclose(timeline.duration_s, expected, atol=1e-9)
    # The joints are continuous where the pieces meet (each move ends where the next starts).
    jumps = np.abs(np.diff(timeline.q_rad, axis=0)).max()
    assert jumps < 0.01
    # The pen tip of the drawing's part is the trace's own.
    drawing = timeline.phase == 1
    np.testing.assert_allclose(timeline.tip_in_world[drawing], plan.trace.pen_tip_in_world)


def test_the_ink_until_a_time_is_where_the_pen_was_down_by_then(planned: StudioSession) -> None:
    plan = planned.plan
    assert plan is not None
    timeline = Timeline.from_plan(plan)
    first_down = int(np.flatnonzero(timeline.pen_down)[0])
    _, before = timeline.ink_until(first_down - 1)
    assert not before.any()
    tip, down = timeline.ink_until(len(timeline.t_s) - 1)
    assert down.any()
    assert len(tip) <= 4001
    on_board = planned.board.to_board(tip[down])[1]
    np.testing.assert_allclose(on_board, 0.0, atol=1e-4)  # the ink lies on the board


def test_margins_are_the_distance_to_the_nearer_limit(planned: StudioSession) -> None:
    plan = planned.plan
    assert plan is not None
    timeline = Timeline.from_plan(plan)
    k = len(timeline.t_s) // 2
    q = timeline.q_rad[k]
    lower, upper = plan.model.lower_limits_rad, plan.model.upper_limits_rad
    expected = np.array([min(a - b, c - a) for a, b, c in zip(q, lower, upper, strict=True)])
    np.testing.assert_allclose(timeline.margins_rad(k), expected, atol=1e-12)
    assert np.all(timeline.worst_margins_rad() <= timeline.margins_rad(k) + 1e-12)
    assert "drawing" in timeline.describe(k) or "approach" in timeline.describe(k)


def has_plan(session: StudioSession) -> bool:
    return session.plan is not None


def test_moving_the_board_or_changing_the_drawing_drops_the_plan() -> None:
    session = StudioSession("panda")
    try:
        session.set_text("A")
        session.make_plan()
        assert has_plan(session)
        board = session.board
        rotation = board.rotation_in_world
        session.move_board(board.origin_in_world + np.array([0.0, 0.0, 0.02]), rotation)
        assert not has_plan(session)
        np.testing.assert_allclose(session.board.normal_in_world, board.normal_in_world)
        np.testing.assert_allclose(
            session.board.origin_in_world - board.origin_in_world, [0.0, 0.0, 0.02]
        )
        session.make_plan()
        session.set_text("B")
        assert not has_plan(session)
    finally:
        session.close()


def test_an_uploaded_svg_is_drawn_and_its_file_is_the_sessions_own() -> None:
    session = StudioSession()
    folder = None
    try:
        drawing = session.upload_svg("logo.svg", (EXAMPLES / "logo.svg").read_bytes())
        assert len(drawing.strokes) > 0
        path = session.source.svg_path
        assert path is not None
        assert path.name == "upload-1.svg"
        folder = path.parent
        np.testing.assert_allclose(drawing.size_m[1], session.source.height_m, rtol=1e-6)
    finally:
        session.close()
    assert folder is not None
    assert not folder.exists()


def test_a_refused_upload_leaves_the_drawing_as_it_was() -> None:
    session = StudioSession()
    try:
        before = session.drawing
        with pytest.raises(pp.InvalidParameterError):
            session.upload_svg("page.html", b"<html/>")
        assert session.drawing is before
        with pytest.raises(pp.InvalidParameterError):
            session.set_size(2.0, 0.0)
        assert session.drawing is before
    finally:
        session.close()


def test_a_drawing_no_start_can_follow_is_a_verdict_not_an_error() -> None:
    session = StudioSession()
    try:
        far = pp.Board((1.5, 0.0, 0.5), (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0))
        session.use_board(far)
        verdict = session.make_plan()
        assert not verdict.feasible
        assert verdict.headline.startswith("NOT feasible")
        assert verdict.first_failure
    finally:
        session.close()


def test_two_edits_at_once_each_keep_what_the_other_changed(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The page's handlers run at once: a typed height, then a text drawn while the
    # height's drawing is still being made. Each must change what the other left.
    import threading
    import time

    from pandapen.studio.session import DrawingSource

    session = StudioSession()
    made = DrawingSource.drawing

    def slow(source: DrawingSource) -> pp.Drawing:
        time.sleep(0.2)
        return made(source)

    monkeypatch.setattr(DrawingSource, "drawing", slow)
    resize = threading.Thread(target=session.set_size, args=(0.03, 0.0))
    resize.start()
    time.sleep(0.05)
    retext = threading.Thread(target=session.set_text, args=("Hi",))
    retext.start()
    resize.join()
    retext.join()
    assert session.source.text == "Hi"
    assert session.source.height_m == pytest.approx(0.03)
