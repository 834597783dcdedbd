"""Exports for other stacks: the trajectory as a ROS 2 ``trajectory_msgs/JointTrajectory``.

The message is written as YAML in the layout ``ros2 topic pub`` and the ROS 2 message
libraries read: a header, the robot's joint names (``panda_joint1..7`` or
``fr3_joint1..7``) and one point per sample with positions [rad], velocities [rad/s],
accelerations [rad/s^2] and ``time_from_start`` (``sec``, ``nanosec``). Velocities and
accelerations are the samples' central differences, zero at both ends where the arm
stands still.
"""

from __future__ import annotations

import numpy as np

from pandapen.checks.motion import rest_rates
from pandapen.robot.model import PenModel
from pandapen.tracking.trace import Trace

__all__ = ["joint_names", "joint_trajectory_yaml"]


def joint_names(robot: str) -> list[str]:
    """The robot's joint names in ROS: ``panda_joint1..7`` or ``fr3_joint1..7``."""
    return [f"{robot}_joint{j}" for j in range(1, 8)]


def joint_trajectory_yaml(model: PenModel, trace: Trace) -> str:
    """The trace as a ``trajectory_msgs/msg/JointTrajectory`` in YAML.

    Args:
        model: The model the trace was made with (its robot names the joints).
        trace: The traced drawing (at the robot's rate, for a robot).

    Returns:
        The YAML text.

    Raises:
        InvalidParameterError: If the trace is not one of ``model`` (its joints).
    """
    model.check_trace(trace)
    velocity, acceleration = rest_rates(trace.q_rad, trace.path.dt_s)
    robot = model.robot
    lines = [
        "header:",
        "  stamp: {sec: 0, nanosec: 0}",
        "  frame_id: ''",
        "joint_names: [" + ", ".join(joint_names(robot)) + "]",
        "points:",
    ]

    def listed(values: np.ndarray) -> str:
        return "[" + ", ".join(f"{float(v):.12g}" for v in values) + "]"

    for k, time_s in enumerate(trace.t_s):
        nanoseconds = round(float(time_s) * 1e9)
        sec, nanosec = divmod(nanoseconds, 1_000_000_000)
        lines += [
            f"- positions: {listed(trace.q_rad[k])}",
            f"  velocities: {listed(velocity[k])}",
            f"  accelerations: {listed(acceleration[k])}",
            "  effort: []",
            f"  time_from_start: {{sec: {sec}, nanosec: {nanosec}}}",
        ]
    return "\n".join(lines) + "\n"
