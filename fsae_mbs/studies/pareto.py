"""The Pareto front of cases scored on several objectives (smaller is better).

:func:`pareto_mask` is exact and fast enough for a million surrogate evaluations. Two
objectives: one sort and a running minimum. More: pymoo's compiled non-dominated sort
(the ``optimise`` extra), else elimination.
Elimination (:func:`_eliminate`): the point of least summed normalised score is on the
front, since a point dominating it would have a smaller sum, and every point it
dominates goes in one vectorised comparison.
"""

from __future__ import annotations

import numpy as np

#: Front points found by elimination before the rest goes to the non-dominated sort.
HEADS = 32


def dominates(a, b) -> np.ndarray:
    """True where row ``a`` dominates row ``b`` (no worse anywhere, better somewhere);
    broadcasts over leading axes."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.all(a <= b, axis=-1) & np.any(a < b, axis=-1)


def pareto_mask(scores) -> np.ndarray:
    """True for each row of ``scores`` (cases x objectives, smaller better) that no other
    row dominates (no worse in every objective and better in one). NaN rows are False;
    equal rows do not dominate each other (both are kept).

    Examples
    --------
    >>> pareto_mask([[1.0, 3.0], [2.0, 2.0], [3.0, 3.0]]).tolist()
    [True, True, False]
    """
    scores = np.asarray(scores, dtype=float)
    if scores.ndim != 2:
        raise ValueError("scores must be a 2-D array (cases x objectives)")
    mask = np.zeros(len(scores), dtype=bool)
    valid = np.flatnonzero(np.all(np.isfinite(scores), axis=1))
    if valid.size == 0:
        return mask
    points = scores[valid]
    if points.shape[1] == 1:
        keep = points[:, 0] == points[:, 0].min()
    elif points.shape[1] == 2:
        keep = _front_of_two(points)
    else:
        keep = _front_of_many(points)
    mask[valid[keep]] = True
    return mask


def _front_of_two(points: np.ndarray) -> np.ndarray:
    """Non-dominated mask of two objectives: sort by the first, then a running minimum."""
    order = np.lexsort((points[:, 1], points[:, 0]))
    first, second = points[order, 0], points[order, 1]
    starts = np.flatnonzero(np.r_[True, first[1:] != first[:-1]])
    group = np.repeat(np.arange(starts.size), np.diff(np.r_[starts, first.size]))
    group_min = second[starts]  # sorted by the second within a group
    before = np.r_[np.inf, np.minimum.accumulate(group_min)[:-1]]
    dominated = (before[group] <= second) | (group_min[group] < second)
    keep = np.zeros(points.shape[0], dtype=bool)
    keep[order] = ~dominated
    return keep


def _front_of_many(points: np.ndarray) -> np.ndarray:
    """Non-dominated mask of three or more objectives: pymoo's compiled non-dominated
    sort when it is installed, else :func:`_eliminate` (exact both)."""
    low, high = points.min(axis=0), points.max(axis=0)
    span = np.where(high > low, high - low, 1.0)
    order = np.argsort(((points - low) / span).sum(axis=1), kind="stable")
    heads, survivors = _eliminate(points[order], steps=HEADS)  # most points go here
    keep = np.zeros(points.shape[0], dtype=bool)
    keep[order[heads]] = True
    if survivors.size:
        keep[order[survivors[_nondominated(points[order[survivors]])]]] = True
    return keep


def _nondominated(points: np.ndarray) -> np.ndarray:
    """Non-dominated mask of ``points`` (in order of increasing summed score)."""
    try:
        from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting  # lazy: pymoo
    except ImportError:
        return _eliminate(points)
    front = NonDominatedSorting(method="efficient_non_dominated_sort").do(
        points, only_non_dominated_front=True
    )
    keep = np.zeros(points.shape[0], dtype=bool)
    keep[np.asarray(front, dtype=int)] = True
    return keep


def _eliminate(points: np.ndarray, steps: int | None = None):
    """Non-dominated mask of ``points`` given in order of increasing summed score; with
    ``steps``, after that many front points: (their indices, the indices no one of them
    dominates)."""
    alive = np.arange(points.shape[0])
    keep = np.zeros(points.shape[0], dtype=bool)
    if steps is not None:
        found = []
        while alive.size and len(found) < steps:
            head = points[alive[0]]
            found.append(alive[0])
            others = points[alive[1:]]
            beaten = np.all(head <= others, axis=1) & np.any(head < others, axis=1)
            alive = alive[1:][~beaten]
        return np.array(found, dtype=int), alive
    while alive.size:
        head = points[alive[0]]
        keep[alive[0]] = True
        rest = alive[1:]
        others = points[rest]
        beaten = np.all(head <= others, axis=1) & np.any(head < others, axis=1)
        alive = rest[~beaten]
    return keep
