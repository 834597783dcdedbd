"""What is drawn and where: the board, and the drawing's strokes on it.

``Board`` is a plane placed anywhere (or fitted to touched points, ``board_from_points``);
``Drawing`` is ordered strokes in board coordinates, the one value every source gives:
an SVG file (its fills hatched, what is painted over hidden: ``regions``,
``hatching``), a photograph hatched by tone (``picture``), Hershey text or polylines
(``sources``, through vpype). Knows nothing of the
arm: it uses only the package's ``errors`` and ``_validation``.
"""

from pandapen.drawing.board import SEED_BOARD_ORIGIN, Board, BoardFit, board_from_points
from pandapen.drawing.drawing import (
    DEFAULT_DRAWING_WIDTH_M,
    Drawing,
    drawing_from_polylines,
    fit_drawing,
)
from pandapen.drawing.layers import Layer, Pause
from pandapen.drawing.order import order_strokes
from pandapen.drawing.pauses import with_pauses
from pandapen.drawing.picture import PICTURE_SUFFIXES, picture_drawing
from pandapen.drawing.sources import (
    DEFAULT_FONT,
    circle_drawing,
    font_names,
    text_drawing,
)
from pandapen.drawing.svg_source import svg_drawing

__all__ = [
    "DEFAULT_DRAWING_WIDTH_M",
    "DEFAULT_FONT",
    "PICTURE_SUFFIXES",
    "SEED_BOARD_ORIGIN",
    "Board",
    "BoardFit",
    "Drawing",
    "Layer",
    "Pause",
    "board_from_points",
    "circle_drawing",
    "drawing_from_polylines",
    "fit_drawing",
    "font_names",
    "order_strokes",
    "picture_drawing",
    "svg_drawing",
    "text_drawing",
    "with_pauses",
]
