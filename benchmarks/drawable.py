"""The share of drawings that draw by default, over boards where people put boards.

Every SVG in examples/svg and two lines of Hershey text, each 0.08 and 0.20 m wide, on
each board of ``BOARDS``: the library's ``plan_drawing`` with its defaults (as ``pandapen
draw`` plans them), its verdict and, when refused, what failed first. Prints one line per
case, the share drawn per board and in all, and the kinds of refusal.

    python benchmarks/drawable.py [--jobs N] [--quick] [--csv FILE]
"""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SVGS = sorted((ROOT / "examples" / "svg").glob("*.svg"))
TEXTS = ("Hello", "pandapen\ndraws")
WIDTHS_M = (0.08, 0.20)


@dataclass(frozen=True)
class BoardCase:
    """A board as a user places it: a name, origin, normal (towards the robot), up."""

    name: str
    origin: tuple[float, float, float]
    normal: tuple[float, float, float]
    up: tuple[float, float, float]


def _tilted(name: str, x: float, z: float, degrees: float) -> BoardCase:
    """A board in front of the robot leaning back by ``degrees`` from vertical (0: a wall)."""
    a = math.radians(degrees)
    return BoardCase(
        name, (x, 0.0, z), (-math.cos(a), 0.0, math.sin(a)), (math.sin(a), 0.0, math.cos(a))
    )


BOARDS = (
    BoardCase("seed board", (0.6735, 0.0, 0.7195), (-1, 0, 0), (0, 0, 1)),
    BoardCase("wall x=0.55 z=0.5", (0.55, 0.0, 0.5), (-1, 0, 0), (0, 0, 1)),
    BoardCase("wall x=0.7 z=0.6", (0.7, 0.0, 0.6), (-1, 0, 0), (0, 0, 1)),
    BoardCase("wall x=0.8 z=0.4", (0.8, 0.0, 0.4), (-1, 0, 0), (0, 0, 1)),
    BoardCase("wall x=0.5 z=0.3", (0.5, 0.0, 0.3), (-1, 0, 0), (0, 0, 1)),
    _tilted("easel 20 deg x=0.6 z=0.5", 0.6, 0.5, 20.0),
    _tilted("desk 45 deg x=0.5 z=0.3", 0.5, 0.3, 45.0),
    _tilted("desk 45 deg x=0.45 z=0.15", 0.45, 0.15, 45.0),
    _tilted("desk 70 deg x=0.5 z=0.2", 0.5, 0.2, 70.0),
    BoardCase("table z=0.05", (0.5, 0.0, 0.05), (0, 0, 1), (1, 0, 0)),
    BoardCase("table z=0.2", (0.45, 0.0, 0.2), (0, 0, 1), (1, 0, 0)),
    BoardCase("beside, left y=0.45", (0.3, 0.45, 0.45), (0, -1, 0), (0, 0, 1)),
    BoardCase("beside, right y=-0.45", (0.3, -0.45, 0.45), (0, 1, 0), (0, 0, 1)),
)


def drawings(quick: bool) -> list[tuple[str, str, float]]:
    """(kind, what, width) of every drawing of the set."""
    found = [("svg", str(path), width) for path in SVGS for width in WIDTHS_M]
    found += [("text", text, width) for text in TEXTS for width in WIDTHS_M]
    return found[::3] if quick else found


def unreachable(board: object, drawing: object, tries: int = 150) -> str | None:
    """A point of the drawing's box no arm pose reaches, pen into the board, or None.

    Nine points (the box's corners, its sides' middles and its centre), each tried with
    random joint-3 values, pen rolls and guesses: a refusal with such a point is real.
    """
    import numpy as np

    import pandapen as pp
    from pandapen.tracking.start import solve_start

    rng = np.random.default_rng(0)
    u0, v0, u1, v1 = drawing.bounds()  # type: ignore[attr-defined]
    for u in (u0, 0.5 * (u0 + u1), u1):
        for v in (v0, 0.5 * (v0 + v1), v1):
            target = board.to_world(np.array([u, v]))  # type: ignore[attr-defined]
            for _ in range(tries):
                q3 = float(rng.uniform(-2.8, 2.8))
                model = pp.load_model(locked_joints={"q3": q3})
                guess = rng.uniform(model.lower_limits_rad, model.upper_limits_rad)
                guess[2] = q3
                rotation = board.pen_rotation(float(rng.uniform(-np.pi, np.pi)))  # type: ignore[attr-defined]
                if solve_start(model, guess, target, rotation) is not None:
                    break
            else:
                return f"({u * 1e3:.0f}, {v * 1e3:.0f}) mm"
    return None


