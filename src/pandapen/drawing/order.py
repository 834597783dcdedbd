"""Strokes merged, cleaned and ordered for the robot's time: 2-opt on what each hop costs.

``order_strokes`` merges the strokes whose ends touch and leaves out those then too short
to draw a line (vpype's ``linemerge`` and ``filter --min-length``), then orders them.

Between two strokes the pen hops: up, across, down. The ups and downs cost the same
whatever the order; what the order changes is how far it goes across, and an arm pays
for a distance as a rest-to-rest move: a short hop's time grows with the square root of
its length, a long one's with its length (``hop_time_s``). The order is improved by
2-opt moves (reverse a run of strokes, each stroke drawn the other way round) while one
shortens the summed hop time, as vpype's ``linesort --two-opt`` does on the summed
length, and by moving one stroke elsewhere (Or-opt: either way round) while that does.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import numpy.typing as npt

from pandapen._validation import FloatArray, nonnegative_float, positive_float
from pandapen.drawing.drawing import Drawing, drawing_from_polylines, polyline_length_m
from pandapen.errors import InvalidParameterError, MissingDependencyError

__all__ = [
    "HOP_ACCELERATION_M_S2",
    "HOP_SPEED_M_S",
    "MERGE_TOLERANCE_M",
    "WINDOW",
    "hop_time_s",
    "order_strokes",
    "order_time_s",
    "two_opt",
    "vpype_package",
]

HOP_SPEED_M_S = 0.5
"""The pen's top speed across a hop, for the cost [m/s] (about what a Panda's joints give
it at speed factor 0.5)."""
HOP_ACCELERATION_M_S2 = 1.5
"""Its acceleration across a hop, for the cost [m/s^2] (likewise)."""
MAX_PASSES = 50
"""2-opt passes at most."""
WINDOW = 400
"""A drawing of more strokes than this tries each 2-opt move only among the strokes this
near in the order, in ``LARGE_PASSES`` passes and without the Or-opt moves: a pass then
costs in proportion to the strokes, not to their square. From the greedy order of 10,000
two-point paths, one such pass took 0.8 s and made the hops 1.4% shorter; two passes with
the Or-opt moves took 6.1 s for 2.4% (in one run): the 1% between is 0.014% of the
drawing's time."""
LARGE_PASSES = 1
MERGE_TOLERANCE_M = 1e-4
"""Strokes whose ends are closer than this on the board are merged into one [m]."""
LENGTH_RTOL = 1e-9
"""A stroke as long as the least length, to this share (rounding), is kept."""


def vpype_package() -> Any:
    """vpype, or the extra to install for it.

    Raises:
        MissingDependencyError: If vpype is not installed.
    """
    try:
        import vpype
    except ImportError:
        raise MissingDependencyError("vpype", "draw", "drawing SVG files and text") from None
    return vpype


def hop_time_s(distance_m: FloatArray) -> FloatArray:
    """The time to cross distances from rest to rest [s].

    At ``HOP_SPEED_M_S`` and ``HOP_ACCELERATION_M_S2``: 2 sqrt(d / a) up to v^2 / a, then
    d / v + v / a.
    """
    d = np.asarray(distance_m, dtype=np.float64)
    v, a = HOP_SPEED_M_S, HOP_ACCELERATION_M_S2
    return np.where(d <= v * v / a, 2.0 * np.sqrt(np.maximum(d, 0.0) / a), d / v + v / a)


def order_time_s(strokes: Sequence[FloatArray]) -> float:
    """The summed cost of the hops between consecutive strokes [s]."""
    if len(strokes) < 2:
        return 0.0
    ends = np.array([s[-1] for s in strokes[:-1]])
    starts = np.array([s[0] for s in strokes[1:]])
    return float(hop_time_s(np.linalg.norm(starts - ends, axis=1)).sum())


