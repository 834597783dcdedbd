"""A photograph hatched by tone: its lines, ink and time, and a figure beside the picture.

    python benchmarks/picture.py [PICTURE] [--width 0.15] [--spacing-mm 2] [--figure PNG]

Without PICTURE, matplotlib's sample photograph (grace_hopper.jpg). Nothing is planned:
the time is the constant-speed estimate (``estimate_duration``) at 0.05 and 0.1 m/s.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("picture", nargs="?", type=Path)
    parser.add_argument("--width", type=float, default=0.15)
    parser.add_argument("--spacing-mm", type=float, default=None)
    parser.add_argument("--figure", type=Path)
    args = parser.parse_args()
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import cbook

    import pandapen as pp

    source = args.picture or Path(cbook.get_sample_data("grace_hopper.jpg", asfileobj=False))
    spacing = None if args.spacing_mm is None else args.spacing_mm * 1e-3
    began = time.perf_counter()
    drawing = pp.picture_drawing(source, width_m=args.width, line_spacing_m=spacing)
    took = time.perf_counter() - began
    print(drawing.notes[0])
    ink, travel = drawing.ink_length_m(), drawing.travel_length_m()
    print(f"read and ordered in {took:.1f} s: {len(drawing.strokes)} strokes, ink "
          f"{ink:.1f} m, pen-up travel {travel:.1f} m")  # fmt: skip
    for speed in (0.05, 0.1):
        timing = pp.StrokeTiming(pen_speed_m_s=speed, rate_hz=1000.0)
        estimate = pp.estimate_duration(pp.Board(), drawing, timing)
        print(f"  at {speed:g} m/s: about {estimate.duration_s:.0f} s at constant pen speed")
    if args.figure is not None:
        fig, (left, right) = plt.subplots(1, 2, figsize=(11, 6.4))
        left.imshow(plt.imread(source), cmap="gray")
        left.set_title("the picture")
        for stroke in drawing.strokes:
            right.plot(1e3 * stroke[:, 0], 1e3 * stroke[:, 1], color="#1a4c8b", lw=0.3)
        right.set_aspect("equal")
        right.set_title(f"the ink: {len(drawing.strokes)} strokes, {drawing.ink_length_m():.0f} m")
        right.set_xlabel("board right u [mm]")
        right.set_ylabel("board up v [mm]")
        left.set_axis_off()
        fig.tight_layout(pad=1.5)
        fig.savefig(args.figure, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
