"""Running a plan: on a Franka arm through franky, or replayed in MuJoCo, and the reports.

``preflight`` tells which arm is connected and plans the approach from where it is;
``execution`` plays a drawing folder on the robot and records every control cycle;
``execution_report`` compares the record with the plan; ``simulation`` replays a plan in
MuJoCo with the pen pressing on the board; ``simulation_report`` compares that. franky
and MuJoCo are optional extras, imported where they are used. Uses every part below
it, up to ``io``.
"""

from pandapen.run.execution import ExecutionRecord, check_playback, connect, play
from pandapen.run.execution_report import (
    ExecutionComparison,
    PenDepth,
    best_lag,
    compare_execution,
    pen_depth,
)
from pandapen.run.mujoco_scene import SimulationSettings, build_mujoco_model
from pandapen.run.preflight import RunStream, approach_from, connected_arm, run_stream
from pandapen.run.simulation import SimulationResult, simulate
from pandapen.run.simulation_report import ContactSummary, contact_summary

__all__ = [
    "ContactSummary",
    "ExecutionComparison",
    "ExecutionRecord",
    "PenDepth",
    "RunStream",
    "SimulationResult",
    "SimulationSettings",
    "approach_from",
    "best_lag",
    "build_mujoco_model",
    "check_playback",
    "compare_execution",
    "connect",
    "connected_arm",
    "contact_summary",
    "pen_depth",
    "play",
    "run_stream",
    "simulate",
]
