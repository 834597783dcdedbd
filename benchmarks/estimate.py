"""How close the preview's estimate comes to the plan's time, over drawings and boards.

The drawings and boards of ``drawable.py`` (every SVG of examples/svg, its outlines, and
two texts, 0.08 and 0.20 m wide, on thirteen boards where people put boards), planned as
``pandapen draw`` plans them by default (constant pen speed, 1 kHz, the soft landing over
a typed board's 5 mm band); for each feasible plan, the estimate ``pandapen draw
--preview`` prints (``estimate_duration``) against the plan's own time. Prints one line
per case and the share within 10%.

    python benchmarks/estimate.py [--jobs N] [--quick]
"""

from __future__ import annotations

import argparse
import statistics
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from drawable import BOARDS, BoardCase, drawings


def estimate_case(case: tuple[str, str, float, BoardCase]) -> tuple[str, str, float, float, float]:
    """(board, drawing, width, estimate [s], plan [s]); the plan NaN when refused."""
    import pandapen as pp

    kind, what, width, board_case = case
    board = pp.Board(board_case.origin, board_case.normal, board_case.up)
    timing = pp.StrokeTiming(rate_hz=1000.0, touch_band_m=0.005)
    if kind == "svg":
        drawing = pp.svg_drawing(what, width_m=width, fills="outline")
    else:
        drawing = pp.text_drawing(what, width_m=width)
    estimate = pp.estimate_duration(board, drawing, timing).duration_s
    try:
        plan = pp.plan_drawing(drawing, board, timing)
        planned = plan.path.duration_s if plan.feasible else float("nan")
    except pp.PandapenError:
        planned = float("nan")
    name = Path(what).name if kind == "svg" else repr(what)
    return board_case.name, name, width, estimate, planned


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="every third drawing")
    arguments = parser.parse_args()
    cases = [(*d, b) for b in BOARDS for d in drawings(arguments.quick)]
    with ProcessPoolExecutor(arguments.jobs) as pool:
        results = list(pool.map(estimate_case, cases))
    ratios = []
    for board, name, width, estimate, planned in results:
        if planned == planned:  # feasible
            ratios.append(estimate / planned)
            shown = f"plan {planned:8.2f} s  estimate/plan {estimate / planned:5.3f}"
        else:
            shown = "refused"
        print(f"{board:26} {name:18} {width:.2f} m  estimate {estimate:8.2f} s  {shown}")
    within = sum(1 for r in ratios if abs(r - 1.0) <= 0.10)
    print(
        f"{within} of {len(ratios)} feasible plans take within 10% of the estimate's time; "
        f"estimate/plan median {statistics.median(ratios):.3f}, "
        f"from {min(ratios):.3f} to {max(ratios):.3f}"
    )


if __name__ == "__main__":
    main()
