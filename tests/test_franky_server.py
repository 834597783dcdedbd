"""The tests' franky-sim (``franky_server.py``) holds an arm whose client falls silent.

franky-sim itself goes on applying a torque controller's last command while a connected
client sends nothing; a client stopped mid-motion (SIGSTOP, as a loaded machine can
stall one) then leaves the arm driven by that stale torque. The tests' server holds the
arm where it is instead. Runs in CI (and with ``PANDAPEN_TEST_ROBOT`` set), on 127.0.0.7.
"""

from __future__ import annotations

import gc
import json
import re
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from franky_server import serving_for_tests

HOST = "127.0.0.7"
SWING_RAD = 0.3
"""The client's reference swings joint 2 this far either side of where it starts."""
CLIENT = f"""
import json, math, sys, time
import franky, numpy as np
from pandapen.run.execution import connect
from pandapen.run.playback import IMPEDANCE_DAMPING, IMPEDANCE_STIFFNESS
robot = connect("{HOST}", 0.5, ignore_realtime_kernel=True)
q0 = np.array(robot.state.q)
motion = franky.JointImpedanceTrackingMotion(
    stiffness=np.array(IMPEDANCE_STIFFNESS), damping=np.array(IMPEDANCE_DAMPING))
def reference(state, step, relative, absolute, signal):
    t = relative.to_sec()
    q, dq = q0.copy(), np.zeros(7)
    q[1] += {SWING_RAD} * math.sin(2 * t)
    dq[1] = 2 * {SWING_RAD} * math.cos(2 * t)
    motion.set_reference(franky.JointReference(q=q, dq=dq))
motion.register_callback(reference)
robot.move(motion, asynchronous=True)
print(json.dumps(list(q0)), flush=True)
time.sleep(600)
"""


@pytest.fixture(scope="module")
def server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    for folder in serving_for_tests(tmp_path_factory, "silent", HOST, None):
        yield folder / "server.log"


def _logged(log: Path, pattern: str, after: int = 0, within_s: float = 300.0) -> re.Match[str]:
    """The first line of the server's log past ``after`` characters matching ``pattern``.

    The server steps in simulated time: on a loaded machine it gets there later, never
    otherwise, so the wait is for the line and ``within_s`` only bounds a server that
    stopped.
    """
    deadline = time.monotonic() + within_s
    while time.monotonic() < deadline:
        found = re.search(pattern, log.read_text()[after:])
        if found:
            return found
        time.sleep(0.05)
    pytest.fail(f"the server never logged {pattern!r}")


def test_an_arm_whose_client_falls_silent_mid_motion_is_held(server: Path) -> None:
    from pandapen.run.execution import connect

    logged = len(server.read_text())
    client = subprocess.Popen([sys.executable, "-c", CLIENT], stdout=subprocess.PIPE, text=True)
    try:
        assert client.stdout is not None
        start = np.array(json.loads(client.stdout.readline()))
        _logged(server, r"motion \d+ starts", logged)
        time.sleep(0.5)  # the motion swings a while (how far does not matter)
        client.send_signal(signal.SIGSTOP)
        held = _logged(server, r"motion (\d+) held at \[([^\]]*)\]", logged)
        # Silent for 2000 steps the motion is stopped; franky-sim's own server drove the
        # arm with the stale torque all that while.
        _logged(server, rf"motion {held.group(1)} stopped", logged)
    finally:
        client.kill()
        client.wait(timeout=30)
    gc.collect()
    robot = connect(HOST, 0.5, ignore_realtime_kernel=True)
    where = np.array(robot.state.q)
    del robot
    gc.collect()
    # Where the silence found it, within its swing; franky-sim's own server, in this
    # test, left joint 2 at 1.783 rad, its limit, as CI once found it.
    at_hold = np.array([float(v) for v in held.group(2).split(",")])
    assert abs(at_hold[1] - start[1]) <= SWING_RAD + 0.02
    np.testing.assert_allclose(where, at_hold, atol=0.01)
