"""An SVG's ink is what a browser shows as a line, true to the file's geometry."""

from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen.drawing.svg import Hatch, read_svg_ink
from pandapen_cli.main import cli
from svg_files import write_svg

DATA = Path(__file__).parent / "data"
EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "svg"


def write(tmp_path: Path, body: str) -> Path:
    return write_svg(tmp_path, body)


def test_only_what_shows_is_drawn_and_placed() -> None:
    # A white background, invisible frames (opacity, stroke-opacity, white, none, hidden,
    # display none, a transparent group) and a mask's rectangle: only the 40 x 20 box shows.
    ink = read_svg_ink(DATA / "hidden.svg", text="none")  # its one label left out
    assert ink.strokes == 1
    assert len(ink.polylines) == 1
    box = ink.polylines[0]
    np.testing.assert_allclose(box.min(axis=0), [50.0, 60.0])
    np.testing.assert_allclose(box.max(axis=0), [90.0, 80.0])
    assert any("1 text element not drawn" in note for note in ink.notes)
    # The drawing is fitted to the visible box, not to the page or the frames.
    drawing = pp.svg_drawing(DATA / "hidden.svg", width_m=0.1, text="none")
    assert drawing.size_m == pytest.approx((0.1, 0.05), abs=1e-12)


@pytest.mark.parametrize(
    ("fills", "outlines", "hatched"), [("hatch", 1, 1), ("outline", 1, 0), ("none", 0, 0)]
)
def test_a_file_of_fills_alone_is_filled_unless_told_not(
    tmp_path: Path, fills: str, outlines: int, hatched: int
) -> None:
    svg = write(tmp_path, '<path d="M10 10 H90 V90 H10 Z" fill="#124"/>')
    if outlines:
        ink = read_svg_ink(svg, fills=fills, hatch=Hatch(1.0))
        assert ink.outlines == 1
        assert ink.hatched == hatched
        assert ink.hatch_length == pytest.approx(hatched * 80.0 * 80.0, rel=0.05)  # and joins
        assert any("--fills hatch fills them" in note for note in ink.notes) == (not hatched)
    else:
        with pytest.raises(pp.InvalidParameterError, match="a visible stroke or fill"):
            read_svg_ink(svg, fills=fills)


def test_beside_strokes_fills_are_hatched_by_default_as_a_browser_shows_them(
    tmp_path: Path,
) -> None:
    body = '<path d="M10 10 H90" stroke="black"/><circle cx="50" cy="50" r="20" fill="#124"/>'
    svg = write(tmp_path, body)
    ink = read_svg_ink(svg, hatch=Hatch(1.0))
    assert (ink.strokes, ink.outlines, ink.hatched) == (1, 1, 1)
    assert ink.hatch_length == pytest.approx(np.pi * 20.0**2, rel=0.05)
    assert not any("not drawn" in note for note in ink.notes)
    outlined = read_svg_ink(svg, fills="outline", hatch=Hatch(1.0))
    assert (outlined.outlines, outlined.hatched) == (1, 0)
    bare = read_svg_ink(svg, fills="none")
    assert (bare.outlines, bare.hatched) == (0, 0)
    assert any("without a stroke not drawn" in note for note in bare.notes)


def test_lines_stay_exact_and_arcs_are_flattened_within_the_tolerance(tmp_path: Path) -> None:
    svg = write(
        tmp_path, '<path d="M10 50 L40 50 A 20 20 0 0 1 80 50" fill="none" stroke="black"/>'
    )
    ink = read_svg_ink(svg, tolerance_per_unit=0.01)
    line = ink.polylines[-1]
    np.testing.assert_allclose(line[:2], [[10.0, 50.0], [40.0, 50.0]])  # the line: its ends
    arc = line[1:]
    radius = np.linalg.norm(arc - [60.0, 50.0], axis=1)
    np.testing.assert_allclose(radius, 20.0, atol=1e-9)  # every vertex on the arc
    chords = np.diff(arc, axis=0)
    sagitta = 20.0 - np.sqrt(20.0**2 - (np.linalg.norm(chords, axis=1) / 2) ** 2)
    assert sagitta.max() <= 0.01 + 1e-12


