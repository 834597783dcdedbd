"""A use of a symbol with a viewBox is sized and placed as a browser sizes it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pandapen.drawing.svg import read_svg_ink
from svg_files import write_svg

SYMBOL = (
    '<defs><symbol id="ring" viewBox="0 0 10 10"{ratio}>'
    '<circle cx="5" cy="5" r="4" fill="none" stroke="black"/></symbol></defs>'
)


def svg(tmp_path: Path, body: str) -> Path:
    return write_svg(tmp_path, body, width=200, height=100, name="symbols.svg")


def extent(line: np.ndarray) -> tuple[float, float, float, float]:
    return (*line.min(axis=0), *line.max(axis=0))


@pytest.mark.parametrize("href", ["href", "xlink:href"])
def test_a_symbol_is_scaled_from_its_viewbox_to_the_uses_size(tmp_path: Path, href: str) -> None:
    body = SYMBOL.format(ratio="") + f'<use {href}="#ring" x="20" y="10" width="50" height="50"/>'
    (ring,) = read_svg_ink(svg(tmp_path, body)).polylines
    np.testing.assert_allclose(extent(ring), (25.0, 15.0, 65.0, 55.0), atol=0.05)  # r = 20


def test_meet_fits_and_centres_and_none_stretches(tmp_path: Path) -> None:
    use = '<use href="#ring" x="0" y="0" width="100" height="50"/>'
    (met,) = read_svg_ink(svg(tmp_path, SYMBOL.format(ratio="") + use)).polylines
    np.testing.assert_allclose(extent(met), (30.0, 5.0, 70.0, 45.0), atol=0.05)  # 5x, centred
    stretch = SYMBOL.format(ratio=' preserveAspectRatio="none"') + use
    (stretched,) = read_svg_ink(svg(tmp_path, stretch)).polylines
    np.testing.assert_allclose(extent(stretched), (10.0, 5.0, 90.0, 45.0), atol=0.05)
    left = SYMBOL.format(ratio=' preserveAspectRatio="xMinYMin meet"') + use
    (corner,) = read_svg_ink(svg(tmp_path, left)).polylines
    np.testing.assert_allclose(extent(corner), (5.0, 5.0, 45.0, 45.0), atol=0.05)


def test_a_uses_own_transform_and_style_carry_over(tmp_path: Path) -> None:
    use = '<use href="#ring" x="0" y="0" width="10" height="10" transform="translate(100 20)"/>'
    (moved,) = read_svg_ink(svg(tmp_path, SYMBOL.format(ratio="") + use)).polylines
    np.testing.assert_allclose(extent(moved), (101.0, 21.0, 109.0, 29.0), atol=0.05)
    hidden = use.replace("<use ", '<use visibility="hidden" ')
    line = '<path d="M0 90h50" stroke="black"/>'
    assert len(read_svg_ink(svg(tmp_path, SYMBOL.format(ratio="") + hidden + line)).polylines) == 1
