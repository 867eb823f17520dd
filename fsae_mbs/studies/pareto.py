"""The Pareto front of cases scored on several objectives (smaller is better)."""

from __future__ import annotations

import numpy as np


def pareto_mask(scores) -> np.ndarray:
    """True for each row of ``scores`` (cases x objectives, smaller better) that no other
    row dominates (no worse in every objective and better in one). NaN rows are False.

    Examples
    --------
    >>> pareto_mask([[1.0, 3.0], [2.0, 2.0], [3.0, 3.0]]).tolist()
    [True, True, False]
    """
    scores = np.asarray(scores, dtype=float)
    valid = np.all(np.isfinite(scores), axis=1)
    mask = np.zeros(len(scores), dtype=bool)
    for i in np.flatnonzero(valid):
        others = scores[valid]
        dominated = np.any(np.all(others <= scores[i], axis=1) & np.any(others < scores[i], axis=1))
        mask[i] = not dominated
    return mask
