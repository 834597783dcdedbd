"""Figures: written atomically as real PNGs of the intended size, with content."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import pandapen as pp


def read_png(path: Path) -> np.ndarray:
    import matplotlib.image

    return np.asarray(matplotlib.image.imread(path))


def test_trace_figure_is_a_full_size_png_with_content(
    tmp_path: Path, model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    path = pp.plot_trace(model, seed_trace, tmp_path / "trace.png")
    image = read_png(path)
    assert image.shape[:2] == (1045, 1650)  # 15 x 9.5 in at 110 dpi
    assert image[..., :3].std() > 0.05  # not a blank page
    assert [p.name for p in tmp_path.iterdir()] == ["trace.png"]


def test_torque_figure_is_a_full_size_png_with_content(
    tmp_path: Path, model: pp.PenModel, seed_profile: pp.TorqueProfile
) -> None:
    path = pp.plot_torques(model, seed_profile, tmp_path / "torques.png")
    image = read_png(path)
    assert image.shape[:2] == (770, 1650)
    assert image[..., :3].std() > 0.05


def test_feasibility_figure_marks_the_broken_limits_in_red(
    tmp_path: Path, model: pp.PenModel, seed_trace: pp.Trace
) -> None:
    report = pp.check_feasibility(model, seed_trace)
    path = pp.plot_feasibility(report, tmp_path / "feasibility.png")
    image = read_png(path)[..., :3]
    assert image.shape[:2] == (880, 1650)  # 15 x 8 in at 110 dpi
    # The shaded bands beyond the limits, and the red titles of the broken quantities.
    reddish = (image[..., 0] > 0.8) & (image[..., 1] < 0.3) & (image[..., 2] < 0.3)
    assert reddish.sum() > 500
    assert [p.name for p in tmp_path.iterdir()] == ["feasibility.png"]


def test_comparison_figure_is_a_full_size_png_with_content(tmp_path: Path) -> None:
    comparison = pp.compare_geometries(pp.CircleSpec(steps=100))
    image = read_png(pp.plot_comparison(comparison, tmp_path / "compare.png"))
    assert image.shape[:2] == (770, 1650)
    assert image[..., :3].std() > 0.05
