"""Files: CSV tables written atomically, a run's outputs together, a drawing folder read back.

``outputs`` stages a run's files and renames them together (never over a device or a
link); ``export`` turns traces and torques into tables; ``planned`` reads a drawing
folder back and checks it for the connected arm; ``ros2`` writes a JointTrajectory. Uses
every part below it, up to ``planning``.
"""

from pandapen.io.export import (
    atomic_path,
    drawing_table,
    prepare_output_dir,
    torque_table,
    trace_table,
    write_csv,
)
from pandapen.io.outputs import OutputSet, check_replaceable
from pandapen.io.planned import (
    ROBOT_RATE_HZ,
    PlannedTrajectory,
    check_for_robot,
    read_drawing_folder,
    read_planned,
)
from pandapen.io.ros2 import joint_trajectory_yaml

__all__ = [
    "ROBOT_RATE_HZ",
    "OutputSet",
    "PlannedTrajectory",
    "atomic_path",
    "check_for_robot",
    "check_replaceable",
    "drawing_table",
    "joint_trajectory_yaml",
    "prepare_output_dir",
    "read_drawing_folder",
    "read_planned",
    "torque_table",
    "trace_table",
    "write_csv",
]
