"""The pen-force law on misplaced boards: a word planned on three boards, replayed in MuJoCo.

For each board (the seed's vertical one, a 45 deg desk, a table) the word is planned once
(``pandapen draw``, time-optimal at 1 kHz, the default soft landing) and replayed with the
law against the board moved along its normal by -5, -2, 0, +2, +5 mm and tilted 2 deg
(``pandapen simulate --board-offset --board-tilt-error``). Prints one row per replay: the
median force while drawing, the whole replay's peak (landings included), the share of the
drawing in contact, the ink's largest error in the board's plane, and whether the issue's
bounds hold (median within 0.5 N of 5 N, peak under 10 N, contact at least 95%, ink within
0.5 mm).

    python benchmarks/force_law.py [--text HI] [--robot panda] [--timing optimal]
        [--touch-speed MM_S]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

BOARDS = {
    "vertical (seed)": [],
    "desk 45 deg": ["--board-origin", "0.55,0,0.3", "--board-normal", "-1,0,1",
                    "--board-up", "1,0,1"],
    "table z=0.05": ["--board-origin", "0.5,0,0.05", "--board-normal", "0,0,1",
                     "--board-up", "1,0,0"],
}  # fmt: skip
CASES = [(-5.0, 0.0), (-2.0, 0.0), (0.0, 0.0), (2.0, 0.0), (5.0, 0.0), (0.0, 2.0)]


def pandapen(*args: str) -> dict[str, Any]:
    command = [sys.executable, "-c", "from pandapen_cli.main import main; main()", *args]
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SystemExit(f"pandapen {' '.join(args)} failed: {done.stderr.strip()[-300:]}")
    return dict(json.loads(done.stdout))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--text", default="HI")
    parser.add_argument("--robot", default="panda")
    parser.add_argument("--timing", default="optimal", choices=["optimal", "constant"])
    parser.add_argument("--touch-speed", default=None, help="draw's --touch-speed [mm/s]")
    args = parser.parse_args()
    held = total = 0
    touch = [] if args.touch_speed is None else ["--touch-speed", args.touch_speed]
    print(
        f"'{args.text}' 40 mm high at 5 N on a {args.robot}, {args.timing} timing at 1 kHz"
        + ("" if args.touch_speed is None else f", touch speed {args.touch_speed} mm/s")
    )
    print(f"{'board':16} {'offset':>7} {'tilt':>5} {'median':>8} {'peak':>8} {'contact':>8} "
          f"{'ink':>8}  holds")  # fmt: skip
    with tempfile.TemporaryDirectory() as tmp:
        for name, board in BOARDS.items():
            folder = Path(tmp) / name.split()[0]
            pandapen(
                "draw", "--text", args.text, "--height", "0.04", "--timing", args.timing,
                "--robot", args.robot, *board, *touch, "--no-plot", "--json", "--out",
                str(folder),
            )  # fmt: skip
            for offset, tilt in CASES:
                r = pandapen(
                    "simulate", str(folder), "--board-offset", str(offset),
                    "--board-tilt-error", str(tilt), "--force-law", "--no-plot", "--json",
                )  # fmt: skip
                ok = (
                    abs(r["force_median_N"] - 5.0) <= 0.5
                    and r["force_peak_N"] < 10.0
                    and r["drawing_contact_share"] >= 0.95
                    and r["ink_in_plane_max_m"] <= 0.5e-3
                )
                held, total = held + ok, total + 1
                print(
                    f"{name:16} {offset:+6.0f}mm {tilt:4.0f}° {r['force_median_N']:7.2f}N "
                    f"{r['force_peak_N']:7.1f}N {r['drawing_contact_share']:8.1%} "
                    f"{r['ink_in_plane_max_m'] * 1e3:6.2f}mm  {'yes' if ok else 'no'}"
                )
    print(f"{held} of {total} replays hold every bound")


if __name__ == "__main__":
    main()
