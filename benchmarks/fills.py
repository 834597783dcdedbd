"""How well hatched fills match what a browser shows, over many generated SVG files.

Each file is a 100 mm page of random filled shapes (polygons with holes under either
fill rule, circles, stars, some white, some clipped, some over earlier strokes), drawn
at its own size with ``fills="hatch"`` at a 0.5 mm pen. resvg renders the file on 0.1 mm
pixels; the planned ink is rasterised at the pen's width on the same pixels. Printed per
file and in all: the share of the visible filled pixels the ink covers, and the share of
the ink that lies off the rendered geometry by more than half a pen width (issue 32's
bounds: at least 95 %, less than 2 %).

    python benchmarks/fills.py [--files N] [--seed S] [--figure PNG]
"""

from __future__ import annotations

import argparse
import io
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

PEN_M = 5e-4
PIXEL_M = 1e-4
PAGE_PX = 1000


def random_file(rng: np.random.Generator) -> tuple[str, str]:
    """A page of random shapes, and the same page with its strokes removed."""
    shapes: list[str] = []
    for _ in range(int(rng.integers(2, 6))):
        kind = rng.choice(["polygon", "circle", "star", "line"])
        colour = rng.choice(["#000000", "#204080", "#aa2222", "#116611", "#ffffff"])
        cx, cy = rng.uniform(20, 80, 2)
        size = rng.uniform(8, 30)
        if kind == "line":
            x1, y1, x2, y2 = rng.uniform(5, 95, 4)
            shape = (f'<line x1="{x1:.2f}" y1="{y1:.2f}" x2="{x2:.2f}" y2="{y2:.2f}" '
                     'stroke="black" stroke-width="0.5"/>')  # fmt: skip
            shapes.append(shape)
            continue
        if kind == "circle":
            body = f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="{size:.2f}" fill="{colour}"'
        else:
            count = int(rng.integers(3, 9))
            step = 2 if kind == "star" and count % 2 else 1
            angles = np.arange(count) * step * 2 * math.pi / count + rng.uniform(0, 6.3)
            radii = size * (rng.uniform(0.5, 1.0, count) if kind == "polygon" else np.ones(count))
            points = " ".join(
                f"{cx + r * math.cos(a):.2f},{cy + r * math.sin(a):.2f}"
                for a, r in zip(angles, radii, strict=True)
            )
            hole = ""
            if kind == "polygon" and rng.random() < 0.5:
                h = 0.3 * size
                hole = f" M{cx - h:.2f},{cy - h:.2f} h{2 * h:.2f} v{2 * h:.2f} h{-2 * h:.2f} Z"
            rule = rng.choice(["nonzero", "evenodd"])
            body = f'<path d="M{points} Z{hole}" fill-rule="{rule}" fill="{colour}"'
        if rng.random() < 0.25:
            body += ' clip-path="url(#clip)"'
        shapes.append(body + "/>")
    clip = (
        '<defs><clipPath id="clip"><rect x="15" y="15" width="70" height="50"/></clipPath></defs>'
    )
    head = ('<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
            'viewBox="0 0 100 100">' + clip)  # fmt: skip
    no_strokes = [s.replace('stroke="black"', 'stroke="none"') for s in shapes]
    return head + "".join(shapes) + "</svg>", head + "".join(no_strokes) + "</svg>"


def rendered(svg: str) -> np.ndarray:
    """resvg's rendering on white: True where it is dark."""
    import resvg_py
    from PIL import Image

    png = bytes(resvg_py.svg_to_bytes(svg_string=svg, dpi=254.0, background="#ffffff"))
    grey = np.asarray(Image.open(io.BytesIO(png)).convert("L"), dtype=np.float64) / 255.0
    return grey < 0.75


def drawn(strokes: tuple[np.ndarray, ...]) -> np.ndarray:
    """The ink at the pen's width on the page's pixels."""
    import shapely
    from PIL import Image, ImageDraw

    half = 0.5 * PAGE_PX * PIXEL_M
    lines = [
        shapely.LineString(np.c_[(s[:, 0] + half) / PIXEL_M, (half - s[:, 1]) / PIXEL_M])
        for s in strokes
    ]
    ink = shapely.MultiLineString(lines).buffer(0.5 * PEN_M / PIXEL_M)
    image = Image.new("L", (PAGE_PX, PAGE_PX), 0)
    pen = ImageDraw.Draw(image)
    for polygon in shapely.get_parts(ink):
        pen.polygon(list(polygon.exterior.coords), fill=255)
        for hole in polygon.interiors:
            pen.polygon(list(hole.coords), fill=0)
    return np.asarray(image) > 0


