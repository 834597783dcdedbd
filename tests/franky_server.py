"""franky-sim's FR3 as the tests run it: the robot's reflex when commands stop, a log of
what the arm was told, and, for ``locate``, a pen on the flange and a board in the scene.

    python tests/franky_server.py HOST [BOARD_JSON [FORCES_CSV]]

``.ci/run`` starts it on 127.0.0.2 without a board; the ``locate`` tests start their own
with one. franky-sim goes on applying a torque controller's last command for as long as
the client stays connected, where the robot stops a motion whose commands stop: a client
that stalled or died mid-motion (a libfranka timeout on a loaded machine) then drove the
arm into its joint limits, and the next test found it there. Here a motion that gets no
command for ``HOLD_STEPS`` simulated steps holds the arm where it is until commands come
again; after ``SILENCE_STEPS`` it is stopped (the client told its motion was preempted),
as the robot's communication reflex stops it after 20.

The robot runs its 1 kHz loop on a real-time clock and takes a command only for the
cycle it answers; franky-sim steps on the wall clock with whatever command came last. On
a loaded machine the client then answers late, and its joint impedance torque, computed
from a state several steps old, is applied to an arm that has moved on: delayed feedback
that grew into an oscillation of joints 1 and 3 at the rest pose and flung the arm to
joint 1's limit (a CI run of ``test_first_run`` found it 2.744 rad from the plan's end,
with no gap over 3 ms in the client's own record). So, while a motion runs, each step
here waits up to ``ANSWER_WAIT_S`` for the client's answer to the state it was sent:
every command acts on the state it was computed from, one step later, as on the robot,
however busy the machine; the simulation runs slower than the wall clock instead. A
client that does not answer in that time is silent, and the steps go on without waiting
until it answers again; so is a motion's client until its first command (libfranka reads
the first states of a motion without answering them). The log (stdout) has each
connection, motion start and end with the arm's joints, each silence, and each
wall-clock gap over 0.1 s in the 1 kHz loop.

With a board (a board file's origin, normal, up and size), the board is a fixed box whose
surface is the board; the pen a capsule on the hand's body (the flange's frame), its tip
0.1 m along the flange's z. Only the pen and the board touch (their own collision bits),
so the hand's fingers never reach the board first. franky-sim leaves the robot's estimate
of the external wrench (``O_F_ext_hat_K``) at zero; here it is the board's push on the
pen as MuJoCo computes it (an ideal estimator), and each step's push along the normal is
appended to FORCES_CSV when given. Prints franky-sim's "Connect to the server" line when
it listens.
"""

from __future__ import annotations

import contextlib
import json
import subprocess
import sys
import time
import xml.etree.ElementTree as ElementTree
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

PEN_RADIUS_M = 0.005
BOARD_THICKNESS_M = 0.02
HOLD_STEPS = 100
"""A motion with no command this many steps (1 ms each) holds the arm where it is instead
of applying a stale torque (the robot stops it after 20; a loaded machine's client misses
that many and goes on)."""
SILENCE_STEPS = 2000
"""A motion with no command this many steps is stopped: twice libfranka's 1 s receive
timeout, so that a client a loaded machine slows is held, not stopped."""
LOOP_GAP_S = 0.1
"""A wall-clock gap in the 1 kHz loop this long is logged."""
ANSWER_WAIT_S = 0.25
"""While a motion runs, a step waits this long at most for the client's answer to the
last state [s] (wall clock); a client silent that long is no longer waited for."""
STEP_S = 0.001
"""The simulation's step, and the loop's period when nothing is waited for [s]."""


def say(text: str) -> None:
    """One line of the server's log, stamped with the wall clock."""
    print(f"{time.strftime('%H:%M:%S')}.{int(time.time() * 1000) % 1000:03d} {text}", flush=True)


def _joints(robot: Any) -> str:
    return "[" + ", ".join(f"{v:.3f}" for v in robot.inner_state.q) + "]"


def _quaternion(rotation: np.ndarray) -> list[float]:
    """A rotation matrix's unit quaternion (w, x, y, z), as MuJoCo takes it."""
    import mujoco

    quaternion = np.zeros(4)
    mujoco.mju_mat2Quat(quaternion, np.asarray(rotation, dtype=np.float64).flatten())
    return [float(v) for v in quaternion]


