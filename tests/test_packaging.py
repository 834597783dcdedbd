"""The wheel carries the library, the CLI, the URDF and the limits table, found once installed."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_wheel_ships_the_urdf_and_an_installed_copy_finds_it(tmp_path: Path) -> None:
    wheels = tmp_path / "wheels"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--quiet",
            "--no-deps",
            "-w",
            str(wheels),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
    )
    (wheel,) = wheels.glob("pandapen-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    assert "pandapen_urdf/panda_pen.urdf" in names
    assert "pandapen/__init__.py" in names
    assert "pandapen_cli/main.py" in names
    assert "pandapen/robot/data/panda_joint_limits.csv" in names
    assert "pandapen/viz/feasibility.py" in names

    target = tmp_path / "site"
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-deps",
            "--target",
            str(target),
            str(wheel),
        ],
        check=True,
        capture_output=True,
    )
    probe = (
        "import pandapen, pandapen_urdf\n"
        f"assert pandapen.__file__.startswith({str(target)!r}), pandapen.__file__\n"
        "model = pandapen.load_model()\n"
        "assert pandapen.published_limits().jerk_max_rad_s3[1] == 3750.0\n"
        "print(model.pen_tip_pose(model.seed_start())[0][2])\n"
    )
    env = {**os.environ, "PYTHONPATH": str(target)}
    done = subprocess.run(
        [sys.executable, "-c", probe],
        capture_output=True,
        text=True,
        env=env,
        cwd=tmp_path,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert abs(float(done.stdout) - 0.8195) < 1e-12


def test_the_top_level_holds_the_library_api_and_no_command_line_helpers() -> None:
    import pandapen

    assert all(hasattr(pandapen, name) for name in pandapen.__all__)
    assert len(pandapen.__all__) == len(set(pandapen.__all__))
    # Helpers of the command line and internals live in their modules, not at the top.
    for module, name in [
        ("tracking", "condition_band"),
        ("viz", "require_viewer"),
        ("io", "prepare_output_dir"),
        ("io", "OutputSet"),
        ("tracking", "solve_start"),
        ("checks", "trajectory_rates"),
    ]:
        assert name not in pandapen.__all__
        assert hasattr(__import__(f"pandapen.{module}", fromlist=[name]), name)