@pytest.mark.parametrize("name", ["star.svg", "flowchart.svg", "logo.svg", "plot.svg"])
def test_the_pen_draws_within_0_05_mm_of_the_svg_s_geometry(name: str) -> None:
    # The pen's path on the board against the file's own geometry, sampled every 2 um:
    # no bowing of the straight walls beside rounded corners (0.68 mm with a spline through
    # the vertices alone), the shallow zigzag kept (0.94 mm), every curve followed.
    from scipy.spatial import cKDTree

    from pandapen.drawing.drawing import drawing_from_polylines, fit_drawing

    source = EXAMPLES / name
    fine = read_svg_ink(source, tolerance_per_unit=1e-4)
    lines = [np.column_stack([line[:, 0], -line[:, 1]]) for line in fine.polylines]
    truth = fit_drawing(drawing_from_polylines(lines), width_m=0.2)
    dense = np.concatenate(
        [
            a + np.outer(np.linspace(0.0, 1.0, max(int(np.linalg.norm(b - a) / 2e-6), 2)), b - a)
            for stroke in truth.strokes
            for a, b in itertools.pairwise(stroke)
        ]
    )
    board = pp.Board((0.5, 0.1, 0.45), (-1, 0, 1), (1, 0, 1))
    plan = pp.plan_drawing(pp.svg_drawing(source, width_m=0.2), board, from_rad=None)
    down = plan.path.pen_down
    uv, _ = board.to_board(plan.trace.pen_tip_in_world[down])
    off, _ = cKDTree(dense).query(uv)
    assert off.max() < 5e-5
    missed, _ = cKDTree(uv).query(dense)
    assert missed.max() < 0.2e-3  # every part drawn (samples 0.25 mm apart at 200 Hz)


def test_a_file_that_is_not_an_svg_document_is_bad_input(tmp_path: Path) -> None:
    page = tmp_path / "page.svg"
    page.write_text("<html><body>not a drawing</body></html>")
    broken = tmp_path / "broken.svg"
    broken.write_text("<svg xmlns='http://www.w3.org/2000/svg'><path d='M0 0")
    with pytest.raises(pp.InvalidParameterError, match="its root element is <html>"):
        pp.svg_drawing(page)
    with pytest.raises(pp.InvalidParameterError, match="well-formed XML"):
        pp.svg_drawing(broken)


