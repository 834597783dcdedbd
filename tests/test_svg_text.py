"""An SVG's text drawn in a single-stroke font where a browser puts it, or left out."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.drawing.svg import read_svg_ink
from pandapen_cli.main import cli
from svg_files import write_svg

# vpype's Hershey letters at size 1: an H's cap height and where its baseline falls.
CAP = 0.65625


def svg(tmp_path: Path, body: str) -> Path:
    return write_svg(tmp_path, body, width=200, height=100, name="text.svg")


def box(lines: tuple[np.ndarray, ...]) -> tuple[float, float, float, float]:
    points = np.vstack(lines)
    return (*points.min(axis=0), *points.max(axis=0))


def test_a_letter_stands_on_its_baseline_at_its_size(tmp_path: Path) -> None:
    ink = read_svg_ink(svg(tmp_path, '<text x="50" y="60" font-size="20">H</text>'))
    x0, y0, x1, y1 = box(ink.polylines)
    np.testing.assert_allclose(y1, 60.0, atol=1e-9)  # y down: the baseline is its bottom
    np.testing.assert_allclose(y1 - y0, CAP * 20.0, rtol=1e-9)
    assert 50.0 < x0 < x1 < 50.0 + 20.0
    assert any("1 text element drawn in a single-stroke Hershey font" in n for n in ink.notes)


@pytest.mark.parametrize(("anchor", "share"), [("start", 0.0), ("middle", 0.5), ("end", 1.0)])
def test_text_anchor_puts_that_share_of_the_line_at_x(
    tmp_path: Path, anchor: str, share: float
) -> None:
    body = '<text x="100" y="50" font-size="10" text-anchor="{}">HHHH</text>'
    ink = read_svg_ink(svg(tmp_path, body.format(anchor)))
    start = read_svg_ink(svg(tmp_path, body.format("start")))
    width = box(start.polylines)[2] - box(start.polylines)[0]
    shift = box(start.polylines)[0] - box(ink.polylines)[0]
    # The advance is the letters' width and their side bearings: a little more than the ink.
    assert shift == pytest.approx(share * (width + (box(start.polylines)[0] - 100.0) * 2), rel=0.05)


def test_tspans_follow_on_and_one_with_its_own_x_and_dy_starts_a_new_line(
    tmp_path: Path,
) -> None:
    body = (
        '<text x="10" y="20" font-size="10">H<tspan font-weight="bold">H</tspan>H'
        '<tspan x="10" dy="30">H</tspan></text>'
    )
    ink = read_svg_ink(svg(tmp_path, body))
    first = [line for line in ink.polylines if line[:, 1].max() < 30.0]
    second = [line for line in ink.polylines if line[:, 1].max() > 30.0]
    np.testing.assert_allclose([box(tuple(first))[3], box(tuple(second))[3]], [20.0, 50.0])
    lefts = sorted(float(line[:, 0].min()) for line in first)
    assert lefts[-1] > 10.0 + 2 * 0.6 * 10.0  # the tail after the tspan follows it
    assert 10.0 < box(tuple(second))[0] < 12.0  # back at x = 10


def test_the_transform_turns_and_moves_the_text(tmp_path: Path) -> None:
    flat = read_svg_ink(svg(tmp_path, '<text x="0" y="0" font-size="10">HH</text>'))
    body = '<g transform="translate(100 50) rotate(-30)"><text font-size="10">HH</text></g>'
    turned = read_svg_ink(svg(tmp_path, body))
    c, s = math.cos(math.radians(-30)), math.sin(math.radians(-30))
    expected = [np.column_stack([c * p[:, 0] - s * p[:, 1] + 100, s * p[:, 0] + c * p[:, 1] + 50])
                for p in flat.polylines]  # fmt: skip
    for a, b in zip(turned.polylines, expected, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-9)


def test_the_family_and_weight_pick_the_font_and_missing_glyphs_are_named(
    tmp_path: Path,
) -> None:
    def ink_of(style: str) -> np.ndarray:
        found = read_svg_ink(svg(tmp_path, f'<text x="10" y="50" {style}>Hg</text>'))
        return np.vstack(found.polylines)

    sans, serif = ink_of('font-family="sans-serif"'), ink_of('font-family="Times, serif"')
    assert sans.shape != serif.shape or not np.allclose(sans, serif)  # futural, timesr
    np.testing.assert_array_equal(ink_of('font-family="Arial"'), sans)
    bold = read_svg_ink(svg(tmp_path, '<text x="10" y="50" font-weight="bold">H</text>'))
    plain = read_svg_ink(svg(tmp_path, '<text x="10" y="50">H</text>'))
    assert len(bold.polylines) > len(plain.polylines)  # futuram doubles the strokes
    odd = read_svg_ink(svg(tmp_path, '<text x="10" y="50">H\u6f22</text>'))
    assert any("no glyph for left out: \u6f22" in note for note in odd.notes)


def test_hidden_or_unpainted_text_is_not_drawn_and_none_leaves_text_out(tmp_path: Path) -> None:
    line = '<path d="M10 90h100" stroke="black"/>'
    for hidden in ('visibility="hidden"', 'fill="none"', 'fill="white"'):
        ink = read_svg_ink(svg(tmp_path, line + f'<text x="10" y="50" {hidden}>H</text>'))
        assert len(ink.polylines) == 1, hidden
    left_out = read_svg_ink(svg(tmp_path, line + '<text x="10" y="50">H</text>'), text="none")
    assert len(left_out.polylines) == 1
    assert any("1 text element not drawn (--svg-text hershey" in n for n in left_out.notes)
    only = svg(tmp_path, '<text x="10" y="50">Hi</text>')
    assert read_svg_ink(only).polylines  # a file of text alone draws
    with pytest.raises(pp.InvalidParameterError, match="visible stroke or fill"):
        read_svg_ink(only, text="none")


def test_draw_svg_text_none_leaves_the_labels_out(tmp_path: Path) -> None:
    source = svg(tmp_path, '<path d="M10 90h100" stroke="black"/><text x="10" y="50">Hi</text>')
    drawn = CliRunner().invoke(cli, ["draw", str(source), "--preview"])
    assert drawn.exit_code == 0, drawn.output
    assert "drawn in a single-stroke Hershey font" in drawn.output
    out = CliRunner().invoke(cli, ["draw", str(source), "--preview", "--svg-text", "none"])
    assert out.exit_code == 0, out.output
    assert "written): 1 stroke," in out.output
    bad = CliRunner().invoke(cli, ["draw", str(source), "--preview", "--svg-text", "outline"])
    assert bad.exit_code == 2


def test_a_charts_minus_sign_and_curly_quotes_are_drawn_as_their_ascii(tmp_path: Path) -> None:
    unicode = read_svg_ink(svg(tmp_path, '<text x="10" y="50">\u22120.5 \u2018a\u2019</text>'))
    ascii_ = read_svg_ink(svg(tmp_path, '<text x="10" y="50">-0.5 \'a\'</text>'))
    assert len(unicode.polylines) == len(ascii_.polylines)
    for a, b in zip(unicode.polylines, ascii_.polylines, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-12)
    assert not any("no glyph" in note for note in unicode.notes)