def two_opt(strokes: Sequence[FloatArray]) -> list[FloatArray]:
    """The strokes reordered (and some reversed) while a move shortens the hops' time.

    A move reverses the run of strokes i..j: the hop into it then goes to stroke j's end
    and the hop out of it leaves from stroke i's start; the hops inside keep their
    lengths. Each pass tries every i with every j at once (numpy) and applies the best
    move for each i; then every stroke is tried at every other place, either way round
    (``_relocated``, of at most ``WINDOW`` strokes); at most ``MAX_PASSES`` passes of both.

    Args:
        strokes: Polylines (n_i, 2) [m], in order.

    Returns:
        The polylines in the new order, those in reversed runs flipped.
    """
    count = len(strokes)
    if count < 3:
        return [np.asarray(s) for s in strokes]
    start = np.array([s[0] for s in strokes], dtype=np.float64)
    end = np.array([s[-1] for s in strokes], dtype=np.float64)
    order = np.arange(count)
    flipped = np.zeros(count, dtype=bool)

    def cost(a: FloatArray, b: FloatArray) -> FloatArray:
        return hop_time_s(np.linalg.norm(a - b, axis=-1))

    window = count if count <= WINDOW else WINDOW
    for _ in range(MAX_PASSES if count <= WINDOW else LARGE_PASSES):
        improved = False
        for i in range(count):
            j = np.arange(i, min(count, i + window))
            if i == 0:  # a prefix: no hop into it
                old_in, new_in = np.zeros(j.size), np.zeros(j.size)
            else:
                old_in = cost(end[i - 1], start[i])[None].repeat(j.size)
                new_in = cost(end[i - 1][None, :], end[j])
            inner = j < count - 1
            old_out, new_out = np.zeros(j.size), np.zeros(j.size)
            nxt = np.minimum(j + 1, count - 1)
            old_out[inner] = cost(end[j[inner]], start[nxt[inner]])
            new_out[inner] = cost(start[i][None, :], start[nxt[inner]])
            gain = old_in + old_out - new_in - new_out
            best = int(np.argmax(gain))
            if gain[best] <= 1e-12:  # not on rounding errors
                continue
            k = int(j[best])
            # Reverse the run i..k: the order, and each stroke's direction.
            order[i : k + 1] = order[i : k + 1][::-1].copy()
            flipped[i : k + 1] = ~flipped[i : k + 1][::-1]
            start[i : k + 1], end[i : k + 1] = (
                end[i : k + 1][::-1].copy(),
                start[i : k + 1][::-1].copy(),
            )
            improved = True
        relocated = count <= WINDOW and _relocated(start, end, order, flipped, cost, window)
        if not (improved or relocated):
            break
    return [
        np.flip(np.asarray(strokes[o]), axis=0) if f else np.asarray(strokes[o])
        for o, f in zip(order.tolist(), flipped.tolist(), strict=True)
    ]


def _relocated(
    start: FloatArray,
    end: FloatArray,
    order: npt.NDArray[np.int64],
    flipped: npt.NDArray[np.bool_],
    cost: Callable[[FloatArray, FloatArray], FloatArray],
    window: int,
) -> bool:
    """Move single strokes to where they cost least (in place); whether one moved.

    A stroke is tried at the places at most ``window`` away from its own.
    """
    moved = False
    for m in range(len(order)):
        count = len(order)
        before = cost(end[m - 1], start[m]) if m > 0 else 0.0
        after = cost(end[m], start[m + 1]) if m < count - 1 else 0.0
        bridge = cost(end[m - 1], start[m + 1]) if 0 < m < count - 1 else 0.0
        saved = float(before + after - bridge)
        # The others, without m: the stroke goes between k - 1 and k (k = 0: first); the
        # places lo..hi of them, in the window.
        lo, hi = max(0, m - window), min(count - 1, m + window)
        rest = np.delete(np.arange(lo, hi + 1), m - lo)
        s_rest, e_rest = start[rest], end[rest]
        places = len(rest) + 1
        best_gain, best = 1e-12, None
        for reverse in (False, True):
            head, tail = (end[m], start[m]) if reverse else (start[m], end[m])
            into = np.zeros(places)
            out = np.zeros(places)
            old = np.zeros(places)
            into[1:] = cost(e_rest, head[None, :])
            out[:-1] = cost(tail[None, :], s_rest)
            old[1:-1] = cost(e_rest[:-1], s_rest[1:])
            if lo > 0:  # the first place follows the stroke before the window
                into[0] = cost(end[lo - 1], head)
                old[0] = cost(end[lo - 1], start[lo])
            if hi < count - 1:  # the last place precedes the stroke after it
                out[-1] = cost(tail, start[hi + 1])
                old[-1] = cost(end[hi], start[hi + 1])
            gain = saved - (into + out - old)
            k = int(np.argmax(gain))
            if gain[k] > best_gain:
                best_gain, best = float(gain[k]), (lo + k, reverse)
        if best is None:
            continue
        k, reverse = best
        keep = [np.delete(a, m, axis=0) for a in (start, end, order, flipped)]
        head, tail = (
            (end[m].copy(), start[m].copy()) if reverse else (start[m].copy(), end[m].copy())
        )
        start[:] = np.insert(keep[0], k, head, axis=0)
        end[:] = np.insert(keep[1], k, tail, axis=0)
        order[:] = np.insert(keep[2], k, order[m])
        flipped[:] = np.insert(keep[3], k, flipped[m] ^ reverse)
        moved = True
    return moved