def main() -> None:
    import franky_sim
    from franky_sim.mujoco_simulator import MujocoSimulator

    host = sys.argv[1]
    board_path = sys.argv[2] if len(sys.argv) > 2 else None
    forces_path = sys.argv[3] if len(sys.argv) > 3 else None
    _watch_the_commands()
    with MujocoSimulator() as sim:
        robot = sim.add_robot()
        if board_path is not None:
            normal = _add_pen_and_board(sim, board_path)
            _estimate_the_push(sim, robot, normal, forces_path)
        with franky_sim.SimulationServer(sim, hostname_candidates=[host]) as server:
            print(f"Connect to the server using '{host}' as the robot IP address", flush=True)
            server.running = True
            last = tick = time.monotonic()
            while True:
                for robot_server in server.robot_servers:
                    _await_the_answer(robot_server)
                server.run_once(False)
                now = time.monotonic()
                if now - last > LOOP_GAP_S:
                    say(f"the loop stalled {now - last:.3f} s")
                last = now
                # One step per STEP_S of wall clock at most; a loop behind does not catch
                # up in a burst.
                tick = max(tick + STEP_S, now - STEP_S)
                time.sleep(max(0.0, tick - now))


def _add_pen_and_board(sim: Any, board_path: str) -> np.ndarray:
    """The pen on the hand and the board in the scene; the board's unit normal."""
    pen_length = 0.1
    with open(board_path) as file:
        board = json.load(file)
    origin, normal, up = (
        np.asarray(board[k], dtype=np.float64) for k in ("origin", "normal", "up")
    )
    normal /= np.linalg.norm(normal)
    up = up - (up @ normal) * normal
    up /= np.linalg.norm(up)
    right = np.cross(up, normal)
    width, height = board["size"]
    hand = next(b for b in sim.worldbody.iter("body") if b.get("name", "").endswith("hand"))
    ElementTree.SubElement(
        hand, "geom", name="pen", type="capsule", size=f"{PEN_RADIUS_M}",
        fromto=f"0 0 0 0 0 {pen_length - PEN_RADIUS_M}", density="0",
        contype="2", conaffinity="2", condim="1", rgba="0.1 0.1 0.6 1",
    )  # fmt: skip
    centre = origin - 0.5 * BOARD_THICKNESS_M * normal
    ElementTree.SubElement(
        sim.worldbody, "geom", name="board", type="box",
        size=f"{0.5 * width} {0.5 * height} {0.5 * BOARD_THICKNESS_M}",
        pos=" ".join(f"{v:.9f}" for v in centre),
        quat=" ".join(f"{v:.12f}" for v in _quaternion(np.column_stack([right, up, normal]))),
        contype="2", conaffinity="2", condim="1", rgba="0.9 0.9 0.9 1",
    )  # fmt: skip
    return normal


_SILENT: set[int] = set()
"""The robot servers not waited for: their client did not answer within ``ANSWER_WAIT_S``,
or has not answered since its motion started."""


def _await_the_answer(robot_server: Any) -> None:
    """Wait for the client's answer to the last state while its motion runs.

    The client answers each state with one command; the step waits until that command
    is on the socket (or ``ANSWER_WAIT_S``), so that it acts on the state it answers.
    """
    import select

    sock = getattr(robot_server, "_FrankaServer__udp_socket", None)
    if sock is None or not robot_server.current_motion_id or id(robot_server) in _SILENT:
        return
    readable, _, _ = select.select([sock], [], [], ANSWER_WAIT_S)
    if not readable:
        _SILENT.add(id(robot_server))
        say(
            f"no answer within {ANSWER_WAIT_S} s: motion {robot_server.current_motion_id} "
            "goes on without waiting"
        )


