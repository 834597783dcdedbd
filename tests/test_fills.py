"""Filled SVGs drawn as a browser shows them, judged against resvg's rendering of the file.

Each file is a 100 mm page drawn at its own size (``--size document``) with the fills
hatched at a 0.5 mm pen; the planned ink is rasterised at the pen's width on the same
0.1 mm pixels as resvg's rendering (an independent SVG renderer: fill rules, clip paths,
paint order). Every visible filled area must be covered, the ink must stay on what the
browser shows, and what a later shape paints over (white on the board) gets no ink.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import pandapen as pp

resvg = pytest.importorskip("resvg_py")
Image = pytest.importorskip("PIL.Image")
ImageDraw = pytest.importorskip("PIL.ImageDraw")
ImageFilter = pytest.importorskip("PIL.ImageFilter")

PEN_M = 5e-4
PIXEL_M = 1e-4
PAGE_PX = 1000
HALF_PEN_PX = 0.5 * PEN_M / PIXEL_M  # 2.5

FILES = {
    "evenodd frame": '<path d="M10 10 H90 V90 H10 Z M30 30 H70 V70 H30 Z" fill-rule="evenodd"/>',
    "nonzero, hole wound the other way": (
        '<path d="M10 10 H90 V90 H10 Z M30 30 V70 H70 V30 Z" fill-rule="nonzero"/>'
    ),
    "nonzero, inner wound the same way": (
        '<path d="M10 10 H90 V90 H10 Z M30 30 H70 V70 H30 Z" fill="#204080"/>'
    ),
    "circles and a star": (
        '<circle cx="30" cy="30" r="18"/><circle cx="70" cy="65" r="22" fill="#aa2222"/>'
        '<path d="M50 5 L61 40 L97 40 L68 61 L79 95 L50 74 L21 95 L32 61 L3 40 L39 40 Z" '
        'fill-rule="evenodd" fill="#333"/>'
    ),
    "a stroke under a later fill": (
        '<line x1="5" y1="50" x2="95" y2="50" stroke="black" stroke-width="0.5"/>'
        '<rect x="35" y="20" width="30" height="60" fill="#116611"/>'
    ),
    "a clip path": (
        '<defs><clipPath id="c"><circle cx="50" cy="50" r="35"/></clipPath></defs>'
        '<rect x="10" y="10" width="80" height="80" clip-path="url(#c)"/>'
    ),
}


Case = tuple[str, Any, Any, Any, pp.Drawing]
"""A file's name, its rendering, its fills' rendering, its planned ink, its drawing."""


def page(body: str) -> str:
    return (
        '<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
        f'viewBox="0 0 100 100">{body}</svg>'
    )


def rendered(svg: str) -> np.ndarray:
    """resvg's rendering on white: True where it is ink (dark, any colour)."""
    png = bytes(resvg.svg_to_bytes(svg_string=svg, dpi=254.0, background="#ffffff"))  # 0.1 mm
    grey = np.asarray(Image.open(io.BytesIO(png)).convert("L"), dtype=np.float64) / 255.0
    return grey < 0.75


def drawn(drawing: pp.Drawing) -> np.ndarray:
    """The drawing's ink at the pen's width on the page's pixels (the page centred)."""
    shapely = pytest.importorskip("shapely")
    half = 0.5 * PAGE_PX * PIXEL_M
    lines = [
        shapely.LineString(np.c_[(s[:, 0] + half) / PIXEL_M, (half - s[:, 1]) / PIXEL_M])
        for s in drawing.strokes
    ]
    ink = shapely.MultiLineString(lines).buffer(HALF_PEN_PX)  # the pen's width, exactly
    image = Image.new("L", (PAGE_PX, PAGE_PX), 0)
    pen = ImageDraw.Draw(image)
    for polygon in shapely.get_parts(ink):
        pen.polygon(list(polygon.exterior.coords), fill=255)
        for hole in polygon.interiors:
            pen.polygon(list(hole.coords), fill=0)
    return np.asarray(image) > 0


def grown(mask: np.ndarray, pixels: int) -> np.ndarray:
    image = Image.fromarray(mask.astype(np.uint8) * 255)
    return np.asarray(image.filter(ImageFilter.MaxFilter(2 * pixels + 1))) > 0


def shrunk(mask: np.ndarray, pixels: int) -> np.ndarray:
    return ~grown(~mask, pixels)


@pytest.fixture(scope="module", params=sorted(FILES))
def case(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Case:
    body = FILES[request.param]
    path = tmp_path_factory.mktemp("fills") / "file.svg"
    path.write_text(page(body))
    drawing = pp.svg_drawing(path, size="document", fills="hatch", pen_width_m=PEN_M)
    filled = page(f'<g style="stroke:none">{body}</g>').replace('stroke="black"', "")
    return request.param, rendered(page(body)), rendered(filled), drawn(drawing), drawing


def test_every_visible_fill_is_covered_by_ink(case: Case) -> None:
    name, _, fills, ink, _ = case
    inside = shrunk(fills, 1)  # the anti-aliased edge pixel aside
    assert inside.sum() > 1000, name
    covered = (ink & inside).sum() / inside.sum()
    assert covered >= 0.95, f"{name}: {covered:.1%} of the visible fills covered"


def test_the_ink_stays_on_what_the_browser_shows(case: Case) -> None:
    name, shown, _, ink, _ = case
    stray = (ink & ~grown(shown, 4)).sum() / ink.sum()
    assert stray < 0.02, f"{name}: {stray:.1%} of the ink off the rendered geometry"


def test_a_stroke_painted_over_leaves_no_ink_under_the_cover(tmp_path: Path) -> None:
    body = (
        '<line x1="5" y1="50" x2="95" y2="50" stroke="black" stroke-width="0.5"/>'
        '<rect x="30" y="30" width="40" height="40" fill="white"/>'
    )
    path = tmp_path / "covered.svg"
    path.write_text(page(body))
    ink = drawn(pp.svg_drawing(path, size="document", fills="hatch", pen_width_m=PEN_M))
    cover = np.zeros_like(ink)
    cover[300:700, 300:700] = True
    assert not (ink & shrunk(cover, 4)).any()
    assert ink[:, :300].any()  # the line's ends are drawn
    assert ink[:, 700:].any()
    whole = drawn(
        pp.svg_drawing(path, size="document", fills="hatch", pen_width_m=PEN_M, occlusion=False)
    )
    assert (whole & shrunk(cover, 4)).any()  # --no-occlusion draws it all


@pytest.mark.parametrize("spacing_mm", [0.5, 0.8, 1.5])
def test_the_hatching_is_spaced_as_asked_and_says_what_it_adds(
    tmp_path: Path, spacing_mm: float
) -> None:
    path = tmp_path / "square.svg"
    path.write_text(page('<rect x="20" y="20" width="60" height="60"/>'))
    drawing = pp.svg_drawing(path, size="document", fills="hatch",
                             hatch_spacing_m=spacing_mm * 1e-3, hatch_angle_deg=0.0)  # fmt: skip
    rows = np.unique(np.round(np.concatenate([s[:, 1] for s in drawing.strokes]), 7))
    inner = rows[(rows > -0.0299) & (rows < 0.0299)]
    np.testing.assert_allclose(np.diff(inner), spacing_mm * 1e-3, rtol=0.05)
    (note,) = [n for n in drawing.notes if "hatched" in n]
    added = 0.06 * 0.06 / (spacing_mm * 1e-3)
    shown = float(note.split(": ")[1].split(" m")[0])
    assert shown == pytest.approx(added, rel=0.1)
