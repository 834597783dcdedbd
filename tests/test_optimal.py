"""The time-optimal law: 1 kHz finite differences within Franka's limits, against TOPP-RA."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp

BOARD = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))  # tilted 45 degrees
# A square (four corners) and a second stroke: travel between them.
DRAWING = pp.drawing_from_polylines(
    [
        [(-0.02, -0.02), (0.02, -0.02), (0.02, 0.02), (-0.02, 0.02), (-0.02, -0.02)],
        [(0.03, -0.02), (0.05, 0.02)],
    ]
)


def plan(speed_factor: float = 0.5, pen_speed: float = 0.05) -> pp.Plan:
    timing = pp.StrokeTiming(
        law="optimal", rate_hz=1000.0, speed_factor=speed_factor, pen_speed_m_s=pen_speed
    )
    return pp.plan_drawing(DRAWING, BOARD, timing)


@pytest.fixture(scope="module")
def optimal() -> pp.Plan:
    return plan()


def test_finite_differences_at_1khz_stay_within_every_limit(optimal: pp.Plan) -> None:
    limits = pp.published_limits()
    q = optimal.trace.q_rad
    # What libfranka sees: rest, the samples 1 ms apart, rest.
    held = np.vstack([q[:1], q, q[-1:]])
    dt = 1e-3
    velocity = np.diff(held, axis=0) / dt
    acceleration = np.diff(velocity, axis=0, prepend=0.0) / dt
    jerk = np.diff(acceleration, axis=0, prepend=0.0) / dt
    assert (np.abs(velocity) <= limits.qd_max_rad_s).all()
    assert (np.abs(acceleration) <= limits.qdd_max_rad_s2).all()
    assert (np.abs(jerk) <= limits.jerk_max_rad_s3).all()
    torque = optimal.feasibility.torques
    assert torque is not None
    rate = np.abs(np.diff(torque.full_dynamics_Nm, axis=0)) / dt
    assert rate.max() <= 1000.0
    assert optimal.feasibility.feasible, optimal.feasibility.first_failure
    assert optimal.path.pen_down[np.linalg.norm(optimal.path.velocity_in_world, axis=1) > 0].any()


def test_the_pen_stops_at_the_corners_and_keeps_its_speed_cap(optimal: pp.Plan) -> None:
    path = optimal.path
    speed = np.linalg.norm(np.diff(optimal.trace.pen_tip_in_world, axis=0), axis=1) / 1e-3
    assert speed[path.pen_down[1:]].max() <= 0.05 * 1.001
    uv, _ = BOARD.to_board(optimal.trace.pen_tip_in_world)
    for corner in [(0.02, -0.02), (0.02, 0.02), (-0.02, 0.02)]:
        nearest = np.linalg.norm(uv - corner, axis=1).argmin()
        assert speed[min(nearest, len(speed) - 1)] < 1e-3


def test_the_duration_is_toppras_within_a_few_percent_and_beats_constant_speed(
    optimal: pp.Plan,
) -> None:
    timing = optimal.optimal
    assert timing is not None
    assert timing.toppra_duration_s <= timing.stroke_duration_s <= 1.08 * timing.toppra_duration_s
    constant = pp.drawing_path(BOARD, DRAWING, pp.StrokeTiming(rate_hz=1000.0))
    assert optimal.path.duration_s < 0.9 * constant.duration_s


def test_the_speed_factor_scales_the_duration() -> None:
    # A high pen-speed cap: the joint limits decide the time law.
    fast, slow = plan(1.0, 1.0), plan(0.25, 1.0)
    assert fast.timing is not None
    assert slow.timing is not None
    ratio = slow.path.duration_s / fast.path.duration_s
    # Velocity-bound motion scales as 1/k, acceleration-bound as 1/sqrt(k); the dwells and
    # what the torque rate (not scaled by k) binds through the corners do not scale.
    assert 1.3 < ratio < 4.2
    assert slow.feasibility.feasible


def test_doubling_every_joint_limit_never_makes_a_word_slower() -> None:
    # "qu" at 0.1 m/s: its curves used to be slowed down at k = 1 where a law made to the
    # whole acceleration limit broke the 1 kHz prediction's 90% margin (4.58 s against
    # 4.18 s at k = 0.5); a law is now made to at most LAW_CEILING of the limits.
    word = pp.text_drawing("qu", height_m=0.03)
    durations = []
    for k in (0.5, 1.0):
        timing = pp.StrokeTiming(law="optimal", speed_factor=k, pen_speed_m_s=0.1, rate_hz=1000.0)
        planned = pp.plan_drawing(word, timing=timing)
        assert planned.feasible
        durations.append(planned.path.duration_s)
    assert durations[1] <= durations[0]


def test_a_touch_down_takes_its_band_over_its_speed_and_little_more() -> None:
    # 5 mm at 10 mm/s: 0.5 s. The ramps from and to rest are a fraction of a millimetre;
    # on a grid of whole millimetres they took one each, and the touch-down 0.7 s.
    timing = pp.StrokeTiming(
        law="optimal", rate_hz=1000.0, touch_band_m=0.005, touch_speed_m_s=0.01
    )
    planned = pp.plan_drawing(DRAWING, BOARD, timing)
    from pandapen.path.drawing_path import segments

    assert planned.optimal is not None
    assert planned.timing is not None
    pieces = segments(BOARD, DRAWING, planned.timing)
    touches = [law for piece, law in zip(pieces, planned.optimal.laws, strict=True) if piece.touch]
    assert len(touches) == len(DRAWING.strokes)
    for law in touches:
        assert 0.5 <= (len(law.s_m) - 1) / 1000.0 <= 0.53
        assert law.rate_m_s.max() <= 0.01 + 1e-9


def test_the_optimal_circle_is_faster_than_smooth_and_within_the_limits_at_1khz() -> None:
    optimal = pp.plan_circle(pp.CircleSpec(timing="optimal"), start="auto")
    trace = optimal.trace
    assert trace.path.dt_s == pytest.approx(1e-3)
    assert trace.circle.spec.period_s == pytest.approx(trace.path.duration_s)
    assert trace.max_position_error_m < 1e-9
    report = optimal.feasibility
    assert report.feasible, report.first_failure
    # At k = 0.5 the law uses at most half of each velocity limit, and reaches it somewhere.
    use = max(u.qd_peak_rad_s / u.qd_limit_rad_s for u in report.joints)
    assert 0.4 < use <= 0.5 + 1e-3
    # The same start with the smooth 5 s law is slower (and its peak speed far lower).
    assert trace.path.duration_s < 5.0


def test_a_move_on_a_ruckig_profile_boundary_is_planned_anyway() -> None:
    # ruckig 0.19 raises (rather than returns a code) for this 10 mm lift at the pen-up
    # caps: a 64-character text at --speed-factor 1 met it. The move is planned off the
    # boundary, within the limits, ending where it must.
    from ruckig import InputParameter, Ruckig, RuckigError, Trajectory

    from pandapen.timing.travel import rest_to_rest_1d

    length, speed, acceleration, jerk = 0.01000000000000001, 0.5, 2.0, 40.0
    request = InputParameter(1)
    request.current_position, request.target_position = [0.0], [length]
    request.max_velocity, request.max_acceleration, request.max_jerk = (
        [speed],
        [acceleration],
        [jerk],
    )
    with pytest.raises(RuckigError):  # the boundary itself (fixed upstream, this test says)
        Ruckig(1).calculate(request, Trajectory(1))
    trajectory = rest_to_rest_1d(length, speed, acceleration, jerk)
    t = np.linspace(0.0, trajectory.duration, 2001)
    states = np.array([np.ravel(trajectory.at_time(float(time))) for time in t])
    assert states[-1, 0] == pytest.approx(length, abs=1e-12)
    assert np.abs(states[:, 1]).max() <= speed * (1 + 1e-9)
    assert np.abs(states[:, 2]).max() <= acceleration * (1 + 1e-9)
    assert trajectory.duration == pytest.approx(0.2, rel=1e-4)


def test_the_ink_stays_within_the_corner_tolerance_of_the_drawing() -> None:
    # Text: many gentle corners rounded, the ink within 0.05 mm of its polylines.
    text = pp.text_drawing("as", height_m=0.03)
    timing = pp.StrokeTiming(law="optimal", rate_hz=1000.0)
    plan = pp.plan_drawing(text, BOARD, timing, from_rad=None)
    assert plan.feasible, plan.first_failure
    uv, _ = BOARD.to_board(plan.trace.pen_tip_in_world[plan.path.pen_down])
    a = np.concatenate([s[:-1] for s in text.strokes])
    b = np.concatenate([s[1:] for s in text.strokes])
    d = b - a
    t = np.clip(np.einsum("kij,ij->ki", uv[:, None] - a[None], d) / (d * d).sum(1), 0.0, 1.0)
    distance = np.linalg.norm(uv[:, None] - (a[None] + t[..., None] * d[None]), axis=2).min(1)
    assert distance.max() <= timing.corner_tolerance_m + 1e-6
    # Fewer stops than corners: rounded ones are passed at speed.
    speed = np.linalg.norm(plan.path.velocity_in_world, axis=1)
    stops = np.flatnonzero((speed[1:-1] < 1e-9) & plan.path.pen_down[1:-1])
    corners = sum(len(s) - 2 for s in text.strokes)
    piece = plan.path.piece
    assert piece is not None
    assert len(np.unique(piece[stops + 1])) < corners


def test_the_prediction_finds_the_breaks_of_a_law_played_too_fast(optimal: pp.Plan) -> None:
    from pandapen.path.drawing_path import SegmentLaw, segments
    from pandapen.timing.optimal import GRID_STEP_M
    from pandapen.timing.prediction import predicted_breaks

    assert optimal.optimal is not None
    assert optimal.timing is not None
    assert optimal.optimal.q_grid_rad is not None
    pieces = segments(BOARD, DRAWING, optimal.timing)
    grids = [p.grid(GRID_STEP_M) for p in pieces]
    laws = optimal.optimal.laws
    wrench = np.concatenate([5.0 * BOARD.normal_in_world, np.zeros(3)])
    q = optimal.optimal.q_grid_rad
    assert predicted_breaks(optimal.model, pieces, grids, q, laws, 1000.0, wrench) == []
    # Every law played three times faster: the same samples 1 ms apart.
    fast = [SegmentLaw(w.s_m[::3], 3.0 * w.rate_m_s[::3], 9.0 * w.acceleration_m_s2[::3])
            for w in laws]  # fmt: skip
    found = predicted_breaks(optimal.model, pieces, grids, q, fast, 1000.0, wrench)
    assert found
    assert all(0.0 <= s <= pieces[b.piece].length_m for b in found for s in b.s_m)


def test_what_binds_sums_to_one_and_is_near_a_limit(optimal: pp.Plan) -> None:
    from pandapen.checks.binding import LIMITS

    binding = optimal.binding
    assert binding is not None
    assert sum(binding.shares) == pytest.approx(1.0, abs=1e-12)
    assert binding.moving_s == pytest.approx(optimal.path.duration_s, rel=0.2)
    assert set(binding.as_dict()) == set(LIMITS)
    # A time-optimal law: on average the binding limit is used by most of its bound.
    assert 0.5 < binding.mean_use <= 1.0 + 1e-6


def test_toppra_loads_without_pyplot_and_pyplot_stays_importable() -> None:
    import subprocess
    import sys

    script = (
        "import sys\n"
        "from pandapen.timing.constraints import toppra_package\n"
        "toppra = toppra_package()\n"
        "assert 'matplotlib.pyplot' not in sys.modules, 'pyplot was imported'\n"
        "assert hasattr(toppra.algorithm, 'TOPPRA')\n"
        "import matplotlib.pyplot as plt\n"
        "assert callable(plt.plot)\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_the_prediction_of_some_pieces_is_the_whole_prediction_kept_to_them(
    optimal: pp.Plan,
) -> None:
    from pandapen.path.drawing_path import SegmentLaw, segments
    from pandapen.timing.optimal import GRID_STEP_M
    from pandapen.timing.prediction import predicted_breaks

    assert optimal.optimal is not None
    assert optimal.optimal.q_grid_rad is not None
    assert optimal.timing is not None
    pieces = segments(BOARD, DRAWING, optimal.timing)
    grids = [p.grid(GRID_STEP_M) for p in pieces]
    wrench = np.concatenate([5.0 * BOARD.normal_in_world, np.zeros(3)])
    fast = [SegmentLaw(w.s_m[::3], 3.0 * w.rate_m_s[::3], 9.0 * w.acceleration_m_s2[::3])
            for w in optimal.optimal.laws]  # fmt: skip
    q = optimal.optimal.q_grid_rad
    every = predicted_breaks(optimal.model, pieces, grids, q, fast, 1000.0, wrench)
    some = sorted({b.piece for b in every})[::2]
    assert some
    kept = predicted_breaks(optimal.model, pieces, grids, q, fast, 1000.0, wrench, only=some)
    assert [b.piece for b in kept] == some
    for b in kept:
        (whole,) = [w for w in every if w.piece == b.piece]
        np.testing.assert_array_equal(b.s_m, whole.s_m)


def test_laws_found_again_with_the_same_scales_time_no_piece_again(optimal: pp.Plan) -> None:
    from pandapen.timing.optimal import optimal_laws

    first = optimal.optimal
    assert first is not None
    q_grid = first.q_grid_rad
    assert q_grid is not None
    assert optimal.timing is not None
    assert first.retimed  # the plan's last call timed some pieces
    q_start = optimal.trace.q_rad[0]
    again = optimal_laws(
        optimal.model, q_start, BOARD, DRAWING, optimal.timing, 0.0, 5.0,
        lambda path: q_grid, list(first.scales), first,
    )  # fmt: skip
    assert again.retimed == ()
    assert all(a is b for a, b in zip(again.laws, first.laws, strict=True))


def test_a_pool_of_two_processes_plans_the_same_drawing_and_moves(
    optimal: pp.Plan, monkeypatch: pytest.MonkeyPatch
) -> None:
    from pandapen.tracking import along

    timing = optimal.timing
    monkeypatch.setattr(along, "POSE_CHUNK", 300)  # the samples' poses in chunks too
    pooled = pp.plan_drawing(DRAWING, BOARD, timing, jobs=2)
    np.testing.assert_array_equal(pooled.path.t_s, optimal.path.t_s)
    np.testing.assert_array_equal(pooled.trace.q_rad, optimal.trace.q_rad)
    assert optimal.approach is not None
    assert optimal.retreat is not None
    assert pooled.approach is not None
    assert pooled.retreat is not None
    np.testing.assert_array_equal(pooled.approach.q_rad, optimal.approach.q_rad)
    np.testing.assert_array_equal(pooled.retreat.q_rad, optimal.retreat.q_rad)
    assert pooled.optimal is not None
    assert optimal.optimal is not None
    assert pooled.optimal.toppra_s == optimal.optimal.toppra_s
