"""The tests' franky-sim (``franky_server.py``) holds an arm whose client falls silent.

franky-sim itself goes on applying a torque controller's last command while a connected
client sends nothing; a client stopped mid-motion (SIGSTOP, as a loaded machine can
stall one) then leaves the arm driven by that stale torque. The tests' server holds the
arm where it is instead. Runs in CI (and with ``PANDAPEN_TEST_ROBOT`` set), on 127.0.0.7.
"""

from __future__ import annotations

import gc
import json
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
from pandapen.run.execution import IMPEDANCE_DAMPING, IMPEDANCE_STIFFNESS, connect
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


def test_an_arm_whose_client_falls_silent_mid_motion_is_held(server: Path) -> None:
    from pandapen.run.execution import connect

    client = subprocess.Popen([sys.executable, "-c", CLIENT], stdout=subprocess.PIPE, text=True)
    try:
        assert client.stdout is not None
        start = np.array(json.loads(client.stdout.readline()))
        time.sleep(0.5)  # the motion runs
        client.send_signal(signal.SIGSTOP)
        time.sleep(3.0)
    finally:
        client.kill()
        client.wait(timeout=30)
    gc.collect()
    robot = connect(HOST, 0.5, ignore_realtime_kernel=True)
    where = np.array(robot.state.q)
    del robot
    gc.collect()
    # The swing's joint within its swing, the others where they were. franky-sim's own
    # server, in this test, left joint 2 at 1.783 rad, its limit, as CI once found it.
    assert abs(where[1] - start[1]) <= SWING_RAD + 0.02
    others = [0, 2, 3, 4, 5, 6]
    np.testing.assert_allclose(where[others], start[others], atol=0.01)
    assert "held" in server.read_text()
