"""The CPU ``pandapen draw`` costs against an earlier revision's, measured in one run.

The 16-character text "Sphinx of quartz" 30 mm high and a 64-character text in four
lines at the same width, time-optimal (the figures and files included), each run by this
checkout and by a revision's source (a temporary git worktree), alternating so that both
see the same load of a shared machine; medians and their ratio.

Run: ``python benchmarks/planning_cpu.py [--against REVISION] [--repeats N]``; the
default revision, 5b781e1, is the one issue 21 measured its planning costs on.
"""

from __future__ import annotations

import argparse
import statistics

from drawing_speed import draw_cases, process_cpu_s
from trees import ROOT, revision_tree


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", default="5b781e1")
    parser.add_argument("--repeats", type=int, default=3)
    arguments = parser.parse_args()
    cases = draw_cases()
    with revision_tree(arguments.against) as earlier:
        trees = {arguments.against: earlier, "this checkout": ROOT}
        times: dict[tuple[str, str], list[float]] = {
            (tree, case): [] for tree in trees for case in cases
        }
        for _ in range(arguments.repeats):
            for case, words in cases.items():
                for tree, path in trees.items():
                    times[(tree, case)].append(process_cpu_s(words, path))
    for case in cases:
        before = statistics.median(times[(arguments.against, case)])
        now = statistics.median(times[("this checkout", case)])
        print(
            f"pandapen draw, {case}: {before:5.2f} s CPU at {arguments.against}, "
            f"{now:5.2f} s now ({now / before:.2f}x; medians of {arguments.repeats})"
        )


if __name__ == "__main__":
    main()
