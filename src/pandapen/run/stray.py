"""The guard on a played motion: an arm that strays from its references is stopped.

A joint impedance controller pulls the arm toward each reference; the arm lags it by a
few hundredths of a radian while it tracks (at most 0.04 rad on franky-sim's FR3 over a
whole drawing). An arm much farther from its reference is no longer following the plan:
something holds or pushes it, or the control loop has gone unstable (delayed feedback on
a simulator that steps on the wall clock grew into an oscillation that flung an arm to
its joint limit). Whatever the cause, every motion the arm makes must be one that was
checked: from the first cycle past ``STRAY_LIMIT_RAD`` the reference is where the arm is
(at rest), and the robot is told to stop, from a thread of its own, since the control
loop must not wait on the arm.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray

__all__ = ["STRAY_LIMIT_RAD", "Stray", "StrayGuard"]

STRAY_LIMIT_RAD = 0.1
"""An arm this far from its reference on any joint is stopped [rad] (2.5 times the most
franky-sim's FR3 lags while it draws)."""


@dataclass(frozen=True)
class Stray:
    """Where the arm strayed from its reference.

    Attributes:
        t_s: Time since the motion began [s].
        joint: The joint that strayed most, counted from 1.
        by_rad: How far it was from its reference [rad].
        at_rad: Where the arm was, all seven joints [rad]: where it is held.
    """

    t_s: float
    joint: int
    by_rad: float
    at_rad: FloatArray

    def __str__(self) -> str:
        return (
            f"the arm strayed {self.by_rad:.3f} rad from its reference (joint {self.joint}, "
            f"{self.t_s:.3f} s into the motion): held there and stopped"
        )


class StrayGuard:
    """Watch each control cycle; past the limit, hold the arm and stop the robot once.

    Args:
        stop: Tells the robot to stop its motion (``robot.stop``); called once, from a
            thread of its own, its exceptions ignored (the link may be gone).
        limit_rad: How far from its reference the arm may be on any joint [rad].
    """

    def __init__(self, stop: Callable[[], object], limit_rad: float = STRAY_LIMIT_RAD) -> None:
        self._stop: Callable[[], object] | None = stop
        self.limit_rad = float(limit_rad)
        self.stray: Stray | None = None

    def watch(self, t_s: float, measured_rad: object, reference_rad: object) -> FloatArray | None:
        """One control cycle: the reference to hold instead, or None while the arm follows.

        Args:
            t_s: Time since the motion began [s].
            measured_rad: The measured joints, (7,) [rad].
            reference_rad: The reference commanded this cycle, (7,) [rad].

        Returns:
            Where to hold the arm (at rest) from the first stray cycle on; None before.
        """
        if self.stray is not None:
            return self.stray.at_rad
        measured = np.asarray(measured_rad, dtype=np.float64)
        error = np.abs(measured - np.asarray(reference_rad, dtype=np.float64))
        joint = int(np.argmax(error))
        if not error[joint] > self.limit_rad:
            return None
        self.stray = Stray(float(t_s), joint + 1, float(error[joint]), measured.copy())
        threading.Thread(target=self._stop_quietly, daemon=True).start()
        return self.stray.at_rad

    def release(self) -> None:
        """Let the robot go once its motion is over (a stop not yet sent is not sent).

        The motion's control callback holds the guard and franky's robot holds the
        motion: the guard must not hold the robot in turn, or the robot is never
        collected and its connection never closed (a robot server takes one client).
        """
        self._stop = None

    def _stop_quietly(self) -> None:
        stop = self._stop
        if stop is not None:
            with contextlib.suppress(Exception):  # no motion running, or the link gone
                stop()
