"""Run a planned drawing on a Franka arm through franky, and record what the robot did.

The plan (its samples at 1 kHz with its moves and drawing.json, from ``pandapen draw
--rate 1000``) is read and checked against the connected robot first
(``pandapen.io.planned``), the approach planned again from where the arm is and checked
(``preflight``). The whole run, approach, drawing and retreat, is then played cycle by
cycle: each 1 ms the reference (position and velocity) of franky's joint impedance
tracking controller is the stream's sample, with collision thresholds that allow the
pen's push (or, with ``playback="waypoints"``, as a ``JointWaypointMotion`` through the
stream every ``stride_ms``; ``playback`` plays them). Every control cycle's measured and
commanded joints and measured torques are recorded; a reflex, a lost connection, an
interrupt or an arm that strays from its references (``stray``) stops the arm, and the
recording so far is kept.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray
from pandapen.errors import ConnectionFailedError, InvalidParameterError
from pandapen.io.planned import ROBOT_RATE_HZ, PlannedTrajectory
from pandapen.run.playback import franky_module, play_references, play_waypoints
from pandapen.run.preflight import RunStream
from pandapen.run.scheduling import scheduling_kept

__all__ = ["ExecutionRecord", "check_playback", "connect", "play"]
DEFAULT_STRIDE_MS = 10
"""Waypoints are this far apart along the plan [ms]."""
PLAYBACKS = ("references", "waypoints")


@dataclass(frozen=True)
class ExecutionRecord:
    """What the robot reported, one row per control cycle.

    Attributes:
        t_s: Time since the run began [s].
        sample: The stream's row commanded at each cycle, (M,).
        q_rad: Measured joints, (M, 7) [rad].
        q_commanded_rad: Commanded joints, (M, 7) [rad].
        tau_Nm: Measured joint torques, (M, 7) [Nm].
        stopped: Why the motion stopped early, in words (None when it finished).
    """

    t_s: FloatArray
    sample: npt.NDArray[np.int64]
    q_rad: FloatArray
    q_commanded_rad: FloatArray
    tau_Nm: FloatArray
    stopped: str | None


def connect(host: str, speed_factor: float, *, ignore_realtime_kernel: bool = False) -> Any:
    """Connect to the robot at ``host`` (franky), at ``speed_factor`` of its dynamics.

    Args:
        host: The robot's address (its FCI), or a franky-sim server's.
        speed_factor: franky's relative dynamics factor, 0 < k <= 1.
        ignore_realtime_kernel: Connect even without a real-time kernel (libfranka's
            ``RealtimeConfig.Ignore``): for a simulated robot or a trial. libfranka
            refuses by default, since missed control cycles stop a real arm.

    Raises:
        ConnectionFailedError: If the connection fails (the message says why).
    """
    franky = franky_module()
    realtime = (
        franky.RealtimeConfig.Ignore if ignore_realtime_kernel else franky.RealtimeConfig.Enforce
    )
    try:
        with scheduling_kept():  # libfranka leaves the connecting thread real-time
            robot = franky.Robot(host, realtime_config=realtime)
        robot.relative_dynamics_factor = speed_factor
        robot.recover_from_errors()
    except Exception as exc:  # franky raises its own exception types for network faults
        hint = ""
        if "realtime" in str(exc).lower():
            hint = " (--ignore-realtime-kernel connects anyway: for a simulator or a trial)"
        raise ConnectionFailedError("the robot", host, f"{exc}{hint}") from None
    return robot


def check_playback(plan: PlannedTrajectory, playback: str, press: bool) -> None:
    """Raise unless ``play`` can run ``plan`` this way (before connecting to a robot).

    Raises:
        InvalidParameterError: If the playback is unknown, or ``press`` is asked of the
            waypoint playback or of a plan without its contact torque.
    """
    if playback not in PLAYBACKS:
        raise InvalidParameterError("playback", playback, " or ".join(PLAYBACKS))
    if press and playback != "references":
        raise InvalidParameterError("press", f"with {playback}", "the references playback")
    if press and plan.contact_torque_Nm is None:
        raise InvalidParameterError(
            "press", "samples without tau_contact1..7", "a drawing planned by draw"
        )


def play(
    robot: Any,
    stream: RunStream,
    *,
    pen_force_N: float,
    playback: str = "references",
    stride_ms: int = DEFAULT_STRIDE_MS,
    contact_allowance_N: float = 10.0,
    press: bool = False,
    on_cycle: Callable[[int, Any], None] | None = None,
    force_control: Any = None,
) -> ExecutionRecord:
    """Play the whole run, approach, drawing and retreat; record every control cycle.

    The stream starts where the arm is (its approach was planned from the measured
    configuration, ``preflight.approach_from``), so nothing moves that was not checked.

    Args:
        robot: A connected ``franky.Robot``.
        stream: The run's references (``preflight.run_stream``).
        pen_force_N: The pen's planned push [N], for the collision thresholds.
        playback: ``"references"`` (default): the stream played cycle by cycle as the
            reference of franky's joint impedance tracking controller, so that the command
            is the plan sample for sample; ``"waypoints"``: a waypoint motion through the
            stream every ``stride_ms`` with its velocities (franky times the moves between
            waypoints itself).
        stride_ms: Distance between waypoints along the stream [ms].
        contact_allowance_N: How much above the default the force thresholds are raised
            for the pen's push [N].
        press: Add the planned contact torque -J^T F to each reference as feed-forward
            (``references`` playback only), so that the pen pushes on the board with the
            planned force; without a board there, the arm gives way by its compliance.
        on_cycle: Called at each control cycle with the stream's row commanded and the
            measured joints (``journal.Journal.at``); it must return at once.
        force_control: A ``force_controller.ForceController`` run on the drawing's rows (the
            references playback): its offset and torque replace the planned push.

    Returns:
        The record; ``stopped`` says why when a reflex, a lost connection or an
        interrupt ended the motion early (the arm is then stopped).

    Raises:
        InvalidParameterError: If the playback is unknown, or ``press`` is asked of the
            waypoint playback or of a stream without its contact torque.
    """
    if playback not in PLAYBACKS:
        raise InvalidParameterError("playback", playback, " or ".join(PLAYBACKS))
    if press and (playback != "references" or stream.contact_torque_Nm is None):
        raise InvalidParameterError("press", playback, "the references playback of a drawing")
    franky = franky_module()
    force = 30.0 + contact_allowance_N + pen_force_N
    robot.set_collision_behavior([40.0] * 7, [force] * 6)
    dt = 1.0 / ROBOT_RATE_HZ
    velocity = np.gradient(stream.q_rad, dt, axis=0)
    velocity[[0, -1]] = 0.0
    rows: list[tuple[float, int, list[float], list[float], list[float]]] = []
    if playback == "references":
        feedforward = stream.contact_torque_Nm if press else None
        law = None
        if force_control is not None and stream.plan_sample is not None:
            drawing = (stream.phase == 1) & (stream.plan_sample >= 0)

            def law(k: int, state: Any) -> tuple[Any, Any] | None:
                if not drawing[k]:
                    return None
                sample = int(stream.plan_sample[k])  # type: ignore[index]
                return force_control(sample, state.q, state.O_F_ext_hat_K)  # type: ignore[no-any-return]

        stopped = play_references(
            franky, robot, stream.q_rad, velocity, feedforward, rows, on_cycle, law
        )
    else:
        stopped = play_waypoints(franky, robot, stream.q_rad, velocity, stride_ms, rows, on_cycle)
    if stopped is not None:
        # The connection may be gone; the record is what matters now.
        with contextlib.suppress(Exception):
            robot.recover_from_errors()
    # The control callback may still be recording the hold's cycles: one snapshot of the
    # rows, so that every array has the same cycles (a list copy is atomic).
    taken = list(rows)
    if not taken:
        empty = np.zeros((0, 7))
        return ExecutionRecord(
            np.zeros(0), np.zeros(0, dtype=np.int64), empty, empty, empty, stopped or "no cycle ran"
        )
    t = np.array([row[0] for row in taken])
    return ExecutionRecord(
        t - t[0],
        np.array([row[1] for row in taken], dtype=np.int64),
        np.array([row[2] for row in taken]),
        np.array([row[3] for row in taken]),
        np.array([row[4] for row in taken]),
        stopped,
    )
