"""Find the board by touch: probes over the drawing's area, guarded descents, a plane.

For each probe point (``plane.probe_points``) the arm moves, checked, to a hover pose
above the guessed board and comes down its normal at the probe's speed, streamed each
1 ms as the reference of franky's joint impedance controller. Each cycle the board's push
on the pen is estimated from the measured torques (``contact.PushEstimator``, the seed's
statics read backwards) against its value at the hover pose; once it passes the
threshold the pen tip's position (forward kinematics of the measured joints) is the
board there, and the reference goes back up the same line to the hover pose. A push
beyond the maximum, one rising too fast, or no contact within the band stops the probes
with the reason. The points felt make the board (``plane.fit_board``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from pandapen._validation import FloatArray
from pandapen.drawing.board import Board
from pandapen.errors import InfeasibleError, ProbeError
from pandapen.io.board_file import BoardRecord
from pandapen.planning.approach import READY_POSE_RAD
from pandapen.robot.model import PenModel
from pandapen.run.playback import IMPEDANCE_DAMPING, IMPEDANCE_STIFFNESS, follow, run_motion
from pandapen.touch.contact import PushEstimator
from pandapen.touch.plane import fit_board, probe_points
from pandapen.touch.probe import RATE_HZ, ProbeSettings, probe_path

__all__ = ["Felt", "Location", "locate_board"]

BASELINE_CYCLES = 200
"""The push without contact is its mean over this many cycles, once the descent is at its
speed (before the band: the hover pose is ``clearance_m`` above it)."""
FILTER_SHARE = 0.1
"""The push estimate is low-passed by this share a cycle (10 ms)."""
SETTLE_S = 0.5
"""The hover pose is held this long after a descent comes back up [s]."""


@dataclass(frozen=True)
class Felt:
    """One point where the pen felt the board.

    Attributes:
        along_m: The probe's point on the guessed board (right, up) [m].
        point_in_world: The pen tip when the push passed the threshold [m].
        height_m: Its height above the guessed board [m].
        peak_force_N: The largest push above the baseline along the probe [N].
        robot_force_N: The robot's own estimate of the push then (franky's
            ``O_F_ext_hat_K`` along the normal) [N]; 0 where the robot reports none.
    """

    along_m: tuple[float, float]
    point_in_world: FloatArray
    height_m: float
    peak_force_N: float
    robot_force_N: float


@dataclass(frozen=True)
class Location:
    """The board found, and how.

    Attributes:
        record: The board, its residuals, offset and tilt from the guess.
        felt: Each probe's point, in order.
    """

    record: BoardRecord
    felt: tuple[Felt, ...]

    @property
    def max_force_N(self) -> float:
        """The largest push of any probe [N]."""
        return max((f.peak_force_N for f in self.felt), default=0.0)


def locate_board(
    robot: Any,
    model: PenModel,
    guess: Board,
    area_m: tuple[float, float],
    settings: ProbeSettings | None = None,
    *,
    floor_z_m: float = 0.0,
    progress: Callable[[int, int], None] | None = None,
) -> Location:
    """Probe the board near ``guess`` over a drawing area of ``area_m`` (width, height) [m].

    Args:
        robot: A connected ``franky.Robot``.
        model: The arm and pen.
        guess: Where the board is thought to be.
        area_m: The drawing's width and height on it [m].
        settings: How the board is felt.
        floor_z_m: The floor's height, for the moves' checks [m].
        progress: Called with the probes done and their number.

    Raises:
        InfeasibleError: If a probe's motion fails a check (nothing of it moves).
        ProbeError: If a probe finds no board, pushes too hard, or the points are not
            on one plane.
    """
    settings = ProbeSettings() if settings is None else settings
    felt: list[Felt] = []
    points = probe_points(guess, area_m, settings.count)
    seed = np.asarray(READY_POSE_RAD, dtype=np.float64)
    for index, along in enumerate(points):
        if progress is not None:
            progress(index, len(points))
        path = probe_path(
            model, guess, (float(along[0]), float(along[1])), np.asarray(robot.state.q),
            settings, floor_z_m=floor_z_m, seed_rad=seed,
        )  # fmt: skip
        if not path.feasible:
            raise InfeasibleError(f"probe {index + 1}: {path.first_failure}")
        stopped = follow(robot, path.move.q_rad)
        if stopped is not None:
            raise ProbeError(
                "move", stopped, "a move to the hover pose",
                f"probe {index + 1}: the move to the hover pose stopped: {stopped}",
            )  # fmt: skip
        felt.append(
            _descend(
                robot, model, guess, path.along_m, path.descent_q_rad, path.descent_height_m,
                settings,
            )
        )  # fmt: skip
    if progress is not None:
        progress(len(points), len(points))
    record = fit_board(np.array([f.point_in_world for f in felt]), guess)
    return Location(record, tuple(felt))


def _descend(
    robot: Any,
    model: PenModel,
    guess: Board,
    along_m: tuple[float, float],
    q_line: FloatArray,
    heights_m: FloatArray,
    settings: ProbeSettings,
) -> Felt:
    """One guarded descent: down the line until the board pushes back, then up again."""
    import franky

    estimator = PushEstimator(model)
    normal = guess.normal_in_world
    velocity = np.gradient(q_line, 1.0 / RATE_HZ, axis=0)
    velocity[[0, -1]] = 0.0
    last = len(q_line) - 1
    # The baseline is taken moving, at the descent's speed, before the band: the joints'
    # friction while they turn is a push of a few newtons that contact is not.
    speed = np.abs(np.gradient(heights_m)) * RATE_HZ
    cruising = np.flatnonzero(speed >= 0.99 * speed.max())
    start = int(cruising[0]) if cruising.size else 0
    window = range(start, start + BASELINE_CYCLES)
    memo: dict[str, Any] = {"k": 0, "up": False, "base": [], "push": 0.0, "peak": 0.0}
    motion = franky.JointImpedanceTrackingMotion(
        stiffness=np.array(IMPEDANCE_STIFFNESS), damping=np.array(IMPEDANCE_DAMPING)
    )

    def cycle(state: Any, _step: Any, _relative: Any, _absolute: Any, _signal: Any) -> None:
        q = np.asarray(state.q)
        push = float(normal @ estimator.force_in_world(q, np.asarray(state.tau_J)))
        base: list[float] = memo["base"]
        if memo["k"] in window and not memo["up"]:
            base.append(push)
        ready = len(base) >= BASELINE_CYCLES
        above = push - float(np.mean(base)) if ready else 0.0
        previous = memo["push"]
        memo["push"] += FILTER_SHARE * (above - previous)
        rise = (memo["push"] - previous) * RATE_HZ
        memo["peak"] = max(memo["peak"], memo["push"])
        if not memo["up"] and ready:
            why = None
            if rise > settings.max_rise_N_s:
                why = "rise"
            elif memo["push"] > settings.threshold_N:
                why = "contact"
            elif memo["k"] >= last:
                why = "none"
            if why is not None:
                memo.update(up=True, why=why, q=q.copy(), rise=rise)
                memo["robot"] = float(normal @ np.asarray(state.O_F_ext_hat_K)[:3])
        step = -1 if memo["up"] else 1
        memo["k"] = min(max(memo["k"] + step, 0), last)
        k = memo["k"]
        motion.set_reference(franky.JointReference(q=q_line[k], dq=step * velocity[k]))

    motion.register_callback(cycle)
    end_s = 2 * len(q_line) / RATE_HZ + SETTLE_S
    motion.add_reaction(
        franky.TorqueReaction(end_s < franky.Measure.REL_TIME, franky.TorqueStopMotion())
    )
    stopped = run_motion(robot, motion)
    if stopped is not None:
        where = f"({along_m[0] * 1e3:.0f}, {along_m[1] * 1e3:.0f}) mm"
        raise ProbeError(
            "move", stopped, "a descent to its end", f"the probe at {where} stopped: {stopped}"
        )
    why = memo.get("why")
    if why in (None, "none"):
        raise ProbeError(
            "no contact", None, f"the board within {settings.band_m * 1e3:g} mm",
            f"no board felt within {settings.band_m * 1e3:g} mm either side of the guess at "
            f"({along_m[0] * 1e3:.0f}, {along_m[1] * 1e3:.0f}) mm on it: check the board's "
            "place, or widen the search (--band)",
        )  # fmt: skip
    if why == "rise":
        raise ProbeError(
            "force", memo["rise"], f"a push rising at most {settings.max_rise_N_s:g} N/s",
            f"the push rose at {memo['rise']:.0f} N/s at ({along_m[0] * 1e3:.0f}, "
            f"{along_m[1] * 1e3:.0f}) mm (at most {settings.max_rise_N_s:g} N/s): something "
            "hard was hit, not a board met slowly",
        )  # fmt: skip
    if memo["peak"] > settings.max_force_N:
        raise ProbeError(
            "force", memo["peak"], f"at most {settings.max_force_N:g} N",
            f"the probe pushed {memo['peak']:.1f} N at ({along_m[0] * 1e3:.0f}, "
            f"{along_m[1] * 1e3:.0f}) mm (at most {settings.max_force_N:g} N)",
        )  # fmt: skip
    tip = model.pen_tip_pose(memo["q"])[0]
    _, height = guess.to_board(tip[None, :])
    return Felt(along_m, tip, float(height[0]), float(memo["peak"]), memo["robot"])
