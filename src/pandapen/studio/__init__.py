"""The studio: a local web page to place, preview, plan and run a drawing (viser).

``session`` holds one person's drawing, board, timing and plan (every button is one of
its methods); ``uploads`` checks what a browser sends before any reader sees it;
``preview`` joins a plan's motion on one clock; ``scene`` puts the arm, the board and the
ink in the 3-D view; ``robot_run`` runs a drawing folder on a robot, one run at a time,
stoppable from any page; ``gate`` lets another interface in only with the token;
``panel`` and ``app`` are the page itself, ``plan_controls``, ``playback`` and
``run_controls`` what its tabs do. viser is the optional ``studio`` extra. The
top part: it may use every other.
"""

from pandapen.studio.app import LOOPBACK, Studio
from pandapen.studio.preview import PHASES, Timeline
from pandapen.studio.robot_run import DRY_RUN_M, Prepared, RobotRun, RunStatus
from pandapen.studio.session import DEFAULT_TIMING, DrawingSource, StudioSession, Verdict
from pandapen.studio.uploads import MAX_SVG_ELEMENTS, MAX_UPLOAD_BYTES, checked_svg

__all__ = [
    "DEFAULT_TIMING",
    "DRY_RUN_M",
    "LOOPBACK",
    "MAX_SVG_ELEMENTS",
    "MAX_UPLOAD_BYTES",
    "PHASES",
    "DrawingSource",
    "Prepared",
    "RobotRun",
    "RunStatus",
    "Studio",
    "StudioSession",
    "Timeline",
    "Verdict",
    "checked_svg",
]
