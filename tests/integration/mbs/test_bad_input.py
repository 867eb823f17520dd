"""Bad input ends a run with a clear error, the time and the rows so far; never a hang or NaN."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from fsae_mbs.drivers.open_loop import OpenLoopDriver
from fsae_mbs.errors import AssemblyError, SimulationError
from fsae_mbs.mbs import Simulation, SimulationSettings, build_model
from fsae_mbs.vehicle import Hardpoint


@dataclasses.dataclass(frozen=True)
class Cliff:
    """A road that drops 5 m at x = 8 m."""

    def surface(self, x, y, t):
        return (0.0 if x < 8.0 else -5.0, 0.0, 0.0, 1.0)

    def velocity(self, x, y, z, t):
        return (0.0, 0.0, 0.0)

    def describe(self):
        return {"road": "cliff"}


def _check_partial(error: SimulationError, before_s: float) -> None:
    partial = error.value.partial
    assert partial is not None and len(partial) > 2
    assert partial.final("time_s") <= error.value.time_s + 1e-9
    assert error.value.time_s < before_s
    for name in partial.channels:
        assert np.all(np.isfinite(partial[name])), name


def test_hardpoints_that_cannot_assemble(reference_vehicle):
    rear = reference_vehicle.rear
    points = dict(rear.hardpoints)
    points["lca_outer"] = Hardpoint(points["lca_rear"].position, True)  # a zero-length arm
    car = dataclasses.replace(reference_vehicle, rear=dataclasses.replace(rear, hardpoints=points))
    with pytest.raises(AssemblyError, match="rear .* lca_rear .* zero length"):
        build_model(car)
    with pytest.raises(AssemblyError, match="zero length"):
        Simulation(car, OpenLoopDriver(), SimulationSettings(end_time_s=0.1)).run()


def test_unreachable_alignment_cannot_assemble(reference_vehicle):
    """A static camber of -69 deg is beyond any shim the linkage can take."""
    setup = reference_vehicle.setup
    bad = setup.replace(front=dataclasses.replace(setup.front, static_camber_rad=-1.2))
    with pytest.raises(AssemblyError, match="alignment|assemble"):
        build_model(reference_vehicle.with_setup(bad))


def test_tyre_that_loses_the_ground(reference_vehicle):
    settings = SimulationSettings(end_time_s=3.0, initial_speed_m_per_s=15.0, road=Cliff())
    with pytest.raises(SimulationError, match="lost the ground") as error:
        Simulation(reference_vehicle, OpenLoopDriver(), settings).run()
    assert "wheel f" in str(error.value) and "t = 0." in str(error.value)
    _check_partial(error, before_s=1.0)


def test_diverging_step(reference_vehicle):
    """An absurd step (250 ms) with a steering step: the run diverges and stops cleanly
    (80 ms, which diverged while the tyre coupling was explicit, now runs)."""
    driver = OpenLoopDriver(steering_wheel_rad=([0.0, 0.5, 0.6], [0.0, 0.0, 2.0]))
    settings = SimulationSettings(step_s=0.25, end_time_s=3.0, initial_speed_m_per_s=15.0)
    with pytest.raises(SimulationError, match="diverged|not finite|lost the ground") as error:
        Simulation(reference_vehicle, driver, settings).run()
    _check_partial(error, before_s=3.0)


def test_driver_nan_input(reference_vehicle):
    driver = OpenLoopDriver(throttle=lambda t: math.nan if t > 0.3 else 0.0)
    settings = SimulationSettings(end_time_s=1.0, initial_speed_m_per_s=10.0)
    with pytest.raises(SimulationError, match="throttle is nan") as error:
        Simulation(reference_vehicle, driver, settings).run()
    assert error.value.time_s == pytest.approx(0.3, abs=0.003)
    _check_partial(error, before_s=0.4)
