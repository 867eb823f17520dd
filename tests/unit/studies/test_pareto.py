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


def test_three_objectives_by_hand():
    # (1,1,5) (1,5,1) (5,1,1) trade off; (2,2,2) is beaten by none; (2,2,3) by (2,2,2);
    # (1,1,5) twice: equal rows do not dominate each other
    scores = [[1, 1, 5], [1, 5, 1], [5, 1, 1], [2, 2, 2], [2, 2, 3], [1, 1, 5]]
    assert pareto_mask(scores).tolist() == [True, True, True, True, False, True]


def test_ties_in_the_first_of_two_objectives():
    # (1,2) beats (1,3) (equal first, better second); (0,5) and (1,2) trade off
    assert pareto_mask([[1, 3], [1, 2], [0, 5], [0, 5]]).tolist() == [False, True, True, True]


def test_agrees_with_a_brute_force_check_on_rounded_random_sets():
    from fsae_mbs.studies.pareto import dominates

    rng = np.random.default_rng(3)
    for objectives in (2, 3, 4):
        scores = np.round(rng.random((400, objectives)), 1)  # many ties
        brute = ~np.array([dominates(scores, row).any() for row in scores])
        assert pareto_mask(scores).tolist() == brute.tolist()
