"""A pen plotter's time for the same strokes: saxi's constant-acceleration planner.

saxi (the AxiDraw's web planner, after fogleman's ``axi`` planner) times a drawing as
straight segments at constant acceleration: along a pen-down path, each vertex is
crossed at the junction speed its turn allows (``corner_speed_m_s``: the cornering
factor is the distance a circle through the corner may pass from it, at the profile's
acceleration), every segment accelerates and brakes at that acceleration between its
end speeds, and the path starts and ends at rest. Between paths the pen lifts (a fixed
time), travels in a straight line at the pen-up profile from rest to rest, and drops (a
fixed time). ``PROFILES`` are saxi's default and fast AxiDraw profiles.

Run: ``python benchmarks/plotter_model.py`` prints the 16 characters' time on both.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Profile:
    """A plotter's motion profile, in SI units.

    Attributes:
        down_speed_m_s: Pen-down top speed [m/s].
        down_acceleration_m_s2: Pen-down acceleration [m/s^2].
        cornering_m: Cornering factor: how far the circle through a corner may pass from
            its vertex [m].
        up_speed_m_s: Pen-up top speed [m/s].
        up_acceleration_m_s2: Pen-up acceleration [m/s^2].
        lift_s: Time to lift the pen [s].
        drop_s: Time to drop the pen [s].
    """

    down_speed_m_s: float
    down_acceleration_m_s2: float
    cornering_m: float
    up_speed_m_s: float
    up_acceleration_m_s2: float
    lift_s: float
    drop_s: float


PROFILES = {
    "default": Profile(0.05, 0.2, 0.127e-3, 0.2, 0.4, 0.12, 0.12),
    "fast": Profile(0.1, 0.4, 0.5e-3, 0.25, 0.8, 0.06, 0.06),
}
"""saxi's AxiDraw profiles: its default, and its fast one."""


def corner_speed_m_s(d_in: np.ndarray, d_out: np.ndarray, profile: Profile) -> float:
    """The speed a pen-down path may cross a vertex at, between two unit directions."""
    cosine = -float(np.dot(d_in, d_out))
    if abs(cosine - 1.0) < 1e-9:  # a full reversal
        return 0.0
    sine = math.sqrt(max((1.0 - cosine) / 2.0, 0.0))
    if abs(sine - 1.0) < 1e-9:  # straight on
        return profile.down_speed_m_s
    v = math.sqrt(profile.down_acceleration_m_s2 * profile.cornering_m * sine / (1.0 - sine))
    return min(v, profile.down_speed_m_s)


def segment_s(length: float, v0: float, v1: float, vmax: float, a: float) -> float:
    """A straight segment's time from speed ``v0`` to ``v1`` at acceleration ``a`` [s]."""
    d_up = (vmax**2 - v0**2) / (2.0 * a)
    d_down = (vmax**2 - v1**2) / (2.0 * a)
    if d_up + d_down <= length:
        return (vmax - v0) / a + (vmax - v1) / a + (length - d_up - d_down) / vmax
    peak = math.sqrt(max((2.0 * a * length + v0**2 + v1**2) / 2.0, max(v0, v1) ** 2))
    return (peak - v0) / a + (peak - v1) / a


def path_s(points: np.ndarray, profile: Profile) -> float:
    """A pen-down polyline's time, from rest to rest [s]."""
    chords = np.diff(np.asarray(points, dtype=np.float64), axis=0)
    lengths = np.linalg.norm(chords, axis=1)
    keep = lengths > 1e-12
    chords, lengths = chords[keep], lengths[keep]
    if len(lengths) == 0:
        return 0.0
    directions = chords / lengths[:, None]
    a, vmax = profile.down_acceleration_m_s2, profile.down_speed_m_s
    junction = [0.0]
    junction += [
        corner_speed_m_s(directions[k], directions[k + 1], profile) for k in range(len(lengths) - 1)
    ]
    junction.append(0.0)
    v = np.array(junction)
    for k in range(len(lengths) - 1, -1, -1):  # backwards: each vertex can still brake
        v[k] = min(v[k], math.sqrt(v[k + 1] ** 2 + 2.0 * a * lengths[k]))
    for k in range(len(lengths)):  # forwards: each vertex can be reached
        v[k + 1] = min(v[k + 1], math.sqrt(v[k] ** 2 + 2.0 * a * lengths[k]))
    return sum(segment_s(lengths[k], v[k], v[k + 1], vmax, a) for k in range(len(lengths)))


def travel_s(distance_m: float, profile: Profile) -> float:
    """A pen-up move's time, from rest to rest [s]."""
    if distance_m <= 0.0:
        return 0.0
    return segment_s(distance_m, 0.0, 0.0, profile.up_speed_m_s, profile.up_acceleration_m_s2)


def stroke_times_s(strokes: list[np.ndarray], profile: Profile) -> list[float]:
    """Each stroke's time: the travel to it from the last (none for the first), the drop,
    the stroke and the lift [s]."""
    times = []
    for index, stroke in enumerate(strokes):
        travel = 0.0 if index == 0 else float(np.linalg.norm(stroke[0] - strokes[index - 1][-1]))
        times.append(
            travel_s(travel, profile) + profile.drop_s + path_s(stroke, profile) + profile.lift_s
        )
    return times


def main() -> None:
    import pandapen as pp

    drawing = pp.text_drawing("Sphinx of quartz", height_m=0.03)
    strokes = list(drawing.strokes)
    for name, profile in PROFILES.items():
        total = sum(stroke_times_s(strokes, profile))
        print(f"'Sphinx of quartz' 30 mm, {len(strokes)} strokes, on saxi's {name}: {total:.1f} s")


if __name__ == "__main__":
    main()
