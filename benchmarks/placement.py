"""Placement: candidates per second on 1 and 2 workers, and what a refusal suggests.

1. ``pandapen.place`` screening the default region (135 vertical boards) for a 0.12 m
   logo, on one process and on a pool of two (medians of three; ``full=0``: the
   screening alone, the pool's start included).
2. A broad set of drawings (the example SVGs and text) on boards draw refuses (too low,
   too far, too near, beside the robot, turned away): for each refusal, the nearby change
   ``nearest_board`` names, planned again to check it draws, and whether ``place`` over a
   region around the asked board finds a board that draws.

Run: ``python benchmarks/placement.py [--repeats N] [--skip-refusals]``.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import pandapen as pp

EXAMPLES = Path(__file__).parent.parent / "examples" / "svg"
TIMING = pp.StrokeTiming(rate_hz=50.0)
REFUSED_BOARDS = [
    ("low wall", pp.board_at((0.45, 0.0, 0.3), 0.0)),
    ("near wall", pp.board_at((0.3, 0.0, 0.45), 0.0)),
    ("far wall", pp.board_at((0.8, 0.0, 0.6), 0.0)),
    ("high wall", pp.board_at((0.5, 0.0, 1.0), 0.0)),
    ("low desk", pp.board_at((0.45, 0.2, 0.05), 90.0)),
    ("beside, low", pp.board_at((0.1, 0.5, 0.25), 0.0)),
]


def candidates_per_second(repeats: int) -> None:
    drawing = pp.svg_drawing(EXAMPLES / "logo.svg", width_m=0.12)
    region = pp.PlacementRegion()
    count = len(pp.planning.placement.candidates(region))
    rates = {}
    for workers in (1, 2):
        times = []
        for _ in range(repeats):
            start = time.perf_counter()
            pp.place(drawing, region, TIMING, full=0, jobs=workers, from_rad=None)
            times.append(time.perf_counter() - start)
        rates[workers] = count / statistics.median(times)
        print(
            f"place, screening {count} boards on {workers} worker(s): "
            f"{rates[workers]:.1f} candidates/s (median of {repeats}, process start included)"
        )
    print(f"  ratio 2 workers / 1: {rates[2] / rates[1]:.2f}")


def refusals() -> None:
    drawings = [
        (svg.stem, pp.svg_drawing(svg, width_m=0.12)) for svg in sorted(EXAMPLES.glob("*.svg"))
    ] + [("text", pp.text_drawing("pandapen", height_m=0.03))]
    refused = suggested = verified = placed = placed_and_suggested = 0
    for name, drawing in drawings:
        for where, board in REFUSED_BOARDS:
            try:
                plan = pp.plan_drawing(drawing, board, TIMING)
                feasible = plan.feasible
            except pp.PandapenError:
                feasible = False
            if feasible:
                continue
            refused += 1
            change = pp.nearest_board(drawing, board, TIMING, max_plans=3)
            works = False
            if change is not None:
                suggested += 1
                try:
                    works = pp.plan_drawing(drawing, change.board, TIMING).feasible
                except pp.PandapenError:
                    works = False
                verified += works
            x, y, z = board.origin_in_world
            region = pp.PlacementRegion(
                kind="free", x_m=(x - 0.1, x + 0.1), y_m=(y, y), z_m=(z - 0.1, z + 0.1),
                step_m=0.05, tilt_deg=(0.0, 90.0), tilt_step_deg=30.0,
            )  # fmt: skip
            found = pp.place(drawing, region, TIMING, full=3, jobs=2).best is not None
            placed += found
            placed_and_suggested += found and works
            print(
                f"  {name:10s} {where:12s} refused; nearby: "
                f"{'none' if change is None else change.description}"
                f"{' (draws)' if works else ''}; place finds one: {found}"
            )
    print(
        f"refusals: {refused}; a nearby change named for {suggested}, of which {verified} "
        f"draw; place finds a board for {placed}, and the named change draws in "
        f"{placed_and_suggested} of those"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--skip-refusals", action="store_true")
    arguments = parser.parse_args()
    candidates_per_second(arguments.repeats)
    if not arguments.skip_refusals:
        refusals()


if __name__ == "__main__":
    main()
