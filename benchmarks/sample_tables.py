"""A drawing's samples as Parquet against CSV: their size, and what reading them costs.

One drawing (``--text``, or a disc 100 mm across hatched with ``--lines`` lines) is
planned once by ``pandapen draw`` at 1 kHz with ``--table csv``; its samples are then
written as Parquet in a copy of the folder (the same values,
``sample_table.write_samples``). For each folder: the samples' file size, and ``pandapen
check FOLDER`` (which reads the samples, the moves and drawing.json, and checks them for
the robot) run ``--repeats`` times as a process of its own: the medians of its wall time,
CPU and peak resident memory, and the ratios Parquet / CSV, measured in one run.

Run: ``python benchmarks/sample_tables.py [--text T | --lines N] [--repeats 3]``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import tempfile
from pathlib import Path

from trees import ROOT, run_pandapen

from pandapen.io import read_samples, write_samples

DISC = (
    '<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
    'viewBox="0 0 100 100"><circle cx="50" cy="50" r="50" fill="black"/></svg>'
)


def drawn(out: Path, arguments: argparse.Namespace) -> tuple[Path, Path]:
    """The drawing planned once, as a CSV folder and as a Parquet copy of it."""
    if arguments.lines:
        svg = out / "disc.svg"
        svg.write_text(DISC)
        source = [str(svg), "--width", "0.1", "--hatch-spacing", f"{100.0 / arguments.lines:g}"]
    else:
        source = ["--text", arguments.text, "--height", "0.04"]
    csv = out / "csv"
    ran = run_pandapen(
        ROOT, ["draw", *source, "--robot", "fr3", "--table", "csv", "--no-plot", "--out", str(csv)]
    )
    if ran.exit_code != 0:
        raise SystemExit(f"draw failed:\n{ran.printed}")
    parquet = Path(shutil.copytree(csv, out / "parquet"))
    header, table = read_samples(csv / "drawing.csv")
    write_samples(parquet / "drawing.parquet", header, table)
    (parquet / "drawing.csv").unlink()
    described = json.loads((parquet / "drawing.json").read_text())
    described["sample_table"] = "drawing.parquet"
    (parquet / "drawing.json").write_text(json.dumps(described, indent=2) + "\n")
    return csv, parquet


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--text", default="HELLO WORLD", help="The text drawn (40 mm high).")
    parser.add_argument("--lines", type=int, default=0, help="A 100 mm disc hatched instead.")
    parser.add_argument("--repeats", type=int, default=3)
    arguments = parser.parse_args()
    with tempfile.TemporaryDirectory() as out:
        folders = drawn(Path(out), arguments)
        rows = {}
        for folder in folders:
            name = "drawing.csv" if folder.name == "csv" else "drawing.parquet"
            runs = [run_pandapen(ROOT, ["check", str(folder)]) for _ in range(arguments.repeats)]
            if any(ran.exit_code != 0 for ran in runs):
                raise SystemExit(f"check {folder.name} failed:\n{runs[0].printed}")
            rows[folder.name] = (
                (folder / name).stat().st_size / 1e6,
                statistics.median(ran.wall_s for ran in runs),
                statistics.median(ran.cpu_s for ran in runs),
                statistics.median(ran.peak_memory_gb for ran in runs),
            )
        samples = len(read_samples(folders[0] / "drawing.csv", columns=("t",))[1])
    print(f"{samples} samples at 1 kHz; pandapen check, medians of {arguments.repeats}")
    print(f"{'':8} {'file [MB]':>10} {'wall [s]':>9} {'CPU [s]':>8} {'memory [GB]':>12}")
    for name, (size, wall, cpu, memory) in rows.items():
        print(f"{name:8} {size:10.1f} {wall:9.2f} {cpu:8.2f} {memory:12.3f}")
    ratios = [p / c for p, c in zip(rows["parquet"], rows["csv"], strict=True)]
    print(f"{'ratio':8} {ratios[0]:10.2f} {ratios[1]:9.2f} {ratios[2]:8.2f} {ratios[3]:12.2f}")


if __name__ == "__main__":
    main()
