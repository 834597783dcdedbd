"""Planning on one process against a pool: ``pandapen draw --jobs 1`` and ``--jobs 2``.

Once the start is found, a plan's independent jobs run on the local pool: the
time-optimal law's pieces (TOPP-RA, then the rates their samples would reach) and the
approach and the retreat. The drawings: the 16-character text of ``drawing_speed.py``
30 mm high, time-optimal at 1 kHz, its 64-character sibling in four lines, and the
example logo at constant speed (its moves alone run on the pool). Each process's wall
time and CPU (its own and its workers', from ``wait4``), medians of ``--repeats`` runs
taken in turn, and whether both wrote the same files byte for byte.

Run: ``python benchmarks/planning_jobs.py [--repeats 3] [--jobs 2]``.
"""

from __future__ import annotations

import argparse
import filecmp
import statistics
import tempfile
from pathlib import Path

from drawing_speed import FOUR_LINES, HEIGHT_M, TEXT
from trees import ROOT, Ran, run_pandapen

CASES = {
    "16 characters, optimal": ["--text", TEXT, "--height", str(HEIGHT_M), "--timing", "optimal",
                               "--rate", "1000"],
    "64 characters, optimal": ["--text", FOUR_LINES, "--height", str(4 * HEIGHT_M),
                               "--timing", "optimal", "--rate", "1000"],
    "logo 0.12 m, constant": [str(ROOT / "examples" / "svg" / "logo.svg"), "--width", "0.12"],
}  # fmt: skip
"""``pandapen draw``'s arguments of each drawing."""


def drawn(arguments: list[str], jobs: int, out: Path) -> Ran:
    """One ``pandapen draw`` on ``jobs`` processes, its files in ``out``."""
    ran = run_pandapen(ROOT, ["draw", *arguments, "--jobs", str(jobs), "--out", str(out)], True)
    if ran.exit_code != 0:
        raise SystemExit(f"pandapen draw {' '.join(arguments)} failed:\n{ran.printed}")
    return ran


def same_files(a: Path, b: Path) -> bool:
    """Whether two folders hold the same files, byte for byte."""
    names = sorted(p.name for p in a.iterdir())
    if names != sorted(p.name for p in b.iterdir()):
        return False
    _, mismatch, errors = filecmp.cmpfiles(a, b, names, shallow=False)
    return not mismatch and not errors


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--jobs", type=int, default=2)
    options = parser.parse_args()
    print(f"pandapen draw --jobs 1 against --jobs {options.jobs}: medians of {options.repeats}")
    for name, arguments in CASES.items():
        runs: dict[int, list[Ran]] = {1: [], options.jobs: []}
        with tempfile.TemporaryDirectory() as folder:
            for k in range(options.repeats):
                for jobs in runs:  # in turn, so that both see the same load
                    runs[jobs].append(drawn(arguments, jobs, Path(folder) / f"{jobs}-{k}"))
            same = same_files(Path(folder) / "1-0", Path(folder) / f"{options.jobs}-0")
        wall = {j: statistics.median(r.wall_s for r in ran) for j, ran in runs.items()}
        cpu = {j: statistics.median(r.cpu_s for r in ran) for j, ran in runs.items()}
        print(
            f"  {name:24s} wall {wall[1]:6.2f} s -> {wall[options.jobs]:6.2f} s "
            f"({wall[options.jobs] / wall[1]:.2f}x), CPU {cpu[1]:6.2f} s -> "
            f"{cpu[options.jobs]:6.2f} s ({cpu[options.jobs] / cpu[1]:.2f}x); "
            f"the same files: {'yes' if same else 'NO'}"
        )


if __name__ == "__main__":
    main()
