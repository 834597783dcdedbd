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
import resource
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TEXT = "Sphinx of quartz"
FOUR_LINES = "Sphinx of quartz\njudge my vow, so\npack my box with\nfive dozen jugs."
CASES = {
    "16 characters": ["draw", "--text", TEXT, "--height", "0.03", "--timing", "optimal"],
    "64 characters": ["draw", "--text", FOUR_LINES, "--width", "0.2669", "--timing", "optimal"],
}
RUN = "import sys; sys.argv[0] = 'pandapen'; from pandapen_cli.main import main; main()"


def cpu_s(tree: Path, arguments: list[str]) -> float:
    """CPU (user + system) of one ``pandapen`` process run from a source tree [s]."""
    environment = {"PYTHONPATH": f"{tree / 'src'}:{tree / 'cli'}", "PATH": "/usr/bin:/bin"}
    with tempfile.TemporaryDirectory() as out:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run(
            [sys.executable, "-c", RUN, *arguments, "--out", out],
            env=environment, check=True, capture_output=True,
        )  # fmt: skip
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--against", default="5b781e1")
    parser.add_argument("--repeats", type=int, default=3)
    arguments = parser.parse_args()
    with tempfile.TemporaryDirectory() as folder:
        earlier = Path(folder) / "earlier"
        subprocess.run(
            ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(earlier),
             arguments.against],
            check=True, capture_output=True,
        )  # fmt: skip
        try:
            trees = {arguments.against: earlier, "this checkout": ROOT}
            times: dict[tuple[str, str], list[float]] = {
                (tree, case): [] for tree in trees for case in CASES
            }
            for _ in range(arguments.repeats):
                for case, words in CASES.items():
                    for tree, path in trees.items():
                        times[(tree, case)].append(cpu_s(path, words))
        finally:
            subprocess.run(
                ["git", "-C", str(ROOT), "worktree", "remove", "--force", str(earlier)],
                check=False, capture_output=True,
            )  # fmt: skip
    for case in CASES:
        before = statistics.median(times[(arguments.against, case)])
        now = statistics.median(times[("this checkout", case)])
        print(
            f"pandapen draw, {case}: {before:5.2f} s CPU at {arguments.against}, "
            f"{now:5.2f} s now ({now / before:.2f}x; medians of {arguments.repeats})"
        )


if __name__ == "__main__":
    main()
