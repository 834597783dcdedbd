"""Feeling the board: where to probe it, the guarded moves, the plane the points make.

``plane`` chooses the probe points and fits the board through the points felt;
``probe`` plans and checks each probe's motions; ``contact`` estimates the board's push
on the pen from the joint torques; ``locate`` runs the probes on a robot through franky.
Uses every part below it, up to ``run``.
"""

from pandapen.touch.contact import PushEstimator
from pandapen.touch.locate import Felt, Location, locate_board
from pandapen.touch.plane import FLATNESS_M, LOCATED_UNCERTAINTY_M, fit_board, probe_points
from pandapen.touch.probe import ProbePath, ProbeSettings, probe_path

__all__ = [
    "FLATNESS_M",
    "LOCATED_UNCERTAINTY_M",
    "Felt",
    "Location",
    "ProbePath",
    "ProbeSettings",
    "PushEstimator",
    "fit_board",
    "locate_board",
    "probe_path",
    "probe_points",
]