def grown(mask: np.ndarray, pixels: int) -> np.ndarray:
    from PIL import Image, ImageFilter

    image = Image.fromarray(mask.astype(np.uint8) * 255)
    return np.asarray(image.filter(ImageFilter.MaxFilter(2 * pixels + 1))) > 0


FIGURE_FILES = {
    "holes (evenodd) and a clip path": (
        '<defs><clipPath id="c"><circle cx="50" cy="50" r="42"/></clipPath></defs>'
        '<path d="M10 10 H90 V90 H10 Z M30 30 H70 V70 H30 Z" fill-rule="evenodd" '
        'fill="#204080" clip-path="url(#c)"/>'
    ),
    "a line under a later fill, a white cover": (
        '<line x1="5" y1="20" x2="95" y2="80" stroke="black" stroke-width="0.6"/>'
        '<rect x="35" y="25" width="30" height="50" fill="#aa2222"/>'
        '<circle cx="50" cy="50" r="10" fill="white"/>'
    ),
    "a star crossing itself (nonzero)": (
        '<path d="M50 5 L76 90 L8 37 L92 37 L24 90 Z" fill="#116611"/>'
    ),
}
"""The figure's files: each rendering above, its planned ink below."""


def figure(path: Path) -> None:
    """resvg's rendering of each of ``FIGURE_FILES`` above the ink planned for it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import resvg_py
    from PIL import Image

    import pandapen as pp

    fig, axes = plt.subplots(2, len(FIGURE_FILES), figsize=(4.2 * len(FIGURE_FILES), 8.4))
    with tempfile.TemporaryDirectory() as folder:
        for column, (name, body) in enumerate(FIGURE_FILES.items()):
            svg = ('<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
                   f'viewBox="0 0 100 100">{body}</svg>')  # fmt: skip
            png = bytes(resvg_py.svg_to_bytes(svg_string=svg, dpi=96.0, background="#ffffff"))
            axes[0, column].imshow(Image.open(io.BytesIO(png)), extent=(-50, 50, -50, 50))
            axes[0, column].set_title(f"{name}\nresvg's rendering", fontsize=10)
            file = Path(folder) / "file.svg"
            file.write_text(svg)
            drawing = pp.svg_drawing(file, size="document", fills="hatch", pen_width_m=PEN_M)
            for stroke in drawing.strokes:
                axes[1, column].plot(1e3 * stroke[:, 0], 1e3 * stroke[:, 1], lw=0.35,
                                     color="#1a4c8b")  # fmt: skip
            axes[1, column].set_title(
                f"the planned ink: {len(drawing.strokes)} strokes, "
                f"{drawing.ink_length_m():.1f} m", fontsize=10,
            )  # fmt: skip
            for row in (0, 1):
                axes[row, column].set_xlim(-50, 50)
                axes[row, column].set_ylim(-50, 50)
                axes[row, column].set_aspect("equal")
                axes[row, column].set_xticks([])
                axes[row, column].set_yticks([])
    fig.suptitle("--fills hatch at a 0.5 mm pen: what the browser shows, what the pen draws")
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--files", type=int, default=40)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--figure", type=Path, help="render beside ink for three files")
    args = parser.parse_args()
    import pandapen as pp

    rng = np.random.default_rng(args.seed)
    passed, rows = 0, []
    with tempfile.TemporaryDirectory() as folder:
        for index in range(args.files):
            svg, fills = random_file(rng)
            path = Path(folder) / f"file{index}.svg"
            path.write_text(svg)
            try:
                drawing = pp.svg_drawing(path, size="document", fills="hatch", pen_width_m=PEN_M)
            except pp.PandapenError as error:
                print(f"file {index:2d}: {error}")
                continue
            page, filled, ink = rendered(svg), rendered(fills), drawn(drawing.strokes)
            inside = ~grown(~filled, 1)
            covered = float((ink & inside).sum() / inside.sum()) if inside.any() else 1.0
            stray = float((ink & ~grown(page, 4)).sum() / max(ink.sum(), 1))
            ok = covered >= 0.95 and stray < 0.02
            passed += ok
            rows.append((covered, stray))
            verdict = "ok" if ok else "FAIL"
            print(f"file {index:2d}: {len(drawing.strokes):4d} strokes, covered "
                  f"{covered:6.1%}, ink off the geometry {stray:5.2%} {verdict}")  # fmt: skip
    covered_all = np.array([r[0] for r in rows])
    stray_all = np.array([r[1] for r in rows])
    print(f"{passed} of {len(rows)} files within both bounds; covered: median "
          f"{np.median(covered_all):.1%}, lowest {covered_all.min():.1%}; ink off: median "
          f"{np.median(stray_all):.2%}, highest {stray_all.max():.2%}")  # fmt: skip
    if args.figure is not None:
        figure(args.figure)
    return 0


if __name__ == "__main__":
    sys.exit(main())
