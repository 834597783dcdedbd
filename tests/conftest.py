"""Fixtures that load the model, trace the seed's circle and plan an FR3 drawing once."""

from __future__ import annotations

import gc
import os
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from click.testing import CliRunner

import pandapen as pp
from pandapen_cli.main import cli


@pytest.fixture(scope="session")
def model() -> pp.PenModel:
    return pp.load_model()


@pytest.fixture(scope="session")
def seed_trace(model: pp.PenModel) -> pp.Trace:
    return pp.trace_circle(model, pp.CircleSpec(radius_m=0.1, period_s=5.0, steps=1000))


@pytest.fixture(scope="session")
def seed_profile(model: pp.PenModel, seed_trace: pp.Trace) -> pp.TorqueProfile:
    return pp.torque_profile(model, seed_trace, pp.Wrench([-5.0, 0.0, 0.0]))


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)


def random_configuration(model: pp.PenModel, rng: np.random.Generator) -> np.ndarray:
    """A random full configuration inside the joint limits, locked joints at their values."""
    q = rng.uniform(model.lower_limits_rad, model.upper_limits_rad)
    for name, value in model.locked_joints:
        q[pp.JOINT_NAMES.index(name)] = value
    return q


TILTED = ("--board-origin", "0.5,0.1,0.45", "--board-normal", "-1,0,1", "--board-up", "1,0,1")
"""The README's board, tilted 45 degrees."""


def drawn_folder(folder: Path, *arguments: str) -> Path:
    """``pandapen draw ARGUMENTS --no-plot --out FOLDER``, which must succeed: the folder."""
    result = CliRunner().invoke(cli, ["draw", *arguments, "--no-plot", "--out", str(folder)])
    assert result.exit_code == 0, result.stderr
    return folder


@pytest.fixture(scope="session")
def fr3_drawing(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return drawn_folder(
        tmp_path_factory.mktemp("fr3"), "--robot", "fr3", "--text", "Hi", "--height", "0.03",
        *TILTED, "--timing", "optimal", "--rate", "1000",
    )  # fmt: skip


@pytest.fixture(scope="session")
def panda_hi(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """ "Hi" 30 mm high on the tilted board at 1 kHz for the Panda (``simulate``'s tests)."""
    return drawn_folder(
        tmp_path_factory.mktemp("panda_hi"), "--text", "Hi", "--height", "0.03", *TILTED,
        "--rate", "1000",
    )  # fmt: skip


def on_a_terminal(arguments: list[str]) -> tuple[str, str]:
    """Run pandapen with stderr on a pseudo-terminal: (stdout, what the terminal showed)."""
    import os
    import pty
    import subprocess
    import sys
    import tempfile

    leader, follower = pty.openpty()
    # stdout to a file, not a pipe: a pipe nobody reads while the terminal is read can
    # fill up (a crowded machine gives a new pipe a single page) and stop the process.
    with tempfile.TemporaryFile(mode="w+") as output:
        process = subprocess.Popen(
            [sys.executable, "-m", "pandapen", *arguments], stdout=output,
            stderr=follower, stdin=subprocess.DEVNULL, text=True,
        )  # fmt: skip
        os.close(follower)
        shown = b""
        while True:
            try:
                chunk = os.read(leader, 4096)
            except OSError:  # the terminal closed: the process is done with it
                break
            if not chunk:
                break
            shown += chunk
        process.wait()
        os.close(leader)
        output.seek(0)
        stdout = output.read()
    assert process.returncode == 0, shown.decode(errors="replace")
    return stdout, shown.decode(errors="replace")


CHROMIUM = shutil.which("chromium")
BROWSER_ARGS = [
    "--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
    "--disable-background-networking", "--disable-component-update", "--no-first-run",
]  # fmt: skip
"""Software WebGL in a container with no screen; none of chromium's own connections."""


def in_ci_or_skip(reason: str) -> None:
    """Fail in CI (which provides what is missing), skip elsewhere."""
    if os.environ.get("CI") == "true":
        pytest.fail(f"{reason} (.ci/run provides it)")
    pytest.skip(f"{reason}: the browser tests run in CI")


@pytest.fixture(scope="module")
def browser() -> Iterator[Any]:
    """The system's chromium, headless, driven by playwright (one per test module)."""
    if CHROMIUM is None:
        in_ci_or_skip("chromium is not installed")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        in_ci_or_skip("playwright is not installed")
    with sync_playwright() as driver:
        launched = driver.chromium.launch(executable_path=CHROMIUM, args=BROWSER_ARGS)
        yield launched
        launched.close()


def move_arm_to(host: str, q_rad: tuple[float, ...]) -> np.ndarray:
    """Move franky-sim's arm to a pose, by a joint motion of franky's own; where it is.

    A test module that runs on the simulated arm starts here, not wherever the module
    before it left the arm.
    """
    import franky

    from pandapen.run.execution import connect
    from pandapen.run.playback import run_motion

    robot = connect(host, 0.3, ignore_realtime_kernel=True)
    stopped = run_motion(robot, franky.JointMotion(list(q_rad)))
    if stopped is not None:
        raise RuntimeError(f"franky's joint motion to {q_rad} stopped: {stopped}")
    where = np.asarray(robot.state.q, dtype=np.float64)
    del robot
    gc.collect()  # the server takes one client at a time: this one closed now
    return where
