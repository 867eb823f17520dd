"""The skidpad's limit follows small set-up changes (docs/procedures.md, Skidpad): a fine
sweep of the front anti-roll lever (baseline 0.050 m; longer is a softer bar) on the quick
skidpad, full model.

Before, the search bisected to 1.5 km/h and every lever ended on the same 42.57 km/h
entry; over 0.03-0.07 m the circle time fell with the lever only through the run at that
speed. Now the limit is the zero of the runs' stability margin to 0.05 km/h: it rises at
every 2 mm step (about 0.04 km/h each) and the circle time at the limit falls."""

import pytest
from support import REFERENCE_CAR

from fsae_mbs import load_vehicle
from fsae_mbs.events import run_event

LEVERS_M = (0.046, 0.048, 0.050, 0.052, 0.054)
#: The quick search's bracket before (tests/regression/reference_results.json as it was):
#: stable at 42.568 km/h, unstable at 43.568 km/h, the baseline's limit between them.
OLD_BRACKET_KPH = (42.568, 43.568)


@pytest.fixture(scope="module")
def sweep():
    base = load_vehicle(REFERENCE_CAR)
    summaries = []
    for lever in LEVERS_M:
        setup = base.setup.with_values({"front.arb_rocker_lever_m": lever})
        summaries.append(run_event("skidpad", base.with_setup(setup), quick=True).summary)
    return summaries


def test_the_limit_rises_and_the_circle_time_falls_at_every_step(sweep):
    limits = [summary["search"]["limit_speed_kph"] for summary in sweep]
    times = [summary["circle_time_s"] for summary in sweep]
    assert all(b > a for a, b in zip(limits, limits[1:], strict=False)), limits
    assert all(b < a for a, b in zip(times, times[1:], strict=False)), times
    lat = [summary["lat_acc_g"] for summary in sweep]
    assert all(b > a for a, b in zip(lat, lat[1:], strict=False)), lat


def test_each_limit_is_found_on_the_margin_to_the_resolution(sweep):
    for summary in sweep:
        search = summary["search"]
        assert summary["passed"], summary["reason"]
        assert search["limit_speed_resolution_kph"] <= search["resolution_target_kph"] == 0.05
        assert search["method"].startswith("zero of the steering lock margin"), search["method"]
        # the figures are those of the limit, from runs at most the resolution below it
        assert search["highest_stable_kph"] <= search["limit_speed_kph"]
        assert search["limit_speed_kph"] - search["highest_stable_kph"] <= 0.05
        assert summary["entry_speed_kph"] == pytest.approx(search["limit_speed_kph"], abs=1e-3)


def test_the_baseline_limit_lies_in_the_old_searchs_bracket(sweep):
    baseline = sweep[LEVERS_M.index(0.050)]
    low, high = OLD_BRACKET_KPH
    assert low < baseline["search"]["limit_speed_kph"] < high
