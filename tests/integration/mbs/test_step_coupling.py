"""The once-per-step tyre coupling the larger default step relies on.

References: the spin damper's coefficient is defined as half the step's sensitivity of
the tyre's axial moment to the wheel spin (tyre_force.py), so a finite difference of
:meth:`WheelContact.evaluate` itself must give twice it; and the tyre spring the model
integrates must carry the stiffness and damping of the tyre law at the last evaluated
deflection (the runtime writes them only when they change).
"""

from __future__ import annotations

import pytest

from fsae_mbs.drivers.open_loop import OpenLoopDriver
from fsae_mbs.mbs import FlatRoad, Simulation, SimulationSettings
from fsae_mbs.mbs.tyre_force import WheelContact, WheelTyre
from fsae_mbs.tyre import Pac2002Tyre

SPEED = 15.0
FZ = 700.0


def _axial_moment(wheel, spin, dt):
    """Axial moment and record of one evaluation, upright level at speed, fresh slip state."""
    contact = WheelContact(wheel, FlatRoad())
    height = wheel.unloaded_radius - wheel.deflection(FZ)
    _, _, axial, _, _, record = contact.evaluate(
        0.0, dt, (0.0, 0.0, height), (SPEED, 0.0, 0.0), (1, 0, 0, 0, 1, 0, 0, 0, 1),
        (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), spin,
    )  # fmt: skip
    return axial, record


@pytest.mark.parametrize("slip", [0.0, 0.01, -0.01])
def test_spin_damper_carries_half_the_steps_slip_response(reference_vehicle, slip):
    vehicle = reference_vehicle
    tyre = Pac2002Tyre.from_tir(vehicle.tyre_file).for_side("left")
    wheel = WheelTyre(tyre, vehicle.setup.axle("front").tyre_pressure_pa)
    dt = SimulationSettings().step_s
    spin = SPEED / wheel.rolling_radius(FZ, SPEED / wheel.unloaded_radius) * (1.0 + slip)
    axial, record = _axial_moment(wheel, spin, dt)
    delta = 1e-6 * spin
    sensitivity = -(_axial_moment(wheel, spin + delta, dt)[0] - axial) / delta
    # linear range, so Kxk at zero slip is the slope; the rolling radius' own spin
    # dependence is the rest (measured 1 %)
    assert record[17] == pytest.approx(0.5 * sensitivity, rel=0.02)


def test_tyre_springs_carry_the_law_at_the_last_deflection(reference_vehicle):
    driver = OpenLoopDriver(throttle=0.3, steering_wheel_rad=([0.0, 0.3], [0.0, 0.2]), gear=2)
    settings = SimulationSettings(end_time_s=0.3, initial_speed_m_per_s=SPEED, initial_gear=2)
    simulation = Simulation(reference_vehicle, driver, settings)
    simulation.run()
    runtime, mbs = simulation.runtime, simulation.model.mbs
    for i, item in enumerate(simulation.model.corners):
        record, _, n = runtime.results[i]
        wheel = runtime.wheels[i].tyre
        k, c = wheel.vertical_stiffness(record[9]), wheel.vertical_damping
        stiffness = mbs.GetObjectParameter(item.tyre_spring, "stiffness")
        damping = mbs.GetObjectParameter(item.tyre_spring, "damping")
        assert list(stiffness) == pytest.approx([k * n[j] ** 2 for j in range(3)], rel=1e-12)
        assert list(damping) == pytest.approx([c * n[j] ** 2 for j in range(3)], rel=1e-12)
