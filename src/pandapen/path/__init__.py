"""The pen's path: what the pen tip must do, sample by sample, for any task.

``PenPath`` is the one path type (poses, pen state, the board). A drawing on a board
becomes one through its pieces (``segments``: lower, stroke pieces, lift, travel) and
their time laws (``drawing_path``); the seed's circle is one more (``circle_path``). Uses
``robot`` and ``drawing`` below it.
"""

from pandapen._validation import MAX_SAMPLES
from pandapen.path.circle import circle_path, time_law
from pandapen.path.circle_spec import TIMINGS, Circle, CirclePath, CircleSpec
from pandapen.path.drawing_path import SegmentLaw, drawing_path, ramp_law
from pandapen.path.estimate import DurationEstimate, estimate_duration
from pandapen.path.pen_path import PenPath
from pandapen.path.segments import Segment, drawing_segments
from pandapen.path.stroke_timing import TIME_LAWS, StrokeTiming

__all__ = [
    "MAX_SAMPLES",
    "TIME_LAWS",
    "TIMINGS",
    "Circle",
    "CirclePath",
    "CircleSpec",
    "DurationEstimate",
    "PenPath",
    "Segment",
    "SegmentLaw",
    "StrokeTiming",
    "circle_path",
    "drawing_path",
    "drawing_segments",
    "estimate_duration",
    "ramp_law",
    "time_law",
]
