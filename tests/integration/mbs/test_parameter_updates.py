"""The runtime writes Exudyn parameters only when they change: none may go stale.

Reference: the tyre spring the model integrates must carry the stiffness and damping of
the tyre law at the last evaluated deflection and road normal (runtime.py,
``_tyre_linearisation``), on a flat road (damping constant) and on a tilting one (the
normal turns every step).
"""

from __future__ import annotations

import math

import pytest

from fsae_mbs.drivers.open_loop import OpenLoopDriver
from fsae_mbs.mbs import FlatRoad, Simulation, SimulationSettings, TiltingPlatform

RUNS = {
    "flat, turning at 15 m/s": (FlatRoad(), 15.0),
    "tilting at rest": (TiltingPlatform(rate_rad_per_s=math.radians(20.0)), 0.0),
}


@pytest.mark.parametrize("run", RUNS)
def test_tyre_springs_carry_the_law_at_the_last_state(reference_vehicle, run):
    road, speed = RUNS[run]
    driver = OpenLoopDriver(throttle=0.3 if speed else 0.0, gear=2 if speed else 0,
                            steering_wheel_rad=([0.0, 0.3], [0.0, 0.2]))  # fmt: skip
    settings = SimulationSettings(
        end_time_s=0.3, initial_speed_m_per_s=speed, initial_gear=2 if speed else 0, road=road
    )
    simulation = Simulation(reference_vehicle, driver, settings)
    simulation.run()
    runtime, mbs = simulation.runtime, simulation.model.mbs
    for i, item in enumerate(simulation.model.corners):
        record, _, n = runtime.results[i]
        assert record[2] > 0.0  # on the road
        wheel = runtime.wheels[i].tyre
        k, c = wheel.vertical_stiffness(record[9]), wheel.vertical_damping
        stiffness = mbs.GetObjectParameter(item.tyre_spring, "stiffness")
        damping = mbs.GetObjectParameter(item.tyre_spring, "damping")
        assert list(stiffness) == pytest.approx([k * n[j] ** 2 for j in range(3)], rel=1e-12)
        assert list(damping) == pytest.approx([c * n[j] ** 2 for j in range(3)], rel=1e-12)