def plan_case(
    case: tuple[str, str, float, BoardCase],
) -> tuple[str, str, float, str, bool, str, float, float]:
    """Plan one drawing on one board with the defaults; its verdict and time."""
    import pandapen as pp

    kind, what, width, board_case = case
    started = time.perf_counter()
    board = pp.Board(board_case.origin, board_case.normal, board_case.up)
    try:
        if kind == "svg":
            drawing = pp.svg_drawing(what, width_m=width, fills="outline")
        else:
            drawing = pp.text_drawing(what, width_m=width)
        plan = pp.plan_drawing(drawing, board)
        feasible, why = plan.feasible, plan.first_failure or ""
        condition = plan.feasibility.conditioning.condition_max
    except pp.PandapenError as error:
        feasible, why, condition = False, str(error), float("nan")
    if not feasible and "drawing" in locals():
        point = unreachable(board, drawing)
        if point is not None:
            why = f"[out of the arm's workspace at {point}] {why}"
    name = Path(what).name if kind == "svg" else repr(what)
    seconds = time.perf_counter() - started
    return board_case.name, name, width, kind, feasible, why, seconds, condition


def reason_kind(why: str) -> str:
    """A refusal's kind, for the tally."""
    if why.startswith("[out of the arm"):
        return "out of the workspace"
    for key in ("collision", "condition", "position", "velocity", "acceleration", "jerk",
                "effort rate", "effort", "no start", "out of reach", "tracking failed",
                "larger than", "within the board"):  # fmt: skip
        if key in why:
            return key
    return why[:60]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="a third of the drawings")
    parser.add_argument("--csv", type=Path, help="write the cases to this CSV file")
    args = parser.parse_args()
    cases = [(*d, board) for board in BOARDS for d in drawings(args.quick)]
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(plan_case, cases))
    per_board: dict[str, list[bool]] = {}
    kinds: Counter[str] = Counter()
    for board, name, width, _, feasible, why, seconds, _ in results:
        per_board.setdefault(board, []).append(feasible)
        if not feasible:
            kinds[reason_kind(why)] += 1
        verdict = "draws" if feasible else f"REFUSED: {why[:150]}"
        print(f"{board:26s} {name:16s} {width:4.2f} m {seconds:5.1f} s  {verdict}")
    print()
    for board, verdicts in per_board.items():
        print(f"{board:26s} {sum(verdicts):3d} / {len(verdicts)}")
    drawn = sum(r[4] for r in results)
    real = sum(1 for r in results if not r[4] and r[5].startswith("[out of the arm"))
    print(f"drawn by default: {drawn} / {len(results)} ({drawn / len(results):.0%}), "
          f"{time.perf_counter() - started:.0f} s with {args.jobs} jobs")  # fmt: skip
    print(f"refused with a point of the drawing no arm pose reaches: {real}; drawn where "
          f"every point is reached: {drawn} / {len(results) - real} "
          f"({drawn / max(len(results) - real, 1):.0%})")  # fmt: skip
    print("refusals by kind: " + ", ".join(f"{k} {n}" for k, n in kinds.most_common()))
    conditions = sorted(r[7] for r in results if r[4])
    if conditions:
        median = conditions[len(conditions) // 2]
        ninety = conditions[int(0.9 * (len(conditions) - 1))]
        print(
            f"the task's condition number over the drawn cases: median {median:.1f}, "
            f"90% below {ninety:.1f}, at most {conditions[-1]:.1f}"
        )
    if args.csv:
        with args.csv.open("w", newline="") as handle:
            writer = csv.writer(handle)
            writer.writerow(
                ["board", "drawing", "width_m", "kind", "feasible", "first_failure", "seconds"]
            )
            writer.writerows(results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
