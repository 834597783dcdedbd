"""Drawings from SVG and text (vpype): placement, orientation, merging, bad input."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import pandapen as pp
from pandapen.drawing.drawing import polyline_length_m
from pandapen.drawing.order import order_strokes

SHAPES = Path(__file__).parent / "data" / "shapes.svg"
# The SVG's content: an L (20,10)-(20,60)-(60,60) and a square 150..170 x 70..90 (y down).
CONTENT = (20.0, 10.0, 170.0, 90.0)


def board_of_svg(x: float, y: float, width_m: float = 0.15) -> np.ndarray:
    """Where SVG point (x, y) lands on the board, computed from the content box alone."""
    x0, y0, x1, y1 = CONTENT
    scale = width_m / (x1 - x0)
    return np.array([(x - 0.5 * (x0 + x1)) * scale, -(y - 0.5 * (y0 + y1)) * scale])


def test_svg_strokes_land_scaled_centred_and_not_mirrored() -> None:
    drawing = pp.svg_drawing(SHAPES, width_m=0.15, fills="outline")
    assert len(drawing.strokes) == 2
    np.testing.assert_allclose(drawing.size_m, [0.15, 0.15 * 80 / 150], atol=1e-12)
    ell = next(s for s in drawing.strokes if len(s) == 3)
    expected = [board_of_svg(20, 10), board_of_svg(20, 60), board_of_svg(60, 60)]
    if np.allclose(ell[0], expected[2]):  # the order may draw it from either end
        ell = ell[::-1]
    np.testing.assert_allclose(ell, expected, atol=1e-12)
    # Upright: the L's top is above its foot, its foot runs to the right.
    assert ell[0][1] > ell[1][1]
    assert ell[2][0] > ell[1][0]
    square = next(
        s for s in drawing.strokes if len(s) != 3
    )  # the fill is not drawn, the outline is
    np.testing.assert_allclose(square.min(axis=0), board_of_svg(150, 90), atol=1e-12)
    np.testing.assert_allclose(square.max(axis=0), board_of_svg(170, 70), atol=1e-12)
    # By default the square's fill is hatched too, inside its outline.
    hatched = pp.svg_drawing(SHAPES, width_m=0.15)
    added = [s for s in hatched.strokes if not any(
        s.shape == d.shape and np.allclose(s, d) for d in drawing.strokes)]  # fmt: skip
    assert added
    inside = np.vstack(added)
    assert np.all(inside >= board_of_svg(150, 90) - 1e-9)
    assert np.all(inside <= board_of_svg(170, 70) + 1e-9)


def test_rotation_turns_the_drawing_counter_clockwise_and_the_width_is_the_turned_one() -> None:
    # Outlines alone: hatching keeps its own angle on the board, whatever the rotation.
    straight = pp.svg_drawing(SHAPES, height_m=0.075, fills="outline")
    turned = pp.svg_drawing(SHAPES, width_m=0.075, rotate_deg=90.0, fills="outline")
    # The size applies to the drawing as it lies on the board: turned by 90 degrees, its
    # width is the straight one's height.
    assert turned.size_m[0] == pytest.approx(0.075, abs=1e-12)
    assert turned.size_m[1] == pytest.approx(straight.size_m[0], abs=1e-9)
    for a in straight.strokes:
        rotated = a @ np.array([[0.0, 1.0], [-1.0, 0.0]])  # (u, v) -> (-v, u)
        assert any(
            b.shape == a.shape
            and (np.allclose(b, rotated, atol=1e-9) or np.allclose(b[::-1], rotated, atol=1e-9))
            for b in turned.strokes
        )


def test_text_is_as_tall_as_asked_and_fits_inside_both_sizes() -> None:
    text = pp.text_drawing("pandapen", height_m=0.04)
    assert text.size_m[1] == pytest.approx(0.04, abs=1e-12)
    both = pp.text_drawing("pandapen", height_m=0.04, width_m=0.1)
    assert both.size_m[0] == pytest.approx(0.1, abs=1e-12)
    assert both.size_m[1] < 0.04
    # Upright: the ascender of "d" reaches higher than the bowl of "a".
    u0, v0, u1, v1 = text.bounds()
    assert u0 == pytest.approx(-u1)
    assert v0 == pytest.approx(-v1)


def test_touching_strokes_are_merged_and_the_order_shortens_travel() -> None:
    pieces = pp.drawing_from_polylines(
        [[(0.0, 0.0), (0.01, 0.0)], [(0.05, 0.0), (0.06, 0.0)], [(0.01, 0.0), (0.02, 0.01)]]
    )
    ordered = order_strokes(pieces)
    assert len(ordered.strokes) == 2
    assert ordered.ink_length_m() == pytest.approx(pieces.ink_length_m())
    assert ordered.travel_length_m() <= pieces.travel_length_m()


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: pp.svg_drawing("no-such-file.svg"), "existing"),
        (lambda: pp.svg_drawing(Path(__file__)), "an SVG document"),
        (lambda: pp.text_drawing(""), "non-empty"),
        (lambda: pp.text_drawing("   "), "non-empty"),
        (lambda: pp.text_drawing("abc", font="nosuchfont"), "futural"),
    ],
)
def test_bad_sources_raise_one_clear_error(call: object, message: str) -> None:
    with pytest.raises(pp.InvalidParameterError, match=message):
        call()  # type: ignore[operator]


def test_an_svg_with_nothing_to_draw_is_refused(tmp_path: Path) -> None:
    empty = tmp_path / "empty.svg"
    empty.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"></svg>')
    with pytest.raises(pp.InvalidParameterError, match="a visible stroke or fill"):
        pp.svg_drawing(empty)


def test_strokes_shorter_than_the_least_length_once_merged_are_left_out_and_counted() -> None:
    halves = [[(0.0, 0.0), (3e-4, 0.0)], [(3e-4, 0.0), (6e-4, 0.0)]]  # 0.6 mm once merged
    lone = [[(0.02, 0.0), (0.02, 3e-4)]]  # 0.3 mm
    line = [[(0.04, 0.0), (0.05, 0.0)]]
    drawing = pp.drawing_from_polylines(halves + lone + line)
    kept = order_strokes(drawing, min_length_m=5e-4)
    assert len(kept.strokes) == 2
    assert kept.ink_length_m() == pytest.approx(drawing.ink_length_m() - 3e-4, abs=1e-12)
    assert kept.notes == ("1 stroke shorter than 0.5 mm left out (--min-length 0 keeps them)",)
    everything = order_strokes(drawing)
    assert len(everything.strokes) == 3
    assert everything.notes == ()


def test_a_least_length_above_every_stroke_is_refused_with_the_longest() -> None:
    drawing = pp.drawing_from_polylines([[(0.0, 0.0), (1e-3, 0.0)], [(0.01, 0.0), (0.01, 2e-3)]])
    with pytest.raises(pp.InvalidParameterError, match="longest stroke's 2 mm"):
        order_strokes(drawing, min_length_m=3e-3)


def test_an_svg_leaves_out_strokes_shorter_than_the_pen_by_default(tmp_path: Path) -> None:
    source = tmp_path / "specks.svg"
    source.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
        'viewBox="0 0 100 100"><g stroke="black" fill="none">'
        '<path d="M10,10 L90,10"/><path d="M10,90 L90,90"/><path d="M50,50 L50.2,50"/>'
        "</g></svg>"
    )
    default = pp.svg_drawing(source, size="document")  # 0.2 mm speck, 0.5 mm pen
    assert len(default.strokes) == 2
    assert any("1 stroke shorter than 0.5 mm left out" in note for note in default.notes)
    assert len(pp.svg_drawing(source, size="document", min_length_m=0.0).strokes) == 3
    finer = pp.svg_drawing(source, size="document", pen_width_m=1e-4)
    assert len(finer.strokes) == 3


def test_a_bad_fills_is_refused_before_the_file_is_read(tmp_path: Path) -> None:
    with pytest.raises(pp.InvalidParameterError, match="hatch or outline or none"):
        pp.svg_drawing(tmp_path / "not-there.svg", fills="filled")


def test_an_icons_dot_is_drawn_as_a_mark_the_pens_width_long(tmp_path: Path) -> None:
    # Feather's "info": a circle, a line, and the dot as a line 0.01 of 24 units long.
    source = tmp_path / "info.svg"
    source.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="24" height="24" viewBox="0 0 24 24" '
        'fill="none" stroke="currentColor" stroke-width="2" stroke-linecap="round">'
        '<circle cx="12" cy="12" r="10"/><line x1="12" y1="16" x2="12" y2="12"/>'
        '<line x1="12" y1="8" x2="12.01" y2="8"/></svg>'
    )
    drawing = pp.svg_drawing(source, width_m=0.06)  # 3 mm per unit: the dot 0.03 mm long
    assert len(drawing.strokes) == 3
    mark = min(drawing.strokes, key=polyline_length_m)
    assert polyline_length_m(mark) == pytest.approx(5e-4, rel=1e-9)  # the pen's width
    np.testing.assert_allclose(mark.mean(axis=0), [0.015e-3, 0.012], atol=1e-9)
    assert any("1 dot" in note and "0.5 mm long" in note for note in drawing.notes)
    assert not any("left out" in note for note in drawing.notes)
    wider = pp.svg_drawing(source, width_m=0.06, pen_width_m=1e-3)
    assert polyline_length_m(min(wider.strokes, key=polyline_length_m)) == pytest.approx(
        1e-3, rel=1e-9
    )
    fewer = pp.svg_drawing(source, width_m=0.06, min_length_m=1e-3)  # a least length above it
    assert len(fewer.strokes) == 2
