"""A drawing's time before planning: the constant-speed laws summed, against the plans."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen_cli.main import cli

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "svg"
TILTED = pp.Board((0.5, 0.1, 0.45), (-1.0, 0.0, 1.0), (1.0, 0.0, 1.0))


@pytest.mark.parametrize(
    ("source", "board", "slowed", "touch_band_m"),
    [
        ("HI", pp.Board(), False, 0.0),
        # The CLI's soft landing: every touch-down at its touch speed, in both.
        ("HI", pp.Board(), False, 0.005),
        ("logo.svg", pp.Board(), False, 0.0),
        ("flowchart.svg", TILTED, False, 0.0),
        # On a table the script's tight curves bring joints near their speed limits: the
        # plan slows those pieces (by a third here), which only planning knows.
        ("lettering.svg", pp.Board((0.45, 0.0, 0.2), (0, 0, 1), (1, 0, 0)), True, 0.0),
    ],
)
def test_the_estimate_is_the_plan_s_time_less_what_the_arm_slows(
    source: str, board: pp.Board, slowed: bool, touch_band_m: float
) -> None:
    drawing = (
        pp.svg_drawing(EXAMPLES / source, width_m=0.12)
        if source.endswith(".svg")
        else pp.text_drawing(source, height_m=0.04)
    )
    timing = pp.StrokeTiming(rate_hz=1000.0, touch_band_m=touch_band_m)
    estimate = pp.estimate_duration(board, drawing, timing)
    plan = pp.plan_drawing(drawing, board, timing, from_rad=None)
    assert plan.feasible
    assert estimate.duration_s <= plan.path.duration_s + 1e-9  # planning only slows down
    assert estimate.pen_down_s + estimate.pen_up_s == pytest.approx(estimate.duration_s)
    if not slowed:
        assert estimate.duration_s >= 0.9 * plan.path.duration_s
        down_s = float(plan.path.pen_down.sum()) / timing.rate_hz
        assert estimate.pen_down_s == pytest.approx(down_s, rel=0.1)


def test_an_unslowed_plan_takes_exactly_the_estimate() -> None:
    # A short straight line, far from any joint's limit: nothing slows it down.
    drawing = pp.drawing_from_polylines([[(-0.01, 0.0), (0.01, 0.0)]])
    timing = pp.StrokeTiming(rate_hz=500.0)
    estimate = pp.estimate_duration(pp.Board(), drawing, timing)
    plan = pp.plan_drawing(drawing, pp.Board(), timing, from_rad=None)
    assert estimate.duration_s == pytest.approx(plan.path.duration_s, abs=1.5 / timing.rate_hz)


def test_draw_previews_at_once_and_writes_nothing(tmp_path: Path) -> None:
    out = tmp_path / "out"
    result = CliRunner().invoke(
        cli, ["draw", str(EXAMPLES / "star.svg"), "--preview", "--out", str(out)]
    )
    assert result.exit_code == 0, result.output
    assert "nothing planned, nothing written" in result.output
    assert "s at constant pen speed" in result.output
    assert not out.exists()


def test_draw_says_what_hatching_adds_in_ink_and_time(tmp_path: Path) -> None:
    icon = tmp_path / "icon.svg"
    icon.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="24" height="24" viewBox="0 0 24 24">'
        '<path d="M4 4 H20 V20 H4 Z" fill="#222"/></svg>'
    )
    result = CliRunner().invoke(cli, ["draw", str(icon), "--width", "0.02", "--preview"])
    assert result.exit_code == 0, result.output
    (line,) = [x for x in result.output.splitlines() if "the hatching adds" in x]
    ink_m = float(line.split("adds ")[1].split(" m")[0])
    assert ink_m == pytest.approx(0.02 * 0.02 / 5e-4, rel=0.1)  # area over the pen's width
    added_s = float(line.split("about ")[1].split(" s")[0])
    # At least the ink at 0.05 m/s; each row's ends are turns where the pen slows to rest.
    assert ink_m / 0.05 < added_s < 2.0 * ink_m / 0.05
