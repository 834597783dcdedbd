"""Pictures: report figures and the HTML animation of the arm drawing.

Figures of a trace, its torques, its feasibility, a drawing, a simulation, the arm at a
few instants, a placement map, and the seed's geometry against the URDF. matplotlib is
imported inside the functions, without pyplot, so importing pandapen stays fast and no
global backend is touched; every figure is written atomically. ``animation`` writes a
self-contained page with Meshcat (the optional ``viz`` extra). The top part: it may use
every other.
"""

from pandapen.viz.animation import animate_trace, require_viewer
from pandapen.viz.comparison import plot_comparison
from pandapen.viz.drawing import plot_drawing
from pandapen.viz.feasibility import plot_feasibility
from pandapen.viz.geometry import visual_model
from pandapen.viz.placement import plot_placement
from pandapen.viz.simulation import plot_simulation
from pandapen.viz.snapshot import plot_snapshot
from pandapen.viz.torques import plot_torques
from pandapen.viz.trace import plot_trace

__all__ = [
    "animate_trace",
    "plot_comparison",
    "plot_drawing",
    "plot_feasibility",
    "plot_placement",
    "plot_simulation",
    "plot_snapshot",
    "plot_torques",
    "plot_trace",
    "require_viewer",
    "visual_model",
]
