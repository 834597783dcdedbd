"""Files: tables written atomically, a run's outputs together, a drawing folder read back.

``outputs`` stages a run's files and renames them together (never over a device or a
link); ``export`` turns traces and torques into tables, ``payloads`` reports into JSON;
``sample_table`` writes and reads a drawing's samples (Parquet or CSV);
``drawing_folder`` writes a drawing's plan as the folder the robot commands read,
``planned`` reads it back and ``robot_checks`` checks it for the connected arm;
``board_file`` reads and writes board.json, a board located by touch; ``ros2`` writes a
JointTrajectory. Uses every part below it, up to ``planning``.
"""

from pandapen.io.board_file import (
    BOARD_SOURCES,
    BoardRecord,
    board_difference,
    board_file_text,
    check_planned_board,
    read_board_file,
)
from pandapen.io.drawing_folder import (
    DRAWING_FILES,
    drawing_metadata,
    move_table,
    stage_drawing_folder,
    write_drawing_folder,
)
from pandapen.io.export import (
    atomic_path,
    drawing_table,
    torque_table,
    trace_table,
    write_csv,
)
from pandapen.io.outputs import (
    ROBOT_RECORDS,
    RUN_FILES,
    OutputSet,
    check_output_folder,
    check_replaceable,
    files_replaced_by,
    new_record_path,
    prepare_output_dir,
    robot_records,
)
from pandapen.io.payloads import collision_payload, feasibility_payload, listed, move_payload
from pandapen.io.planned import (
    ROBOT_RATE_HZ,
    PlannedPause,
    PlannedTrajectory,
    board_from_metadata,
    read_drawing_folder,
    read_planned,
    touch_speed_of,
)
from pandapen.io.robot_checks import check_for_robot, check_samples_for_robot
from pandapen.io.ros2 import joint_trajectory_yaml
from pandapen.io.sample_table import (
    SAMPLE_TABLES,
    TABLE_FORMATS,
    read_samples,
    sample_table_name,
    samples_path,
    table_format,
    write_samples,
)

__all__ = [
    "BOARD_SOURCES",
    "DRAWING_FILES",
    "ROBOT_RATE_HZ",
    "ROBOT_RECORDS",
    "RUN_FILES",
    "SAMPLE_TABLES",
    "TABLE_FORMATS",
    "BoardRecord",
    "OutputSet",
    "PlannedPause",
    "PlannedTrajectory",
    "atomic_path",
    "board_difference",
    "board_file_text",
    "board_from_metadata",
    "check_for_robot",
    "check_output_folder",
    "check_planned_board",
    "check_replaceable",
    "check_samples_for_robot",
    "collision_payload",
    "drawing_metadata",
    "drawing_table",
    "feasibility_payload",
    "files_replaced_by",
    "joint_trajectory_yaml",
    "listed",
    "move_payload",
    "move_table",
    "new_record_path",
    "prepare_output_dir",
    "read_board_file",
    "read_drawing_folder",
    "read_planned",
    "read_samples",
    "robot_records",
    "sample_table_name",
    "samples_path",
    "stage_drawing_folder",
    "table_format",
    "torque_table",
    "touch_speed_of",
    "trace_table",
    "write_csv",
    "write_drawing_folder",
    "write_samples",
]
