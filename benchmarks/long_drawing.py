"""A drawing that lasts: a hatched disc's planning CPU and memory, against a revision's.

A filled disc 100 mm across, hatched with ``--lines`` lines (the hatch spacing its
diameter over them), planned by ``pandapen draw`` at ``--rate`` with its defaults
(constant pen speed 0.05 m/s, the soft landing), by this checkout and by a revision's
source (a temporary git worktree), one after the other: each process's CPU (user and
system) and its peak resident memory, from its own ``wait4``, and the ratios. Issue 31's
figures: 250 lines at 1 kHz took 56 s of CPU and 2.0 GB, 1000 lines at 200 Hz 126 s and
2.4 GB.

Run: ``python benchmarks/long_drawing.py [--lines N] [--rate HZ] [--against REVISION]``;
the default revision, 502e35f, is the last whose constant-speed plans tracked the timed
path step by step.
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from trees import ROOT, revision_tree, run_pandapen

DISC = (
    '<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
    'viewBox="0 0 100 100"><circle cx="50" cy="50" r="50" fill="black"/></svg>'
)


def measured(tree: Path, arguments: list[str]) -> tuple[float, float, str]:
    """CPU [s], peak resident memory [GB] and the summary's samples line of one run."""
    with tempfile.TemporaryDirectory() as out:
        svg = Path(out) / "disc.svg"
        svg.write_text(DISC)
        ran = run_pandapen(tree, ["draw", str(svg), *arguments, "--out", f"{out}/d"], True)
    if ran.exit_code not in (0, 3):
        raise SystemExit(f"{tree}: draw failed:\n{ran.printed}")
    samples = next(
        (line.strip() for line in ran.printed.splitlines() if " samples at " in line), ""
    )
    return ran.cpu_s, ran.peak_memory_gb, samples


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=250)
    parser.add_argument("--rate", type=float, default=1000.0)
    parser.add_argument("--against", default="502e35f")
    options = parser.parse_args()
    spacing_mm = 100.0 / options.lines
    arguments = [
        "--width",
        "0.1",
        "--hatch-spacing",
        f"{spacing_mm:g}",
        "--rate",
        f"{options.rate:g}",
    ]
    with revision_tree(options.against) as earlier:
        before = measured(earlier, arguments)
        now = measured(ROOT, arguments)
    print(f"a disc 100 mm across hatched with {options.lines} lines at {options.rate:g} Hz:")
    print(f"  {now[2]}")
    for name, (cpu, memory, _) in ((options.against, before), ("this checkout", now)):
        print(f"  {name:14s} {cpu:7.1f} s CPU, {memory:5.2f} GB peak resident memory")
    print(f"  this checkout / {options.against}: CPU {now[0] / before[0]:.2f}x, memory "
          f"{now[1] / before[1]:.2f}x")  # fmt: skip


if __name__ == "__main__":
    main()
