"""Wheel-lock criterion of the brake test.

Reference: a locked wheel turns at a tenth of its free-rolling speed or less (slip ratio
<= -0.9) for 50 ms while the car moves faster than 1.5 m/s; a braked wheel that keeps
rolling (slip ratio never past -0.05) decelerates with the car to a stop and is not locked.
"""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.events import analysis
from fsae_mbs.events.wheel_lock import lock_times, slip_ratios

RADIUS_M = 0.23
DT = 1e-3


def _stop(decel=7.0, v0=18.0):
    """A straight stop at constant deceleration: time and speed."""
    t = np.arange(0.0, v0 / decel + 0.2, DT)
    return t, np.maximum(v0 - decel * t, 0.0)


def test_slip_ratio_from_spin_speed():
    v = np.array([10.0, 10.0, 10.0, 0.0])
    kappa = slip_ratios(v, {"fl": np.array([10.0, 0.0, 5.0, 0.0]) / RADIUS_M}, RADIUS_M)["fl"]
    np.testing.assert_allclose(kappa, [0.0, -1.0, -0.5, 0.0])
    per_wheel = slip_ratios(v, {"rl": np.full(4, 40.0)}, {"rl": 0.25})["rl"]
    assert per_wheel[0] == pytest.approx(0.0)
    with pytest.raises(ValueError, match="rl"):
        slip_ratios(v, {"rl": np.zeros(4)}, {"rl": 0.0})


def test_a_rolling_wheel_is_not_locked_at_the_stop():
    t, v = _stop()
    spin = 0.95 * v / RADIUS_M  # slip ratio -0.05 all the way down
    kappa = slip_ratios(v, {"fl": spin}, RADIUS_M)
    assert lock_times(t, v, kappa) == {"fl": None}
    # the spin-speed threshold this replaces calls it locked just before the stop
    assert analysis.lock_times(t, v, {"fl": spin}, 0.0)["fl"] is not None


def test_a_locked_wheel_reports_when_it_locked():
    t, v = _stop()
    spin = np.where(t < 1.0, 0.95 * v / RADIUS_M, 0.0)
    locks = lock_times(t, v, slip_ratios(v, {"rl": spin}, RADIUS_M))
    assert locks["rl"] == pytest.approx(1.0, abs=DT)


def test_a_short_lock_or_one_in_the_last_metre_does_not_count():
    t, v = _stop()
    blip = np.where((t >= 1.0) & (t < 1.03), 0.0, 0.95 * v / RADIUS_M)  # 30 ms
    late = np.where(v < 1.4, 0.0, 0.95 * v / RADIUS_M)  # only below 1.5 m/s
    locks = lock_times(t, v, slip_ratios(v, {"fl": blip, "rr": late}, RADIUS_M))
    assert locks == {"fl": None, "rr": None}
    # with a shorter minimum the blip is a lock
    short = lock_times(t, v, slip_ratios(v, {"fl": blip}, RADIUS_M), min_duration_s=0.02)
    assert short["fl"] == pytest.approx(1.0, abs=DT)


def test_start_time_excludes_earlier_samples():
    t, v = _stop()
    kappa = {"fr": np.where(t < 0.5, -1.0, -0.02)}  # "locked" before the brakes went on
    assert lock_times(t, v, kappa)["fr"] == pytest.approx(0.0)
    assert lock_times(t, v, kappa, start_time_s=0.5)["fr"] is None
