"""Robot time against its lower bound, and the CPU planning costs (``make bench``).

The 16-character text "Sphinx of quartz" 30 mm high on the default board, time-optimal at
speed factor 0.5: how long the drawing takes against a lower bound (its ink at the pen
speed, plus each pen-up move, lift, travel and lower, from rest to rest at Franka's
Cartesian limits 1.7 m/s and 13 m/s^2), whether every limit holds at 1 kHz, and how far
the pen strays from the text's polylines; then the CPU ``pandapen draw`` costs (imports and
figures included) for it and for a 64-character text in four lines. Medians of three.
Each drawing's time is also set against a pen plotter's on the same strokes, stroke by
stroke: saxi's planner with its default AxiDraw profile at 0.05 m/s and its fast one at
0.1 m/s (``plotter_model``).

Run: ``python benchmarks/drawing_speed.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import itertools
import math
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
from plotter_model import PROFILES, stroke_times_s
from trees import ROOT, run_pandapen

import pandapen as pp

TEXT = "Sphinx of quartz"
FOUR_LINES = "Sphinx of quartz\njudge my vow, so\npack my box with\nfive dozen jugs."
HEIGHT_M = 0.03
CARTESIAN_SPEED_M_S = 1.7
CARTESIAN_ACCELERATION_M_S2 = 13.0


def rest_to_rest_s(distance_m: float) -> float:
    """The fastest move over a distance from rest to rest at Franka's Cartesian limits [s]."""
    v, a = CARTESIAN_SPEED_M_S, CARTESIAN_ACCELERATION_M_S2
    if distance_m <= v * v / a:
        return 2.0 * math.sqrt(distance_m / a)
    return distance_m / v + v / a


def lower_bound_s(drawing: pp.Drawing, timing: pp.StrokeTiming) -> float:
    """Ink at the pen speed, plus each lift, travel and lower at the Cartesian limits [s].

    The hops rise as high as the timing has them (``hop_height_m``), the first lowering
    and the last lift the whole lift.
    """
    from pandapen.path.hops import hop_height_m

    strokes = drawing.strokes
    hops = 0.0
    for a, b in itertools.pairwise(strokes):
        jump = float(np.linalg.norm(b[0] - a[-1]))
        height = hop_height_m(jump, timing.lift_m, timing.touch_band_m, timing.hop_m)
        hops += rest_to_rest_s(jump) + 2 * rest_to_rest_s(height)
    ink = drawing.ink_length_m() / timing.pen_speed_m_s
    return ink + hops + 2 * rest_to_rest_s(timing.lift_m)


