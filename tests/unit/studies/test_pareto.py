"""The Pareto front: cases no other case beats in every objective."""

from __future__ import annotations

import numpy as np

from fsae_mbs.studies.pareto import pareto_mask


def test_the_front_of_a_known_set():
    # (1,4), (2,2), (4,1) trade off; (3,3) is beaten by (2,2); (2,2) twice: both kept
    scores = [[1, 4], [2, 2], [3, 3], [4, 1], [2, 2], [np.nan, 0]]
    assert pareto_mask(scores).tolist() == [True, True, False, True, True, False]


def test_one_objective_front_is_the_minimum():
    values = np.array([[3.0], [1.0], [2.0]])
    assert pareto_mask(values).tolist() == [False, True, False]
