"""An SVG's layers are vpype's, drawn one after the other when asked, named by their pens."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import pandapen as pp
from pandapen.drawing.layers import Layer, colour_name, layer_number
from pandapen.drawing.svg import read_svg_ink

LAYERS = Path(__file__).parent / "data" / "layers.svg"


def _ink(lines: list[np.ndarray] | tuple[np.ndarray, ...]) -> float:
    return float(sum(np.linalg.norm(np.diff(line, axis=0), axis=1).sum() for line in lines))


def test_layers_are_numbered_and_named_as_vpype_reads_them() -> None:
    vpype = pytest.importorskip("vpype")
    document = vpype.read_multilayer_svg(str(LAYERS), 0.01)
    ink = read_svg_ink(LAYERS, occlusion=False)  # vpype draws every shape whole
    assert [layer.number for layer in ink.layers] == sorted(document.layers)
    counts = Counter(ink.layer_of)
    for number, lines in document.layers.items():
        assert counts[number] == len(lines), number
        assert next(la.name for la in ink.layers if la.number == number) == lines.property(
            "vp_name"
        )
        # The same ink in each layer (vpype flattens curves to 0.01 units, this to 0.1%).
        ours = _ink([p for p, k in zip(ink.polylines, ink.layer_of, strict=True) if k == number])
        theirs = float(sum(np.abs(np.diff(line)).sum() for line in lines))
        assert ours == pytest.approx(theirs, rel=2e-3)


def test_a_layer_names_its_colours_the_most_ink_first() -> None:
    layers = {layer.number: layer for layer in read_svg_ink(LAYERS).layers}
    assert layers[2].colours == ("#0000e6", "#008000")  # a circle and a curve, then a line
    assert layers[3].colours == ("#e00000", "#000000")
    assert layers[2].describe() == 'layer 2 "2 Details" (blue, #0000e6, and 1 other colour)'
    assert Layer(4).describe() == "layer 4"


@pytest.mark.parametrize(
    ("hex_colour", "name"),
    [("#000000", "black"), ("#e00000", "red"), ("#0000ff", "blue"), ("#008000", "green"),
     ("#7f7f7f", "grey"), ("#ff8c00", "orange"), ("#b4e03c", None), ("nonsense", None)],
)  # fmt: skip
def test_a_colour_is_called_by_its_everyday_name_only_when_near_one(
    hex_colour: str, name: str | None
) -> None:
    assert colour_name(hex_colour) == name


def test_a_group_number_comes_from_its_label_then_its_id_then_its_place() -> None:
    assert layer_number("2 Details", "layer9", 1) == 2
    assert layer_number("Outline", "layer3", 1) == 3
    assert layer_number(None, "shading", 4) == 4
    assert layer_number("Frame 0", None, 5) == 1


def test_by_layer_each_layer_is_drawn_whole_in_the_order_of_its_number() -> None:
    ink = read_svg_ink(LAYERS)
    drawing = pp.svg_drawing(LAYERS, width_m=0.12, by_layer=True)
    assert [layer.number for layer in drawing.layers] == [1, 2, 3]
    assert list(drawing.layer_of) == sorted(drawing.layer_of)
    points = np.concatenate(ink.polylines)
    scale = 0.12 / float(np.ptp(points[:, 0]))  # the ink's width on the board
    for index, layer in enumerate(drawing.layers):
        strokes = [s for s, k in zip(drawing.strokes, drawing.layer_of, strict=True) if k == index]
        theirs = [p for p, k in zip(ink.polylines, ink.layer_of, strict=True) if k == layer.number]
        assert _ink(strokes) == pytest.approx(scale * _ink(theirs), rel=3e-3)
    # By default the ink is ordered as one, the layers named in a note only.
    whole = pp.svg_drawing(LAYERS, width_m=0.12)
    assert whole.layers == ()
    assert any("3 layers, drawn as one" in note for note in whole.notes)
    assert whole.ink_length_m() == pytest.approx(drawing.ink_length_m(), rel=1e-9)


def test_a_drawing_refuses_layers_out_of_order() -> None:
    square = np.array([[0.0, 0.0], [0.01, 0.0]])
    with pytest.raises(pp.InvalidParameterError, match="drawing layers"):
        pp.Drawing((square, square + 0.02), layers=(Layer(1), Layer(2)), layer_of=(1, 0))


def test_a_line_of_another_colour_painted_across_hides_the_one_beneath() -> None:
    # Layer 2's green line (y = 45 mm, 1 mm wide) touches the bottom of its blue curve,
    # painted after it: the curve is hidden where it lies under the green stroke, as a
    # browser shows it, and nowhere else.
    whole = read_svg_ink(LAYERS, occlusion=False)
    shown = read_svg_ink(LAYERS)
    assert len(shown.polylines) == len(whole.polylines) + 1
    px = 96.0 / 25.4  # the reader's units per mm
    line_y, half = 45.0 * px, 0.5 * px
    (curve,) = [
        p for p in whole.polylines
        if len(p) > 2 and p[:, 1].max() > 44.0 * px and p[:, 0].max() < 71.0 * px
    ]  # fmt: skip
    under = np.abs(curve[:, 1] - line_y) < half
    for kept in shown.polylines:
        if np.ptp(kept[:, 1]) < 1e-6:
            continue  # a horizontal line: the green one itself, or another
        inside = (kept[:, 0] > 50.0 * px) & (kept[:, 0] < 70.0 * px)
        assert not (np.abs(kept[inside, 1] - line_y) < half - 1e-3).any()
    lost = _ink(whole.polylines) - _ink(shown.polylines)
    first, last = np.flatnonzero(under)[[0, -1]]
    assert 0.0 < lost <= _ink([curve[first - 1 : last + 2]])  # the chords that enter the band
