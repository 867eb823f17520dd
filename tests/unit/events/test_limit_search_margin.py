"""The limit-speed search on a synthetic stability margin: the limit is the margin's zero
to the resolution, continuous in the car, in few runs; without a margin it bisects.

The synthetic margin copies the skidpad's (docs/procedures.md, Skidpad): the fraction of
the steering wheel's 95 %-lock limit left, falling ever faster towards the limit (the
reference car's quick runs: 66.6 deg at 39.6 km/h, 86.1 at 41.6, 109.3 at 42.6 of a
114 deg limit), and a run beyond the limit ends on the abort with no margin measured."""

import numpy as np
import pytest

from fsae_mbs.events.search import (
    BISECTION,
    MARGIN,
    SearchRun,
    at_limit,
    limit_speed_search,
)
from fsae_mbs.units import KPH

RESOLUTION = 0.05 * KPH  #: the skidpad's resolution, m/s


def steering_margin(speed: float, limit: float) -> float:
    """1 - (steering used / steering allowed), zero at ``limit``: the steering demand of a
    car whose grip runs out 0.3 m/s beyond it (the demand grows as 1 / (v_fold - v)),
    with 0.4 of the margin left 4 km/h below the limit as on the reference car."""
    fold = limit + 0.3
    rate = 0.4 / (1.0 / 0.3 - 1.0 / (fold - (limit - 4.0 * KPH)))
    return rate * (1.0 / 0.3 - 1.0 / (fold - speed))


def aborting_runs(limit: float, calls: list | None = None):
    """``run_at`` of a car whose limit is ``limit``: stable runs measure the margin, an
    unstable one is ended by the abort (no margin)."""

    def run_at(speed: float) -> SearchRun:
        if calls is not None:
            calls.append(speed)
        if speed <= limit:
            margins = {"steering lock": steering_margin(speed, limit)}
            return SearchRun(speed, True, "", {"lap_s": 50.0 / speed}, margins)
        return SearchRun(speed, False, "understeer")

    return run_at


def search(run_at, start=11.0, max_runs=12):
    """The skidpad's search steps (4 km/h) and resolution."""
    return limit_speed_search(run_at, start, 4.0 * KPH, RESOLUTION, max_runs=max_runs)


def test_the_limit_is_the_margins_zero_to_the_resolution():
    limit = 11.83  # m/s
    outcome = search(aborting_runs(limit))
    assert outcome.method == MARGIN and outcome.fitted[-1].stable
    assert abs(outcome.limit_speed_m_per_s - limit) < 0.1 * RESOLUTION  # the line is near
    assert 0.0 <= outcome.resolution_m_per_s <= RESOLUTION
    assert outcome.best.speed_m_per_s <= outcome.limit_speed_m_per_s < limit + RESOLUTION


def test_the_margin_needs_fewer_runs_than_bisection_to_the_same_resolution():
    with_margin, bisecting = [], []
    for limit in np.linspace(11.5, 12.5, 41):  # m/s
        with_margin.append(len(search(aborting_runs(limit)).runs))

        def without_margin(speed, limit=limit):
            return SearchRun(speed, speed <= limit, "")

        outcome = search(without_margin, max_runs=20)
        assert outcome.method == BISECTION
        assert outcome.lowest_unstable_m_per_s - outcome.limit_speed_m_per_s <= RESOLUTION
        bisecting.append(len(outcome.runs))
    assert all(a <= b for a, b in zip(with_margin, bisecting, strict=True))
    assert np.mean(with_margin) <= np.mean(bisecting) - 1.5  # 7.7 against 9.4 runs


def test_the_limit_follows_a_small_change_of_the_car_at_every_step():
    # a bisection to 1.5 km/h moves in steps of its bracket; the margin's zero moves with
    # the car: each 0.02 m/s more grip gives a higher limit, by 0.02 m/s within resolution
    limits = [11.80 + 0.02 * k for k in range(8)]
    found = [search(aborting_runs(v)).limit_speed_m_per_s for v in limits]
    steps = [b - a for a, b in zip(found, found[1:], strict=False)]
    assert all(step > 0.0 for step in steps)
    assert steps == pytest.approx([0.02] * len(steps), abs=0.5 * RESOLUTION)


def test_a_measured_margin_beyond_the_limit_is_interpolated():
    # a run that completes beyond the limit (the steering oscillates more than allowed)
    # measures a negative margin: the zero lies between it and the highest stable run
    limit = 11.83

    def run_at(speed):
        margin = 0.3 * (limit - speed)
        return SearchRun(speed, margin > 0.0, "", None, {"steering oscillation": margin})

    outcome = search(run_at)
    assert outcome.method == MARGIN and not outcome.fitted[-1].stable
    assert outcome.limit_speed_m_per_s == pytest.approx(limit, abs=1e-9)  # a linear margin
    assert len(outcome.runs) <= 4


def test_a_margin_that_does_not_limit_falls_back_to_bisection():
    # the runs fail for something the margin does not see (a wheel lifts): its line's zero
    # lies beyond the unstable runs, so the search bisects and keeps the highest stable run
    limit = 11.83

    def run_at(speed):
        return SearchRun(speed, speed <= limit, "", None, {"lane": 0.5 - 0.01 * speed})

    outcome = search(run_at, max_runs=20)
    assert outcome.method == BISECTION and outcome.fitted == ()
    assert outcome.limit_speed_m_per_s == outcome.best.speed_m_per_s
    assert outcome.limit_speed_m_per_s <= limit < outcome.lowest_unstable_m_per_s


def test_figures_at_the_limit_are_linear_through_the_two_highest_stable_runs():
    limit = 11.83
    outcome = search(aborting_runs(limit))
    figures, speeds = at_limit(outcome, lambda run: run.result)
    low, high = speeds
    assert low < high == outcome.best.speed_m_per_s < outcome.limit_speed_m_per_s
    # 50 / v is nearly straight over 0.05 km/h: the line through the runs meets it there
    expected = 50.0 / outcome.limit_speed_m_per_s
    assert figures["lap_s"] == pytest.approx(expected, rel=1e-5)
    slope = (50.0 / high - 50.0 / low) / (high - low)
    assert figures["lap_s"] == pytest.approx(
        50.0 / high + slope * (outcome.limit_speed_m_per_s - high), rel=1e-12
    )


def test_the_criterion_the_unstable_run_fails_is_the_one_interpolated():
    # the highest stable run is nearest its steering-lock limit, the lowest unstable one
    # fails on oscillation: the limit is where the oscillation margin crosses zero (its own
    # line), not the zero of the least margin's line across the change of criterion
    def run_at(speed):
        margins = {"steering lock": 0.1 - 0.01 * (speed - 11.0),
                   "steering oscillation": 2.0 * (11.9 - speed)}  # fmt: skip
        return SearchRun(speed, min(margins.values()) > 0.0, "", None, margins)

    outcome = search(run_at)
    assert outcome.method == MARGIN and outcome.criterion == "steering oscillation"
    assert outcome.limit_speed_m_per_s == pytest.approx(11.9, abs=1e-9)
