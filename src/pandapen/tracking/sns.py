"""Saturation in the null space: a joint step that meets the pen's task inside boxes.

One SNS step (Flacco, De Luca and Khatib 2012, simplified): the least-norm step plus a
secondary motion in the null space; while a joint leaves its box, the one that leaves it
most is held at its bound and the task is solved again with the others. ``saturated_steps``
takes many such steps at once (one per start of a screening, or one alone), as arrays;
where the joints left free of one lose rank, that one is taken by ``saturated_step``.
"""

from __future__ import annotations

import numpy as np

from pandapen._validation import FloatArray
from pandapen.robot.model import JOINT_NAMES
from pandapen.tracking.task import solver

__all__ = ["saturated_step", "saturated_steps"]


def saturated_steps(
    jac: FloatArray, task: FloatArray, pull: FloatArray, low: FloatArray, high: FloatArray
) -> tuple[FloatArray, list[tuple[str, ...]]]:
    """``saturated_step`` for each of B tasks at once.

    Args:
        jac: The task Jacobians, (B, m, 7).
        task: The pen motions asked for, (B, m), in the Jacobians' rows.
        pull: The secondary joint motions, (B, 7).
        low: Lower bounds of each joint's step, (B, 7).
        high: Upper bounds, (B, 7).

    Returns:
        The joint steps (B, 7), NaN where no finite step meets a task (where
        ``saturated_step`` raises), and for each the joints held at a bound where its
        task could not be met (empty where it was).
    """
    count, rows, joints = jac.shape
    if count == 1:  # one: ``saturated_step``'s Eigen Cholesky costs less than numpy's
        try:
            one, held_one = saturated_step(jac[0], task[0], pull[0], low[0], high[0])
        except np.linalg.LinAlgError:  # not finite
            return np.full((1, joints), np.nan), [()]
        return one[None, :], [held_one]
    free = np.ones((count, joints), dtype=bool)
    held = np.zeros((count, joints))
    step = np.empty((count, joints))
    names: list[tuple[str, ...]] = [()] * count
    todo = np.arange(count)
    width = high - low + 1e-12
    while todo.size:
        active = jac[todo] * free[todo, None, :]
        gram = active @ np.swapaxes(active, 1, 2)
        residual = task[todo] - (jac[todo] @ held[todo, :, None])[:, :, 0]
        pulled = (active @ pull[todo, :, None])[:, :, 0]
        try:
            np.linalg.cholesky(gram)  # every set of free joints keeps its rank
            solved = np.linalg.solve(gram, np.stack([residual, pulled], axis=2))
        except np.linalg.LinAlgError:  # one of them does not: each on its own
            for b in todo.tolist():
                try:
                    step[b], names[b] = saturated_step(jac[b], task[b], pull[b], low[b], high[b])
                except np.linalg.LinAlgError:  # not finite
                    step[b] = np.nan
            break
        moved = np.swapaxes(active, 1, 2) @ solved  # (b, 7, 2)
        trial = held[todo] + moved[:, :, 0] + (pull[todo] - moved[:, :, 1]) * free[todo]
        excess = np.maximum(low[todo] - trial, trial - high[todo]) / width[todo]
        excess[~free[todo]] = -np.inf
        worst = np.argmax(excess, axis=1)
        within = excess[np.arange(len(todo)), worst] <= 1e-12
        step[todo[within]] = trial[within]
        stuck = ~within & (free[todo].sum(axis=1) <= rows)
        for i in np.flatnonzero(stuck).tolist():
            b = int(todo[i])
            step[b] = np.clip(trial[i], low[b], high[b])
            names[b] = tuple(JOINT_NAMES[j] for j in np.flatnonzero(~free[b]))
        again = ~within & ~stuck
        b, j = todo[again], worst[again]
        free[b, j] = False
        held[b, j] = np.clip(trial[again, j], low[b, j], high[b, j])
        todo = b
    return step, names


def saturated_step(
    jac: FloatArray, task: FloatArray, pull: FloatArray, low: FloatArray, high: FloatArray
) -> tuple[FloatArray, tuple[str, ...]]:
    """One SNS step: least norm plus ``pull`` in the null space, joints held in their boxes.

    Args:
        jac: The task Jacobian (m x 7).
        task: The pen motion asked for this step, (m,), in the Jacobian's rows.
        pull: The secondary joint motion, projected into the null space, (7,).
        low: Lower bound of each joint's step, (7,).
        high: Upper bound of each joint's step, (7,).

    Returns:
        The joint step, (7,), inside ``[low, high]``, and the joints held at a bound
        when the task could not be met (empty when it was).
    """
    import eigenpy

    free = np.ones(jac.shape[1], dtype=bool)
    held = np.zeros(jac.shape[1])
    rows = jac.shape[0]
    llt = solver(rows)
    while True:
        active = jac * free
        residual = task - jac @ held
        llt.compute(active @ active.T)
        if llt.info() == eigenpy.ComputationInfo.Success:
            step = held + active.T @ llt.solve(residual)
            step += (pull - active.T @ llt.solve(active @ pull)) * free
        else:  # the joints left free lose rank: the least-squares step, as far as it goes
            pseudo = np.linalg.pinv(active)
            step = held + pseudo @ residual
            step += (pull - pseudo @ (active @ pull)) * free
        excess = np.maximum(low - step, step - high) / (high - low + 1e-12)
        excess[~free] = -np.inf
        worst = int(np.argmax(excess))
        if excess[worst] <= 1e-12:
            return step, ()
        if free.sum() <= rows:  # the task cannot be met inside the boxes
            names = tuple(JOINT_NAMES[j] for j in np.flatnonzero(~free))
            return np.asarray(np.clip(step, low, high), dtype=np.float64), names
        free[worst] = False
        held[worst] = np.clip(step[worst], low[worst], high[worst])
