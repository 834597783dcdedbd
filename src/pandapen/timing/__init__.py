"""How fast: time laws within the joint limits, for the strokes, the pen-up moves, the circle.

``optimal`` gives each stroke piece TOPP-RA's fastest law (joint velocity, acceleration,
torque with the pen's force, the pen-speed cap), smoothed for the jerk; ``travel`` times
the pen-up moves with ruckig; ``circle`` the seed's circle. Uses every part below it:
``robot``, ``drawing``, ``path``, ``tracking``, ``checks``.
"""

from pandapen.timing.circle import optimal_circle
from pandapen.timing.optimal import OptimalTiming, optimal_laws, scaled_limits, toppra_law
from pandapen.timing.travel import TRAVEL_LIMITS, travel_law

__all__ = [
    "TRAVEL_LIMITS",
    "OptimalTiming",
    "optimal_circle",
    "optimal_laws",
    "scaled_limits",
    "toppra_law",
    "travel_law",
]
