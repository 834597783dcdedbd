"""A probe's motions: planned, checked, straight down the normal at the probe's speed."""

from __future__ import annotations

import numpy as np
import pytest

import pandapen as pp
from pandapen.planning.approach import READY_POSE_RAD
from pandapen.touch import ProbeSettings, probe_path, probe_points


@pytest.fixture(scope="module")
def fr3() -> pp.PenModel:
    return pp.load_model(0.1, 0.0, {}, robot="fr3")


def test_every_probe_of_the_seed_board_is_planned_and_checked(fr3: pp.PenModel) -> None:
    guess, settings = pp.Board(), ProbeSettings()
    q = np.asarray(READY_POSE_RAD)
    for along in probe_points(guess, (0.15, 0.1), settings.count):
        path = probe_path(fr3, guess, (float(along[0]), float(along[1])), q, settings,
                          seed_rad=np.asarray(READY_POSE_RAD))  # fmt: skip
        assert path.feasible, path.first_failure
        # The move starts where the arm was and ends where the descent starts.
        np.testing.assert_allclose(path.move.q_rad[0], q, atol=1e-12)
        np.testing.assert_allclose(path.move.q_rad[-1], path.descent_q_rad[0], atol=1e-12)
        # The descent: from the hover height to the band beyond the guess, on the normal
        # through the point, the pen along the normal, never faster than the probe speed.
        tips = fr3.pen_tip_positions(path.descent_q_rad)
        uv, height = guess.to_board(tips)
        np.testing.assert_allclose(uv, np.broadcast_to(along, uv.shape), atol=1e-6)
        np.testing.assert_allclose(height[[0, -1]], [settings.hover_m, -settings.band_m],
                                   atol=1e-6)  # fmt: skip
        speed = np.linalg.norm(np.diff(tips, axis=0), axis=1) * 1000.0
        assert speed.max() <= settings.speed_m_s * 1.001
        q = path.descent_q_rad[0]


@pytest.mark.parametrize(
    ("field", "value"),
    [("count", 2), ("band_m", 0.1), ("speed_m_s", 0.05), ("threshold_N", 0.1),
     ("max_force_N", 2.0), ("speed_factor", 0.0)],
)  # fmt: skip
def test_settings_out_of_range_are_refused(field: str, value: float) -> None:
    with pytest.raises(pp.InvalidParameterError):
        ProbeSettings(**{field: value})  # type: ignore[arg-type]


def test_a_point_out_of_reach_is_refused_before_anything_moves(fr3: pp.PenModel) -> None:
    far = pp.Board((1.6, 0.0, 0.5))
    with pytest.raises(pp.InfeasibleError, match="reaches the probe point"):
        probe_path(fr3, far, (0.0, 0.0), np.asarray(READY_POSE_RAD), ProbeSettings())
