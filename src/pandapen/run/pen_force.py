"""The pen-force law: the planned push on a board that is not quite where it was planned.

One law, stepped at the controller's rate by ``simulate`` (and meant for ``execute``'s
torque loop, ``force_controller``): stiff in the board's plane, soft along its normal, the force as
feed-forward, and a slow loop on the measured contact force.

- **Contact** is latched: the measured force, low-passed over ``filter_s``, above
  ``touch_N`` is the board, and the pen has left it only once that force has stayed under
  ``release_N`` for ``release_s``. A stiff contact rings at the simulator's step; a law
  that flips with each step's force pushes the pen into the board on one step and lets go
  on the next, a limit cycle of tens of newtons (what broke the law on the seed's board).
- **In the air** the pen follows the plan moved along the normal to the board as felt:
  the plane through the points where it pressed (``SurfaceFit``), or the height last felt
  (``surface_m``: where the pen was while pressed, or where it met the board nearer than
  known). A touch-down that ends on the planned board without having touched it goes on
  at ``touch_m_s`` (the plan's touch speed) to find a board further than planned, at most
  ``max_search_m``; until the first touch the next landing starts from as far as that
  search went (``searched_m``). Where a landing has touched, the reference goes no
  deeper until the pen lifts for the next hop (``floor_m``): a plane fitted elsewhere on a
  tilted board can lie beyond the board here.
- **Pressed** by the plan and touching nothing, the reference goes towards the board at
  ``touch_m_s``, pushing nothing: the pen meets it at a touch speed.
- **In contact** the normal is left free (the reference follows the pen's measured
  height) and the feed-forward is the planned force plus an integral of its error
  (``gain_per_s``); the push is taken up at ``push_rate_N_s`` at most and let go
  ``RAISE_RATIO`` times faster.
- **Safe lift**: where the force leaves its band (above ``band_ratio`` times the planned),
  the integral is reset and nothing pushes, so that the pen yields to the board.

``offset_along_normal_m`` is what the controller adds to the plan's tip along the normal
(positive away from the board).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from pandapen.drawing.board import Board

__all__ = ["RAISE_RATIO", "PenForceLaw", "PenForceState", "SurfaceFit", "misplaced_board"]

RAISE_RATIO = 4.0
"""The reference moves away from the board, and a push is let go, this many times faster."""


@dataclass(frozen=True)
class PenForceLaw:
    """The law's constants.

    Attributes:
        touch_N: A measured force (low-passed over ``filter_s``) above this is the board [N].
        release_N: In contact, the pen has left the board once that force has stayed below
            this for ``release_s`` [N]...
        release_s: ...this long [s]: a contact that rings does not flip the law.
        filter_s: Time constant of the measured force's low-pass [s] (a robot's external
            force estimate is filtered like it).
        gain_per_s: Integral gain of the force error, per second [1/s].
        band_ratio: Above this times the planned force nothing pushes (the integral reset).
        clearance_m: In the air the pen stays at least this far off the board's surface
            as last measured [m].
        touch_m_s: Where the plan presses and the pen touches nothing, the reference goes
            towards the board at this speed [m/s]: the pen meets it at a touch speed.
        offset_rate_m_s: The fastest the reference's offset from the plan changes [m/s].
        max_search_m: The search goes at most this far beyond the planned board [m]
            (no board there: the pen waits there, pressing on nothing).
        push_rate_N_s: The push changes at most this fast [N/s] (the torque rate's bound):
            it is taken up from nothing when the board is felt.
    """

    touch_N: float = 0.5
    release_N: float = 0.2
    release_s: float = 0.02
    filter_s: float = 0.002
    gain_per_s: float = 20.0
    band_ratio: float = 3.0
    clearance_m: float = 1e-3
    touch_m_s: float = 0.0025
    offset_rate_m_s: float = 0.05
    max_search_m: float = 0.01
    push_rate_N_s: float = 250.0

    @classmethod
    def for_plan(cls, touch_speed_m_s: float | None) -> PenForceLaw:
        """The law for a plan: it searches at the plan's touch speed [m/s] (None: its own)."""
        return cls() if touch_speed_m_s is None else cls(touch_m_s=touch_speed_m_s)


@dataclass
class PenForceState:
    """The law's state while it runs.

    Attributes:
        law: The constants.
        surface_m: The board's surface along the normal from the planned one, as last
            measured [m] (positive: nearer the robot); None before the first touch.
        in_contact: Whether the pen is on the board (latched: set by a force above
            ``touch_N``, cleared after ``release_s`` below ``release_N``).
        force_N: The measured force, low-passed [N].
        correction_N: The integral of the force error [N].
        offset_m: The reference's offset from the plan along the normal [m].
        reference_m: The reference's height above the planned board [m].
        felt: The plane through the points where the pen has pressed so far, for the
            height to land at elsewhere on the board.
        quiet_s: How long the force has been below ``release_N`` in contact [s].
        push_N: The push fed forward at the last step [N].
        landed: Whether the pen has touched the board since the plan last lowered it
            (a landing that has not searches on beyond the plan's board).
        searched_m: Before the first touch, the deepest offset searched without meeting
            the board [m]: the board is at least that far, so the next landing goes there
            at the plan's speed, and searches on from there.
        floor_m: The shallowest offset this landing has touched the board at [m] (-inf
            before it touches): the reference goes no deeper until the plan lifts the pen.
    """

    law: PenForceLaw = field(default_factory=PenForceLaw)
    surface_m: float | None = None
    felt: SurfaceFit = field(default_factory=lambda: SurfaceFit())
    in_contact: bool = False
    force_N: float = 0.0
    correction_N: float = 0.0
    offset_m: float = 0.0
    reference_m: float = math.inf
    quiet_s: float = 0.0
    push_N: float = 0.0
    landed: bool = False
    searched_m: float = 0.0
    floor_m: float = -math.inf

    def step(
        self,
        planned_share: float,
        planned_force_N: float,
        height_m: float,
        planned_height_m: float,
        measured_N: float,
        dt_s: float,
        along_m: tuple[float, float] | None = None,
    ) -> tuple[float, bool]:
        """One step: the force to feed forward [N], and whether the normal is left free.

        When it is not, the reference is the plan's moved ``offset_m`` along the normal.

        Args:
            planned_share: The plan's share of the pen force now (0 in the air, 1 drawing).
            planned_force_N: The planned force [N].
            height_m: The pen tip's measured height above the planned board [m].
            planned_height_m: The plan's height there [m].
            measured_N: The measured contact force [N].
            dt_s: The step [s].
            along_m: The pen tip's place on the board (right, up) [m]: the points felt
                are fitted by a plane (``felt``), and in the air the pen lands at the
                plane's height there rather than at the height last felt.
        """
        law = self.law
        self.force_N += dt_s / (law.filter_s + dt_s) * (measured_N - self.force_N)
        self._latch(dt_s)
        # This instant's contact: where the pen is, the board is.
        touching = measured_N > law.touch_N
        if touching and (
            planned_share > 0.0 or self.surface_m is None or height_m > self.surface_m
        ):
            self.surface_m = height_m  # pressed, or met in the air nearer than known
            if along_m is not None:
                self.felt.add(along_m, height_m, dt_s)
        if planned_share <= 0.0:
            # In the air: the plan, moved along the normal to the board as felt (the plane
            # through the points pressed, or the height last felt), so that the pen lands
            # where the board is and hops clear of it; a touch-down that ends on the
            # planned board without having touched it goes on at the touch speed to find
            # a board further than planned.
            self.correction_N = 0.0
            self.push_N = 0.0
            shift = self.searched_m if self.surface_m is None else self.surface_m
            if along_m is not None and self.felt.weight_s > 0.0:
                shift = self.felt.height_m(along_m)
            if touching:
                # The board is where the pen is: the reference goes no deeper (a plane
                # fitted deeper than a tilted board's here would push the pen into it as
                # the plan lifts it off), for the rest of this landing too.
                self.floor_m = max(self.floor_m, height_m - planned_height_m)
            if planned_height_m > law.clearance_m:
                self.landed, self.floor_m = False, -math.inf
            elif touching:
                self.landed = True
            shift = max(shift, self.floor_m)
            if planned_height_m <= 1e-6 and not self.landed:
                shift = max(min(self.offset_m, shift) - law.touch_m_s * dt_s, -law.max_search_m)
                self.offset_m = shift
                self._searched()
            self._toward(shift, dt_s)
            self.reference_m = planned_height_m + self.offset_m
            return 0.0, False
        wanted = planned_share * planned_force_N
        if not self.in_contact:
            # Pressed by the plan, touching nothing: go and find the board, slowly.
            self.correction_N = 0.0
            self.offset_m = max(self.offset_m - law.touch_m_s * dt_s, -law.max_search_m)
            self._searched()
            self.reference_m = planned_height_m + self.offset_m
            return self._pushing(0.0, dt_s), False
        self.offset_m = height_m - planned_height_m  # free along the normal: it is where it is
        self.reference_m = height_m
        if self.force_N > law.band_ratio * max(planned_force_N, 1e-9):
            # Out of its band (an impact, a bump): no push at all, free along the normal,
            # so that the board pushes the pen back (a safe lift) until the force is back.
            self.correction_N = 0.0
            return self._pushing(0.0, dt_s), True
        self.correction_N += law.gain_per_s * (wanted - self.force_N) * dt_s
        self.correction_N = max(-wanted, min(self.correction_N, wanted))
        return self._pushing(wanted + self.correction_N, dt_s), True

    def _pushing(self, goal_N: float, dt_s: float) -> float:
        """The push towards ``goal_N``, taken up at most ``push_rate_N_s``.

        It is let go ``RAISE_RATIO`` times faster: a push left on after the pen has lost
        the board drives it back into the board harder than the search would.
        """
        step = self.law.push_rate_N_s * dt_s
        self.push_N += max(-RAISE_RATIO * step, min(goal_N - self.push_N, step))
        return self.push_N

    def _searched(self) -> None:
        """Before the first touch, keep how far the search has gone without a board."""
        if self.surface_m is None:
            self.searched_m = min(self.searched_m, self.offset_m)

    def _latch(self, dt_s: float) -> None:
        """Contact from the low-passed force, with hysteresis in force and time."""
        law = self.law
        if self.force_N > law.touch_N:
            self.in_contact, self.quiet_s = True, 0.0
        elif self.in_contact and self.force_N < law.release_N:
            self.quiet_s += dt_s
            if self.quiet_s >= law.release_s:
                self.in_contact, self.quiet_s = False, 0.0
        else:
            self.quiet_s = 0.0

    def _toward(self, goal_m: float, dt_s: float) -> None:
        """The offset towards ``goal_m``, away from the board ``RAISE_RATIO`` times faster."""
        step = self.law.offset_rate_m_s * dt_s
        self.offset_m += max(-step, min(goal_m - self.offset_m, RAISE_RATIO * step))


@dataclass
class SurfaceFit:
    """The board's surface as felt: heights h = a + b u + c v fitted by least squares.

    Each point pressed is weighed by its time; the slopes are drawn towards the planned
    board's (none) until the points spread over more than ``spread_m`` (a single stroke
    tells the slope along it, not across it).

    Attributes:
        spread_m: The spread below which the slopes stay near the plan's [m].
        weight_s: The time of the points added so far [s].
    """

    spread_m: float = 0.002
    weight_s: float = 0.0
    _moments: Any = None
    _heights: Any = None

    def add(self, along_m: tuple[float, float], height_m: float, weight_s: float) -> None:
        """Add a point felt at ``along_m`` (right, up) [m], ``height_m`` above the plan."""
        import numpy as np

        if self._moments is None:
            self._moments, self._heights = np.zeros((3, 3)), np.zeros(3)
        phi = np.array([1.0, along_m[0], along_m[1]])
        self._moments += weight_s * np.outer(phi, phi)
        self._heights += weight_s * height_m * phi
        self.weight_s += weight_s

    def height_m(self, along_m: tuple[float, float]) -> float:
        """The fitted surface's height at ``along_m`` [m] (0 before any point)."""
        import numpy as np

        if self._moments is None or self.weight_s <= 0.0:
            return 0.0
        prior = self.weight_s * self.spread_m**2 * np.diag([0.0, 1.0, 1.0])
        a, b, c = np.linalg.solve(self._moments + prior, self._heights)
        return float(a + b * along_m[0] + c * along_m[1])


def misplaced_board(board: Board, offset_m: float, tilt_deg: float) -> Board:
    """A board moved ``offset_m`` along its normal and tilted ``tilt_deg`` about its right.

    The move is towards the robot for a positive offset [m]; the tilt turns the normal
    towards the up axis [deg], about the right axis through the origin. ``board`` itself
    when neither.
    """
    if offset_m == 0.0 and tilt_deg == 0.0:
        return board
    angle = math.radians(tilt_deg)
    normal, up = board.normal_in_world, board.up_in_world
    return Board(
        board.origin_in_world + offset_m * normal,
        math.cos(angle) * normal + math.sin(angle) * up,
        -math.sin(angle) * normal + math.cos(angle) * up,
        board.size_m,
    )
