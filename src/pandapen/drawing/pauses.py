"""Where a drawing stops for the user: a pen change between layers, a refill after so much ink.

A pause comes between two strokes: the pen goes up from the one, across to above the
next, and rests there at the lift height until the user goes on (``path.segments``
plans it, ``run.pauses`` waits at it). Refills are counted in ink drawn since the last
pause: a pause comes before the stroke that would take it past ``split_every_m``; a
stroke longer than that is drawn whole, since a pen lifted mid-stroke leaves a mark.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pandapen.drawing.drawing import Drawing
from pandapen.drawing.layers import Layer, Pause
from pandapen.errors import InvalidParameterError

__all__ = ["with_pauses"]


def with_pauses(
    drawing: Drawing, *, between_layers: bool = False, split_every_m: float | None = None
) -> Drawing:
    """The drawing with its pauses: between its layers, and for refills.

    Args:
        drawing: The ordered drawing (its layers kept: ``svg_drawing(..., by_layer=True)``).
        between_layers: Pause for a pen change before each layer but the first.
        split_every_m: Pause for a refill before the stroke that would take the ink since
            the last pause past this [m]; None for none.

    Returns:
        The drawing, its ``pauses`` in stroke order (none asked: the drawing itself).

    Raises:
        InvalidParameterError: If ``split_every_m`` is not a positive length.
    """
    if split_every_m is not None and not (math.isfinite(split_every_m) and split_every_m > 0.0):
        raise InvalidParameterError("--split-every", split_every_m, "a positive ink length [m]")
    if not between_layers and split_every_m is None:
        return drawing
    lengths = [float(np.linalg.norm(np.diff(s, axis=0), axis=1).sum()) for s in drawing.strokes]
    layer_of = drawing.layer_of or (0,) * len(drawing.strokes)
    layers = drawing.layers or (Layer(1),)
    pauses: list[Pause] = []
    since = 0.0
    for k in range(1, len(drawing.strokes)):
        since += lengths[k - 1]
        layer = layers[layer_of[k]]
        if between_layers and layer_of[k] != layer_of[k - 1]:
            pauses.append(Pause(k, "pen change", layer, since))
            since = 0.0
        elif split_every_m is not None and since + lengths[k] > split_every_m:
            pauses.append(Pause(k, "refill", layer, since))
            since = 0.0
    return dataclasses.replace(drawing, pauses=tuple(pauses))