def order_strokes(
    drawing: Drawing, merge_tolerance_m: float = MERGE_TOLERANCE_M, min_length_m: float = 0.0
) -> Drawing:
    """Merge strokes whose ends touch, drop the shortest, then order them for short travel.

    vpype's ``LineCollection.merge`` joins strokes (reversing them where that helps);
    strokes then shorter than ``min_length_m`` are left out (vpype's ``filter
    --min-length``: a stroke shorter than the pen's line is wide draws a dot, not a line,
    and costs a whole hop), and a note says how many. The order is vpype's greedy
    nearest-neighbour sort over its ``LineIndex`` (its ``linesort``), from the stroke that
    starts nearest the top left, then improved by 2-opt on the time the robot's hops take
    (``order.two_opt``); the merged strokes' own order is improved likewise, and the order
    whose hops take less time is kept (of more than ``order.WINDOW`` strokes, only the
    better of the two is improved). A drawing with layers is ordered layer by layer, the
    layers kept in their order.

    Args:
        drawing: The placed drawing [m].
        merge_tolerance_m: Largest gap between stroke ends that are merged [m].
        min_length_m: Strokes shorter than this once merged are left out [m]; 0 keeps
            every stroke.

    Returns:
        The drawing with merged, ordered strokes, its notes kept and one added when
        strokes are left out.

    Raises:
        InvalidParameterError: On a bad tolerance, or when every stroke is shorter than
            ``min_length_m``.
    """
    tolerance = positive_float("merge_tolerance", merge_tolerance_m)
    shortest = nonnegative_float("min_length", min_length_m)
    layers = drawing.layer_of if drawing.layers else (0,) * len(drawing.strokes)
    lines: list[FloatArray] = []
    layer_of: list[int] = []
    dropped = 0
    for layer in range(max(len(drawing.layers), 1)):
        own = [s for s, k in zip(drawing.strokes, layers, strict=True) if k == layer]
        ordered, left_out = _ordered(own, tolerance, shortest) if own else ([], 0)
        lines += ordered
        layer_of += [layer] * len(ordered)
        dropped += left_out
    if not lines:
        longest = max(polyline_length_m(stroke) for stroke in drawing.strokes)
        raise InvalidParameterError(
            "min_length", f"{shortest * 1e3:g} mm",
            f"at most the longest stroke's {longest * 1e3:.3g} mm (every stroke is shorter)",
        )  # fmt: skip
    notes = drawing.notes
    if dropped:
        notes += (
            f"{dropped} stroke{'s' if dropped > 1 else ''} shorter than {shortest * 1e3:g} mm "
            "left out (--min-length 0 keeps them)",
        )
    if not drawing.layers:
        return dataclasses.replace(drawing_from_polylines(lines, drawing.source), notes=notes)
    layered = drawing_from_polylines(
        lines, drawing.source, layers=drawing.layers, layer_of=layer_of
    )
    return dataclasses.replace(layered, notes=notes)


def _ordered(
    strokes: Sequence[FloatArray], tolerance_m: float, min_length_m: float
) -> tuple[list[FloatArray], int]:
    """Strokes merged, the shortest left out, the rest ordered, and how many were left out."""
    vpype = vpype_package()
    collection = vpype.LineCollection([s[:, 0] + 1j * s[:, 1] for s in strokes])
    collection.merge(tolerance=tolerance_m, flip=True)
    merged_count = len(collection)
    least = min_length_m * (1.0 - LENGTH_RTOL)  # a dot's mark, the pen's width long, stays
    collection.filter(lambda line: vpype.line_length(line) >= least)
    left_out = merged_count - len(collection)
    lines = list(collection)
    if not lines:
        return [], left_out
    first = min(range(len(lines)), key=lambda i: lines[i][0].real - lines[i][0].imag)
    ordered = [lines.pop(first)]
    if lines:
        index = vpype.LineIndex(lines, reverse=True)
        while len(index) > 0:
            found, reverse = index.find_nearest(ordered[-1][-1])
            line = index.pop(found)
            if line is not None:
                ordered.append(np.flip(line) if reverse else line)
    merged = [np.column_stack([line.real, line.imag]) for line in collection]
    greedy = [np.column_stack([line.real, line.imag]) for line in ordered]
    if len(merged) > WINDOW:  # 2-opt from the better of the two orders alone
        return two_opt(min(greedy, merged, key=order_time_s)), left_out
    # 2-opt from the greedy order and from the merged strokes' own: the better of the two.
    return min(two_opt(greedy), two_opt(merged), key=order_time_s), left_out
