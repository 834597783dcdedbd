"""Figures for reports: the circle drawn, joint angles and torques against their limits.

matplotlib is imported inside the functions, without pyplot, so importing pandapen
stays fast and no global backend is touched. Every figure is written atomically.
"""

from pandapen.plots.comparison import plot_comparison
from pandapen.plots.drawing import plot_drawing
from pandapen.plots.feasibility import plot_feasibility
from pandapen.plots.snapshot import plot_snapshot
from pandapen.plots.torques import plot_torques
from pandapen.plots.trace import plot_trace

__all__ = [
    "plot_comparison",
    "plot_drawing",
    "plot_feasibility",
    "plot_snapshot",
    "plot_torques",
    "plot_trace",
]
