"""Which limit holds the motion back, and for what share of its time.

At each sample where the arm moves, every limit is used by some share: the pen's speed
of its cap, each joint's velocity, acceleration and jerk of their limits, each joint's
torque and torque rate of theirs. The limit nearest to its bound there is the one that
binds; over the moving samples, the share each binds for says what a faster drawing
would have to relax (a time-optimal law is near one of them almost everywhere; at
constant pen speed the pen's speed binds).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pandapen._validation import FloatArray
from pandapen.checks.limits import torque_rate_of
from pandapen.checks.motion import JointMotion
from pandapen.robot.limits import published_limits
from pandapen.robot.model import PenModel
from pandapen.robot.velocity_limits import joint_velocity_limits

__all__ = ["LIMITS", "BindingShares", "binding_shares"]

LIMITS = (
    "pen speed",
    "joint velocity",
    "joint acceleration",
    "joint jerk",
    "torque",
    "torque rate",
)
"""The limits, in the order they are reported."""


@dataclass(frozen=True)
class BindingShares:
    """The share of the moving time each limit binds for.

    Attributes:
        shares: One per ``LIMITS`` entry, summing to 1 over the moving samples.
        moving_s: The time the arm moves [s].
        mean_use: The binding limit's mean share of its bound while moving.
    """

    shares: tuple[float, ...]
    moving_s: float
    mean_use: float

    def as_dict(self) -> dict[str, float]:
        """The shares by limit name."""
        return dict(zip(LIMITS, self.shares, strict=True))

    def describe(self) -> str:
        """The limits that bind, largest share first (``"joint acceleration 62%, ..."``)."""
        ranked = sorted(self.as_dict().items(), key=lambda item: -item[1])
        return ", ".join(f"{name} {share:.0%}" for name, share in ranked if share >= 0.005)


def binding_shares(
    model: PenModel,
    motion: JointMotion,
    torque_Nm: FloatArray | None,
    pen_speed_m_s: FloatArray,
    speed_cap_m_s: FloatArray,
    speed_factor: float = 1.0,
) -> BindingShares:
    """Which limit is nearest its bound at each moving sample, as shares of the time.

    Args:
        model: The model (its robot's limits).
        motion: The joint motion.
        torque_Nm: The full dynamics' torques at its samples, (K, 7) [Nm], or None.
        pen_speed_m_s: The pen tip's speed at its samples, (K,) [m/s].
        speed_cap_m_s: The pen's speed cap there, (K,) [m/s].
        speed_factor: The share of the joints' velocity, acceleration and jerk limits the
            motion was planned to (the torques' are whole).

    Returns:
        The shares (all zero when nothing moves).
    """
    limits = published_limits(model.robot)
    low, high = joint_velocity_limits(model, motion.q_rad)
    k = speed_factor
    qd = motion.qd_rad_s
    velocity = np.where(qd >= 0.0, qd / high, qd / low).max(axis=1) / k
    use = [
        np.asarray(pen_speed_m_s) / np.maximum(speed_cap_m_s, 1e-12),
        velocity,
        (np.abs(motion.qdd_rad_s2) / (k * limits.qdd_max_rad_s2)).max(axis=1),
        (np.abs(motion.jerk_rad_s3) / (k * limits.jerk_max_rad_s3)).max(axis=1),
    ]
    if torque_Nm is not None:
        rate = torque_rate_of(motion.t_s, torque_Nm)
        use.append((np.abs(torque_Nm) / limits.tau_max_Nm).max(axis=1))
        use.append((np.abs(rate) / limits.tau_rate_max_Nm_s).max(axis=1))
    else:
        use += [np.zeros(len(qd)), np.zeros(len(qd))]
    table = np.column_stack(use)
    moving = np.abs(qd).max(axis=1) > 1e-6
    if not moving.any():
        return BindingShares(tuple(0.0 for _ in LIMITS), 0.0, 0.0)
    binding = np.argmax(table[moving], axis=1)
    counts = np.bincount(binding, minlength=len(LIMITS))
    dt = float(motion.t_s[1] - motion.t_s[0]) if len(motion.t_s) > 1 else 0.0
    return BindingShares(
        tuple(float(c) / moving.sum() for c in counts),
        float(moving.sum()) * dt,
        float(table[moving].max(axis=1).mean()),
    )
