"""A drawing's timing: each value checked where it is made, with the range it must be in."""

from __future__ import annotations

import pytest

import pandapen as pp


@pytest.mark.parametrize(
    ("changes", "named", "valid"),
    [
        ({"lift_m": 0.0}, "lift", "> 0"),
        ({"pen_speed_m_s": -0.05}, "pen_speed", "> 0"),
        ({"corner_deg": 190.0}, "corner_deg", "0 to 180"),
        ({"corner_tolerance_m": 0.002}, "corner_tolerance", "0 to 0.001"),
        ({"rate_hz": 20_000.0}, "rate", "1 to 10000"),
        ({"law": "fast"}, "timing", "constant or optimal"),
        ({"speed_factor": 1.5}, "speed_factor", "0 < k <= 1"),
        ({"touch_band_m": 0.01}, "touch_band", "under the lift"),
        ({"touch_speed_m_s": 0.1}, "touch_speed", "up to 0.05"),
        ({"hop_m": 0.02}, "hop", "0 to the lift"),
        ({"travel_speed_m_s": float("nan")}, "travel_speed", "finite"),
    ],
)
def test_a_value_out_of_its_range_is_refused_with_the_range(
    changes: dict[str, object], named: str, valid: str
) -> None:
    with pytest.raises(pp.InvalidParameterError) as raised:
        pp.StrokeTiming(**changes)  # type: ignore[arg-type]
    assert raised.value.name == named
    assert valid in str(raised.value)


def test_the_first_touch_rests_the_band_over_the_touch_speed() -> None:
    timing = pp.StrokeTiming(touch_band_m=0.005, touch_speed_m_s=0.0025, rate_hz=1000.0)
    assert timing.touch_search_samples == 2000  # 5 mm at 2.5 mm/s: 2 s at 1 kHz
    assert pp.StrokeTiming().touch_search_samples == 0
