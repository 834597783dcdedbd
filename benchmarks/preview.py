"""The preview of a file of many short paths: ``pandapen draw FILE --preview``'s time.

An SVG of ``--paths`` two-point paths (1 to 5 mm long, anywhere on a 100 mm page, drawn
from a fixed seed, as a generator writes them), previewed by this checkout and by a
revision's source (a temporary git worktree), alternately, ``--repeats`` times each:
the medians of each process's wall time and CPU, their ratio, and each preview's own
line (strokes, travel, estimate). Issue 31's figures: 500 such paths planned in 49 s,
2000 in 255 s, 10,000 did not finish in 30 minutes.

Run: ``python benchmarks/preview.py [--paths N] [--repeats K] [--against REVISION]``;
the default revision, 6aeaa49, is the last before the windowed order of large drawings.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

import numpy as np
from trees import ROOT, revision_tree, run_pandapen


def paths_svg(count: int, seed: int = 0) -> str:
    """An SVG of ``count`` two-point paths, 1 to 5 mm long, on a 100 mm page."""
    rng = np.random.default_rng(seed)
    lines = []
    for _ in range(count):
        x, y = rng.uniform(5.0, 95.0, 2)
        angle, length = rng.uniform(0.0, np.pi), rng.uniform(1.0, 5.0)
        x1, y1 = x + length * np.cos(angle), y + length * np.sin(angle)
        lines.append(f'<path d="M{x:.3f},{y:.3f} L{x1:.3f},{y1:.3f}"/>')
    return (
        '<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
        'viewBox="0 0 100 100"><g stroke="black" fill="none">' + "".join(lines) + "</g></svg>"
    )


def previewed(tree: Path, svg: Path) -> tuple[float, float, str]:
    """Wall time [s], CPU [s] and the estimate's line of one preview."""
    ran = run_pandapen(tree, ["draw", str(svg), "--preview"])
    if ran.exit_code != 0:
        raise SystemExit(f"{tree}: the preview failed:\n{ran.printed}")
    return ran.wall_s, ran.cpu_s, " / ".join(ran.printed.strip().splitlines())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--paths", type=int, default=10_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--against", default="6aeaa49")
    options = parser.parse_args()
    runs: dict[str, list[tuple[float, float, str]]] = {options.against: [], "now": []}
    with tempfile.TemporaryDirectory() as folder, revision_tree(options.against) as earlier:
        svg = Path(folder) / "paths.svg"
        svg.write_text(paths_svg(options.paths))
        for _ in range(options.repeats):
            runs[options.against].append(previewed(earlier, svg))
            runs["now"].append(previewed(ROOT, svg))
    print(f"{options.paths} two-point paths, --preview, medians of {options.repeats}:")
    medians = {}
    for name, found in runs.items():
        wall = statistics.median(r[0] for r in found)
        cpu = statistics.median(r[1] for r in found)
        medians[name] = wall
        label = "this checkout" if name == "now" else name
        print(f"  {label:14s} {wall:6.2f} s ({cpu:6.2f} s CPU): {found[0][2]}")
    print(f"  this checkout / {options.against}: {medians['now'] / medians[options.against]:.2f}x")


if __name__ == "__main__":
    main()