def test_a_reader_failure_on_a_well_formed_svg_is_not_called_bad_input(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import svgelements

    good = tmp_path / "good.svg"
    good.write_text(
        "<svg xmlns='http://www.w3.org/2000/svg' width='10mm' height='10mm' viewBox='0 0 10 10'>"
        "<path d='M1 1 L9 9' stroke='black'/></svg>"
    )

    def fails(*args: object, **kwargs: object) -> None:
        raise TypeError("unsupported operand")

    monkeypatch.setattr(svgelements.SVG, "parse", fails)
    with pytest.raises(pp.ReaderError, match="well-formed SVG document, but the SVG reader"):
        pp.svg_drawing(good)
    result = CliRunner().invoke(cli, ["draw", str(good), "--out", str(tmp_path / "out")])
    assert result.exit_code == 1  # the task failed, not the user's input (2)


def document_svg(folder: Path, size: str = "width='100mm' height='50mm'") -> Path:
    """A 10 x 5 user-unit page, 100 x 50 mm, with one corner stroke off its centre."""
    path = folder / "page.svg"
    path.write_text(
        f"<svg xmlns='http://www.w3.org/2000/svg' {size} viewBox='0 0 10 5'>"
        "<path d='M1 1 L9 1 L9 4' stroke='black' fill='none'/></svg>"
    )
    return path


def test_size_document_draws_at_the_files_own_size_its_page_centred(tmp_path: Path) -> None:
    drawing = pp.svg_drawing(document_svg(tmp_path), size="document")
    points = np.vstack(drawing.strokes)
    # 10 user units are 100 mm: (x, y) -> ((x - 5) * 10 mm, -(y - 2.5) * 10 mm), y down.
    expected = np.array([[1.0, 1.0], [9.0, 1.0], [9.0, 4.0]])
    expected = np.column_stack([(expected[:, 0] - 5.0) * 0.01, -(expected[:, 1] - 2.5) * 0.01])
    assert len(points) == 3
    # Within 0.1 um: svgelements counts a mm as 3.7795296 px (96 / 25.4, rounded).
    for point in expected:
        np.testing.assert_allclose(np.abs(points - point).sum(axis=1).min(), 0.0, atol=1e-7)
    assert any("a 100.0 x 50.0 mm page" in note for note in drawing.notes)


def test_a_fitted_svg_says_its_own_size_and_document_needs_one(tmp_path: Path) -> None:
    fitted = pp.svg_drawing(document_svg(tmp_path), width_m=0.16)
    assert any("its ink is fitted 2.00 times that size" in note for note in fitted.notes)
    with pytest.raises(pp.InvalidParameterError, match="with --width or --height"):
        pp.svg_drawing(document_svg(tmp_path), size="document", width_m=0.1)
    with pytest.raises(pp.InvalidParameterError, match="give --width or --height"):
        pp.svg_drawing(document_svg(tmp_path, "width='100%'"), size="document")


@pytest.mark.parametrize("name", ["cartoon.svg", "logo.svg", "lettering.svg", "plot.svg"])
def test_a_file_parsed_once_reads_as_the_file_read_anew(name: str) -> None:
    from pandapen.drawing.svg_document import parse_svg

    parsed = parse_svg(EXAMPLES / name)
    for tolerance, hatch in [(None, None), (0.01, Hatch(2.0)), (None, None)]:
        again = read_svg_ink(parsed, tolerance_per_unit=tolerance, hatch=hatch)
        anew = read_svg_ink(EXAMPLES / name, tolerance_per_unit=tolerance, hatch=hatch)
        assert len(again.polylines) == len(anew.polylines)
        for a, b in zip(again.polylines, anew.polylines, strict=True):
            np.testing.assert_allclose(a, b, rtol=0.0, atol=0.0)
        assert (again.notes, again.layers, again.page_px) == (anew.notes, anew.layers, anew.page_px)


ICON = (
    '<g fill="none" stroke="black" stroke-width="2" stroke-linecap="{cap}">'
    '<path d="M10 50h80"/><path d="M20 20h.01"/><path d="M50 20v0"/><path d="M80 20z"/>'
    '<path d="M50 80"/></g>'
)


@pytest.mark.parametrize("cap", ["round", "square"])
def test_a_round_or_square_capped_line_of_no_length_is_a_dot_at_its_centre(
    tmp_path: Path, cap: str
) -> None:
    # Icon sets draw dots as "h.01", "v0" or "z" subpaths; a lone move shows nothing.
    ink = read_svg_ink(write(tmp_path, ICON.format(cap=cap)), dot_length=0.4)
    assert ink.dots == 3
    marks = [line for line in ink.polylines if np.ptp(line[:, 0]) < 1.0]
    np.testing.assert_allclose(
        [line.mean(axis=0) for line in marks], [(20.005, 20.0), (50.0, 20.0), (80.0, 20.0)],
        atol=1e-12,
    )  # fmt: skip
    np.testing.assert_allclose([np.ptp(line[:, 0]) for line in marks], 0.4, rtol=1e-12)


def test_butt_caps_show_no_dot_and_a_line_as_long_as_its_width_is_no_dot(
    tmp_path: Path,
) -> None:
    butt = read_svg_ink(write(tmp_path, ICON.format(cap="butt")))
    assert butt.dots == 0
    assert len(butt.polylines) == 2  # the line and the 0.01 sliver; no length shows nothing
    dash = read_svg_ink(write(tmp_path, ICON.format(cap="round").replace("h.01", "h2")))
    assert dash.dots == 2  # "h2" with a width of 2 reads as a dash, not a dot
    assert any(np.ptp(line[:, 0]) == pytest.approx(2.0) for line in dash.polylines)


def test_a_dot_painted_over_or_clipped_away_is_not_drawn(tmp_path: Path) -> None:
    over = '<rect x="40" y="10" width="20" height="20" fill="white"/>'
    clip = (
        '<clipPath id="c"><rect x="0" y="0" width="30" height="100"/></clipPath>'
        '<path d="M20 70h.01M60 70h.01" clip-path="url(#c)" stroke="black" stroke-width="2" '
        'stroke-linecap="round" fill="none"/>'
    )
    ink = read_svg_ink(write(tmp_path, ICON.format(cap="round") + over + clip))
    centres = sorted(
        tuple(np.round(line.mean(axis=0), 1)) for line in ink.polylines if np.ptp(line[:, 0]) < 1
    )  # fmt: skip
    assert centres == [(20.0, 20.0), (20.0, 70.0), (80.0, 20.0)]
    assert ink.dots == 3


PIXEL = (
    "data:image/png;base64,iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mNkYPhf"
    "DwAChwGA60e6kgAAAABJRU5ErkJggg=="
)


def test_a_raster_image_is_not_drawn_and_the_note_says_how_to_draw_it(tmp_path: Path) -> None:
    image = f'<image x="0" y="0" width="50" height="50" href="{PIXEL}"/>'
    ink = read_svg_ink(write(tmp_path, image + '<path d="M10 90h80" stroke="black"/>'))
    assert len(ink.polylines) == 1
    assert any(
        note.startswith("1 image not drawn") and "pandapen draw photo.png" in note
        for note in ink.notes
    )  # fmt: skip
    with pytest.raises(pp.InvalidParameterError, match=r"visible stroke or fill \(2 images not"):
        read_svg_ink(write(tmp_path, image + image))


def test_a_skewed_shape_is_drawn_skewed(tmp_path: Path) -> None:
    # The reader keeps a rectangle's skew as a transform; the ink must carry it.
    body = '<g transform="matrix(1 0 0.5 1 0 0)"><rect x="20" y="40" width="30" height="20" '
    ink = read_svg_ink(write(tmp_path, body + 'fill="none" stroke="black"/></g>'))
    (outline,) = ink.polylines
    corners = {(round(float(x), 9), round(float(y), 9)) for x, y in outline}
    assert corners == {(40.0, 40.0), (70.0, 40.0), (80.0, 60.0), (50.0, 60.0)}