def _watch_the_commands() -> None:
    """Stop a motion whose commands stop, and log the motions (franky-sim's robot server)."""
    from franky_sim import franka_robot_server

    cls: Any = franka_robot_server.FrankaRobotServer
    handle, post, start, stop, reset = (
        cls._handle_udp_command, cls._post_process_commands, cls.start_motion,
        cls.stop_motion, cls._reset_state,
    )  # fmt: skip
    quiet: dict[int, int] = {}  # steps since each server's last command
    held: dict[int, np.ndarray] = {}  # where each silent motion holds the arm

    def handled(self: Any, data: bytes) -> None:
        quiet[id(self)] = 0
        _SILENT.discard(id(self))
        handle(self, data)

    def post_processed(self: Any) -> None:
        steps = quiet.get(id(self), 0)
        quiet[id(self)] = steps + 1
        if not self.current_motion_id:
            held.pop(id(self), None)
            post(self)
            return
        if steps == 0 and id(self) in held:
            say(f"motion {self.current_motion_id}: commands again after the silence")
            del held[id(self)]
        if steps >= SILENCE_STEPS:
            say(f"no command for {steps} steps: motion {self.current_motion_id} stopped")
            held.pop(id(self), None)
            self.stop_motion()
            post(self)
        elif steps >= HOLD_STEPS:
            if id(self) not in held:
                held[id(self)] = np.array(self.robot.inner_state.q, dtype=np.float64)
                say(
                    f"no command for {steps} steps: motion {self.current_motion_id} held at "
                    f"{_joints(self.robot)}"
                )
            self.robot.joint_position_control(held[id(self)])
        else:
            post(self)

    def started(self: Any, controller: Any, generator: Any, motion_id: int) -> None:
        quiet[id(self)] = 0
        _SILENT.add(id(self))  # not waited for until its first command
        kind = f"{controller.name}, {generator.name}"
        say(f"motion {motion_id} starts ({kind}) at {_joints(self.robot)}")
        start(self, controller, generator, motion_id)

    def stopped(self: Any, send_preemption_signal: bool = True) -> None:
        motion = self.current_motion_id
        how = "preempted" if send_preemption_signal else "finished"
        say(f"motion {motion} {how}" if motion else "a stop with no motion running")
        say(f"  the arm held at {_joints(self.robot)}")
        stop(self, send_preemption_signal)

    def reset_state(self: Any) -> None:
        say(f"a connection opens or closes; the arm held at {_joints(self.robot)}")
        reset(self)

    cls._handle_udp_command, cls._post_process_commands = handled, post_processed
    cls.start_motion, cls.stop_motion, cls._reset_state = started, stopped, reset_state


def _estimate_the_push(sim: Any, robot: Any, normal: np.ndarray, forces_path: str | None) -> None:
    """The robot's state with the board's push on the pen as its external wrench."""
    import dataclasses

    import mujoco

    original = type(robot).state
    force = np.zeros(6)
    log = open(forces_path, "a") if forces_path else None  # noqa: SIM115 (the server's life)

    def push() -> float:
        model, data = sim.model, sim.data
        if model is None or data is None:
            return 0.0
        pen, board = model.geom("pen").id, model.geom("board").id
        total = 0.0
        for i in range(data.ncon):
            if {data.contact[i].geom1, data.contact[i].geom2} == {pen, board}:
                mujoco.mj_contactForce(model, data, i, force)
                total += float(force[0])
        return total

    def state(self: Any) -> Any:
        snapshot = original.fget(self)
        pushed = push()
        if log is not None:
            log.write(f"{pushed:.4f}\n")
        wrench = (*(pushed * normal), 0.0, 0.0, 0.0)
        return dataclasses.replace(snapshot, O_F_ext_hat_K=tuple(float(v) for v in wrench))

    type(robot).state = property(state)


@contextlib.contextmanager
def serving(
    folder: Path, host: str, board: Any | None, forces: Path | None = None
) -> Iterator[Path]:
    """This server on ``host`` with ``board`` (a ``pandapen.Board``, or none) until the
    block ends.

    Yields:
        The server's log (in ``folder``, beside the scene's board file).
    """
    from pandapen.io import BoardRecord, board_file_text

    log = folder / "server.log"
    arguments = [sys.executable, __file__, host]
    if board is not None:
        path = folder / "true.json"
        path.write_text(board_file_text(BoardRecord(board, "typed", 0.0)))
        arguments += [str(path), *([str(forces)] if forces is not None else [])]
    with open(log, "w") as out:
        server = subprocess.Popen(arguments, stdout=out, stderr=subprocess.STDOUT)
    try:
        for _ in range(240):
            if "Connect to the server" in log.read_text() or server.poll() is not None:
                break
            time.sleep(0.5)
        if "Connect to the server" not in log.read_text():
            raise RuntimeError(f"franky-sim did not start: {log.read_text()[-500:]}")
        yield log
    finally:
        server.terminate()
        server.wait(timeout=30)


def serving_for_tests(
    factory: Any, name: str, host: str, board: Any | None, forces: str | None = None
) -> Iterator[Path]:
    """``serving`` for a module's fixture (``yield from``): its folder, a new temporary one.

    Skipped outside CI unless ``PANDAPEN_TEST_ROBOT`` is set, or without franky-sim; failed
    when the server does not start. ``forces`` names the push's log in the folder.
    """
    import os

    import pytest

    if not os.environ.get("PANDAPEN_TEST_ROBOT") and os.environ.get("CI") != "true":
        pytest.skip("needs franky-sim servers: CI (.ci/run) runs it, or set PANDAPEN_TEST_ROBOT")
    pytest.importorskip("franky_sim")
    folder = factory.mktemp(name)
    try:
        with serving(folder, host, board, None if forces is None else folder / forces):
            yield folder
    except RuntimeError as error:
        pytest.fail(str(error))


if __name__ == "__main__":
    main()
