"""How fast: time laws within the joint limits, for the strokes, the pen-up moves, the circle.

``optimal`` gives each stroke piece TOPP-RA's fastest law (joint velocity, acceleration,
torque with the pen's force, the pen-speed cap), and each hop between strokes likewise,
smoothed for the jerk; ``travel`` has ruckig's rest-to-rest move along a line (for the
approach); ``circle`` the seed's circle. Uses every part below it:
``robot``, ``drawing``, ``path``, ``tracking``, ``checks``.
"""

from pandapen.timing.circle import optimal_circle
from pandapen.timing.optimal import OptimalTiming, optimal_laws, scaled_limits, toppra_law
from pandapen.timing.travel import rest_to_rest_1d

__all__ = [
    "OptimalTiming",
    "optimal_circle",
    "optimal_laws",
    "rest_to_rest_1d",
    "scaled_limits",
    "toppra_law",
]
