"""From a task to a checked motion: the start search, and one ``Plan`` for a command.

``start_search`` looks for a start configuration from which a whole path stays inside
the limits; ``plan`` is the one entry from a task, a drawing on a board
(``drawing_plan``) or the seed's circle (``circle_plan``), to a ``Plan`` (``result``):
the choices a command makes (model, start, tracker, time law), with its torques and
feasibility report. ``placement``, ``place`` and ``sweep`` map where a board may go:
every candidate of a region screened, the best planned, on a process pool or a Dask
cluster. Uses every part below it, up to ``timing``.
"""

from pandapen.planning.circle_plan import plan_circle
from pandapen.planning.drawing_plan import LOCK_SEARCH, PLAN_STAGES, plan_drawing
from pandapen.planning.drawing_start import DrawingStart, search_drawing_start
from pandapen.planning.locked_start import DEFAULT_ROLLS_RAD
from pandapen.planning.place import BoardChange, PlacementTable, nearest_board, place
from pandapen.planning.placement import PlacementRegion, PlacementRow, board_at
from pandapen.planning.plan import plan
from pandapen.planning.result import Plan
from pandapen.planning.start_search import StartChoice, find_path_start, find_start

__all__ = [
    "DEFAULT_ROLLS_RAD",
    "LOCK_SEARCH",
    "PLAN_STAGES",
    "BoardChange",
    "DrawingStart",
    "PlacementRegion",
    "PlacementRow",
    "PlacementTable",
    "Plan",
    "StartChoice",
    "board_at",
    "find_path_start",
    "find_start",
    "nearest_board",
    "place",
    "plan",
    "plan_circle",
    "plan_drawing",
    "search_drawing_start",
]
