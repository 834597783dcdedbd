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
