"""Step-size convergence: halving the default step barely changes a reference manoeuvre.

The reference manoeuvre: 15 m/s in second gear, throttle and steering ramped from 0.5 s to
1.5 s (to 0.4 rad at the steering wheel: about 1.1 g), held to 3 s. The throttle, 0.26 to
0.52, gives the drive torque that 0.2 to 0.4 gave with the engine before its calibration
(torque level x 0.765, docs/calibration.md). Stated tolerance (settings.py): halving
the default h = 5 ms changes every end value by less than 0.5 % and no time history
(after the first 0.2 s) by more than 1 % of its range, accelerations 3 % (measured: end
values <= 0.14 %, histories <= 0.8 %, lateral acceleration 0.65 %; at the old 2 ms, with
ground-fixed tyre loads, the side slip's end value moved 0.46 %).
"""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.drivers.open_loop import OpenLoopDriver
from fsae_mbs.mbs import Simulation, SimulationSettings

CHANNELS = (
    "chassis_roll_deg", "yaw_rate_deg_per_s", "side_slip_deg", "fz_fl_n", "fz_fr_n",
    "fz_rl_n", "fz_rr_n", "fy_fl_n", "fx_rl_n", "speed_m_per_s", "slip_angle_fl_deg",
    "wheel_travel_fl_mm", "spring_force_fr_n",
)  # fmt: skip
ACCELERATIONS = ("chassis_ay_m_per_s2",)


def _run(vehicle, step):
    driver = OpenLoopDriver(
        throttle=([0.0, 0.5, 1.5], [0.26, 0.26, 0.52]),
        steering_wheel_rad=([0.0, 0.5, 1.5], [0.0, 0.0, 0.4]),
        gear=2,
    )
    settings = SimulationSettings(
        step_s=step, end_time_s=3.0, initial_speed_m_per_s=15.0, initial_gear=2
    )
    return Simulation(vehicle, driver, settings).run()


@pytest.mark.slow  # a run at two step sizes
def test_halving_the_step_changes_results_little(reference_vehicle):
    step = SimulationSettings().step_s
    coarse, fine = _run(reference_vehicle, step), _run(reference_vehicle, step / 2)
    assert fine.final("chassis_ay_m_per_s2") > 8.0  # a real turn
    t = fine["time_s"]
    late = t >= 0.2
    for name in CHANNELS + ACCELERATIONS:
        assert coarse.final(name) == pytest.approx(fine.final(name), rel=5e-3), name
        change = np.abs(np.interp(t, coarse["time_s"], coarse[name]) - fine[name])[late]
        limit = 0.03 if name in ACCELERATIONS else 0.01
        assert np.max(change) < limit * np.ptp(fine[name][late]), name
