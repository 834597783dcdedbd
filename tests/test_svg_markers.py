"""A stroke's start and end markers (arrowheads) drawn where a browser paints them."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pandapen.drawing.svg import Hatch, read_svg_ink
from svg_files import write_svg

ARROW = (
    '<defs><marker id="a" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="6" '
    'markerHeight="6" orient="{orient}"{units}><path d="M0 0L10 5L0 10z" fill="context-stroke"/>'
    "</marker></defs>"
)


def svg(tmp_path: Path, body: str) -> Path:
    return write_svg(tmp_path, body, width=200, height=100, name="markers.svg")


def triangles(ink_lines: tuple[np.ndarray, ...]) -> list[np.ndarray]:
    """The arrowheads' outlines: closed polylines of three corners."""
    return [x for x in ink_lines if len(x) == 4 and np.allclose(x[0], x[-1])]


@pytest.mark.parametrize("width", [1.0, 2.0])
def test_an_end_marker_sits_on_the_end_turned_along_the_path_sized_by_the_stroke(
    tmp_path: Path, width: float
) -> None:
    body = ARROW.format(orient="auto", units="") + (
        f'<path d="M20 50 H150" stroke="black" stroke-width="{width}" marker-end="url(#a)"/>'
    )
    ink = read_svg_ink(svg(tmp_path, body), fills="outline")
    (head,) = triangles(ink.polylines)
    size = 6.0 * width  # markerWidth in stroke widths, the 10-unit viewBox fitted to it
    expected = {(150.0, 50.0), (150.0 - size, 50.0 - size / 2), (150.0 - size, 50.0 + size / 2)}
    assert {(round(x, 6), round(y, 6)) for x, y in head[:3]} == expected


def test_auto_start_reverse_turns_the_start_marker_back_and_groups_pass_markers_on(
    tmp_path: Path,
) -> None:
    body = ARROW.format(orient="auto-start-reverse", units="") + (
        '<g marker-start="url(#a)" marker-end="url(#a)">'
        '<path d="M20 80 L100 80 L100 20" stroke="red" fill="none"/></g>'
    )
    ink = read_svg_ink(svg(tmp_path, body), fills="outline")
    start, end = sorted(triangles(ink.polylines), key=lambda t: t[:, 1].max(), reverse=True)
    np.testing.assert_allclose(start[:3].min(axis=0), [20.0, 77.0], atol=1e-9)  # points left
    np.testing.assert_allclose(start[:3].max(axis=0), [26.0, 83.0], atol=1e-9)
    np.testing.assert_allclose(end[:3].min(axis=0), [97.0, 20.0], atol=1e-9)  # points up
    np.testing.assert_allclose(end[:3].max(axis=0), [103.0, 26.0], atol=1e-9)
    assert ink.layers[0].colours == ("#ff0000",)  # context-stroke: the path's red


def test_a_fixed_orient_and_user_space_units_ignore_the_path_and_its_width(
    tmp_path: Path,
) -> None:
    body = ARROW.format(orient="90", units=' markerUnits="userSpaceOnUse"') + (
        '<path d="M20 50 H150" stroke="black" stroke-width="3" marker-end="url(#a)"/>'
    )
    (head,) = triangles(read_svg_ink(svg(tmp_path, body), fills="outline").polylines)
    np.testing.assert_allclose(head[:3].min(axis=0), [147.0, 44.0], atol=1e-9)  # 6 units, down
    np.testing.assert_allclose(head[:3].max(axis=0), [153.0, 50.0], atol=1e-9)


def test_a_filled_arrowhead_is_hatched_and_hides_the_line_beneath_it(tmp_path: Path) -> None:
    body = ARROW.format(orient="auto", units="") + (
        '<path d="M20 50 H150" stroke="black" stroke-width="4" marker-end="url(#a)"/>'
    )
    ink = read_svg_ink(svg(tmp_path, body), hatch=Hatch(0.5))
    assert ink.hatched == 1
    (line,) = [x for x in ink.polylines if np.allclose(x[0], [20.0, 50.0])]
    np.testing.assert_allclose(line[:, 0].max(), 150.0 - 24.0, atol=1e-9)  # to the head's base