def ink_error_m(plan: pp.Plan, drawing: pp.Drawing) -> float:
    """Farthest a pen-down sample of the trace lies from the drawing's polylines [m]."""
    path, board = plan.path, plan.board
    down = path.pen_down
    local, _ = board.to_board(plan.trace.pen_tip_in_world[down])
    worst = 0.0
    segments = [(s[:-1], s[1:]) for s in drawing.strokes]
    a = np.concatenate([p for p, _ in segments])
    b = np.concatenate([q for _, q in segments])
    for chunk in np.array_split(local, max(1, len(local) // 500)):
        d = b - a
        t = np.clip(
            np.einsum("kij,ij->ki", chunk[:, None, :] - a[None], d) / np.einsum("ij,ij->i", d, d),
            0.0,
            1.0,
        )
        nearest = a[None] + t[..., None] * d[None]
        worst = max(
            worst, float(np.linalg.norm(chunk[:, None, :] - nearest, axis=2).min(axis=1).max())
        )
    return worst


LEVERS = {
    "defaults": {},
    "hops sized from 2 mm (--hop 2)": {"hop_m": 0.002},
    "and corners within the plotter's own cornering (--corner-tolerance 0.127)": {
        "hop_m": 0.002, "corner_tolerance_m": 1.27e-4,
    },
}  # fmt: skip
"""The robot-time levers, each measured on its own line: the library's defaults, the hops
sized to their jumps, and the strokes' corners cut as far as saxi's default cornering."""


def drawing_figures(
    pen_speed_m_s: float, speed_factor: float, repeats: int, lever: str = "defaults"
) -> float:
    """The drawing's time against the bound, its feasibility at 1 kHz and its ink error.

    Returns:
        The drawing's time [s].
    """
    drawing = pp.text_drawing(TEXT, height_m=HEIGHT_M)
    timing = pp.StrokeTiming(
        law="optimal", speed_factor=speed_factor, pen_speed_m_s=pen_speed_m_s, rate_hz=1000.0,
        **LEVERS[lever],
    )  # fmt: skip
    cpu, plan = [], None
    for _ in range(repeats):
        start = time.process_time()
        plan = pp.plan_drawing(drawing, timing=timing)
        plan.feasibility  # noqa: B018 (the checks are part of planning)
        cpu.append(time.process_time() - start)
    assert plan is not None
    bound = lower_bound_s(drawing, timing)
    duration = plan.path.duration_s
    print(
        f"'{TEXT}' pen {pen_speed_m_s:g} m/s, k={speed_factor:g}, {lever}: {duration:6.2f} s "
        f"against a bound of {bound:5.2f} s = {duration / bound:4.2f}x; every limit at 1 kHz "
        f"{'holds' if plan.feasible else 'BROKEN: ' + str(plan.first_failure)}; ink within "
        f"{ink_error_m(plan, drawing) * 1e3:.3f} mm; "
        f"library planning {statistics.median(cpu):.2f} s CPU"
    )
    name = "default" if pen_speed_m_s <= PROFILES["default"].down_speed_m_s else "fast"
    plotter = stroke_times_s(list(drawing.strokes), PROFILES[name])
    arm = arm_stroke_times_s(plan)
    print(
        f"  against saxi's {name} AxiDraw profile on the same strokes: {sum(plotter):.2f} s, "
        f"the arm {duration / sum(plotter):.2f}x; stroke by stroke (the move to it, then "
        "it), arm / plotter [s]:"
    )
    pairs = enumerate(zip(arm, plotter, strict=True))
    cells = [f"{k + 1:2d} {a:4.2f}/{b:4.2f}" for k, (a, b) in pairs]
    for row in range(0, len(cells), 6):
        print("    " + "  ".join(cells[row : row + 6]))
    return duration


def arm_stroke_times_s(plan: pp.Plan) -> list[float]:
    """Each stroke's share of the drawing's time: the pen-up moves to it, then it [s].

    The last lift goes to the last stroke.
    """
    stroke = np.asarray(plan.path.stroke).copy()
    following = int(stroke.max())
    for k in range(len(stroke) - 1, -1, -1):  # a pen-up sample belongs to the next stroke
        if stroke[k] >= 0:
            following = int(stroke[k])
        else:
            stroke[k] = following
    assert plan.timing is not None
    counts = np.bincount(stroke, minlength=following + 1)
    return [float(c) / plan.timing.rate_hz for c in counts]


def vpype_order(drawing: pp.Drawing, two_opt: bool) -> list[np.ndarray]:
    """The drawing's strokes merged and sorted by vpype's own linesort (with --two-opt)."""
    import vpype
    import vpype_cli  # type: ignore[import-untyped]

    lines = vpype.LineCollection([s[:, 0] + 1j * s[:, 1] for s in drawing.strokes])
    pipeline = "linemerge --tolerance 0.0001 linesort" + (" --two-opt" if two_opt else "")
    document = vpype_cli.execute(pipeline, vpype.Document(lines))
    return [np.column_stack([line.real, line.imag]) for line in document.layers[1]]


def order_figures() -> None:
    """Pen-up hops' length and time cost: pandapen's order against vpype's linesort."""
    from pandapen.drawing import order_strokes
    from pandapen.drawing.order import order_time_s

    examples = Path(__file__).parent.parent / "examples" / "svg"
    drawings = [
        ("16 characters", pp.text_drawing(TEXT, height_m=HEIGHT_M)),
        ("64 characters", pp.text_drawing(FOUR_LINES, height_m=4 * HEIGHT_M)),
    ] + [(svg.stem, pp.svg_drawing(svg, width_m=0.2)) for svg in sorted(examples.glob("*.svg"))]

    def figures(strokes: list[np.ndarray]) -> str:
        hops = sum(float(np.linalg.norm(b[0] - a[-1])) for a, b in itertools.pairwise(strokes))
        return f"{hops * 1e3:7.1f} mm {order_time_s(strokes):6.2f} s"

    print(
        "stroke order from the strokes shuffled and flipped (seed 0): the hops' length and "
        "time cost (pandapen.drawing.order.hop_time_s)"
    )
    print(f"  {'drawing':16s} {'vpype linesort':>18s} {'--two-opt':>18s} {'pandapen':>18s}")
    rng = np.random.default_rng(0)
    for name, drawing in drawings:
        strokes = [drawing.strokes[i] for i in rng.permutation(len(drawing.strokes))]
        strokes = [np.flip(s, axis=0) if rng.random() < 0.5 else s for s in strokes]
        shuffled = pp.drawing_from_polylines(strokes, drawing.source)
        ours = list(order_strokes(shuffled).strokes)
        print(
            f"  {name:16s} {figures(vpype_order(shuffled, False)):>18s} "
            f"{figures(vpype_order(shuffled, True)):>18s} {figures(ours):>18s}"
        )


def screening_figures(repeats: int) -> None:
    """The start search's screening of the 16 characters: whole traces against early stops."""
    from pandapen.path.drawing_path import geometric_path, segments
    from pandapen.planning import drawing_start as search
    from pandapen.planning.start_candidates import ROLLS_RAD, start_candidates

    model = pp.load_model(locked_joints={})
    board, timing = pp.Board(), pp.StrokeTiming(law="optimal")
    drawing = pp.text_drawing(TEXT, height_m=HEIGHT_M)
    pieces = segments(board, drawing, timing)
    coarse = geometric_path(board, drawing, timing, 0.0, search.COARSE_STEP_M, pieces)
    rest = np.array([0.0, -np.pi / 4, 0.0, -3 * np.pi / 4, 0.0, np.pi / 2, np.pi / 4])
    starts = start_candidates(model, board, coarse, ROLLS_RAD, rest, 0)
    arguments = (model, coarse, starts, pieces, timing, rest, 100.0)
    times: dict[bool, list[float]] = {False: [], True: []}
    for _ in range(repeats):
        for early in (False, True):  # alternating, so that both see the same load
            start = time.process_time()
            scored, _, held = search._screen(*arguments, early)
            times[early].append(time.process_time() - start)
    print(
        f"start screening, 16 characters, {len(starts)} starts ({len(scored)} hold, "
        f"{len(held)} run into a bound): whole traces {statistics.median(times[False]):.2f} s "
        f"CPU, stopped early {statistics.median(times[True]):.2f} s"
    )


def draw_cases() -> dict[str, list[str]]:
    """``pandapen draw``'s arguments for the 16 characters and for the 64 at their width."""
    width = pp.text_drawing(TEXT, height_m=HEIGHT_M).size_m[0]
    return {
        "16 characters": ["draw", "--text", TEXT, "--height", str(HEIGHT_M), "--timing", "optimal"],
        "64 characters": [
            "draw", "--text", FOUR_LINES, "--width", f"{width:.4f}", "--timing", "optimal",
        ],
    }  # fmt: skip


def process_cpu_s(arguments: list[str], tree: Path = ROOT) -> float:
    """CPU (user + system) of one ``pandapen`` process run from a source tree [s]."""
    with tempfile.TemporaryDirectory() as out:
        ran = run_pandapen(tree, [*arguments, "--out", out], with_stderr=True)
    if ran.exit_code != 0:
        raise SystemExit(f"{tree}: pandapen {' '.join(arguments)} failed:\n{ran.printed}")
    return ran.cpu_s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--skip-drawing", action="store_true")
    arguments = parser.parse_args()
    repeats = arguments.repeats
    order_figures()
    if not arguments.skip_drawing:
        for lever in LEVERS:
            for pen_speed in (0.05, 0.1):
                half = drawing_figures(pen_speed, 0.5, repeats, lever)
            whole = drawing_figures(0.1, 1.0, 1, lever)
            print(f"  {lever}: at pen 0.1 m/s, k = 1 takes {whole / half:.2f}x of k = 0.5")
    screening_figures(repeats)
    for case, words in draw_cases().items():
        cpu = statistics.median(process_cpu_s(words) for _ in range(repeats))
        print(f"pandapen draw, {case}: {cpu:5.2f} s CPU")


if __name__ == "__main__":
    main()
