"""Steering compliance: the rack body held towards p theta by the steering system's rate.

References: a rigid steering holds the rack at p theta (p the rack ratio, theta the
steering-wheel angle) and a very stiff one must not differ from it; a spring of torsional
stiffness k at the steering wheel lets the rack give way by p T / k under the torque T the
driver holds (Hooke's law through the rack ratio); in a left turn the aligning moments push
the rack to the right, so a softer steering turns the road wheels less for the same
steering-wheel angle, and K_us by steering wheel (tau_s x its angle, docs/procedures.md)
grows by about tau_s (dT / d(a_y / g)) / k: compliance understeer.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fsae_mbs.events import run_event
from fsae_mbs.mbs import Simulation, SimulationSettings

SPEED = 12.0
STEER_RAD = 0.45

#: The long tier: steady turns on the full model at four steering stiffnesses.
pytestmark = pytest.mark.slow


def with_stiffness(vehicle, stiffness):
    steering = dataclasses.replace(vehicle.steering, torsional_stiffness_nm_per_rad=stiffness)
    return dataclasses.replace(vehicle, steering=steering)


def steady_turn(vehicle, speed_hold):
    """Means over 4-6 s of a 12 m/s turn at 0.45 rad of steering wheel (second gear)."""
    driver = speed_hold(SPEED, steering_wheel_rad=lambda t: STEER_RAD * min(t, 1.0), gear=2)
    settings = SimulationSettings(
        end_time_s=6.0, initial_speed_m_per_s=SPEED, initial_gear=2, output_interval_s=0.02
    )
    steady = Simulation(vehicle, driver, settings).run().window(4.0, 6.0)
    names = ("chassis_ay_m_per_s2", "yaw_rate_deg_per_s", "steer_fl_deg", "steer_fr_deg",
             "rack_travel_mm", "steering_wheel_torque_nm")  # fmt: skip
    return {name: float(np.mean(steady[name])) for name in names}


@pytest.fixture(scope="module")
def rigid_turn(reference_vehicle, speed_hold):
    return steady_turn(with_stiffness(reference_vehicle, None), speed_hold)


def test_a_very_stiff_steering_is_the_rigid_one(reference_vehicle, rigid_turn, speed_hold):
    p = reference_vehicle.steering.rack_travel_per_steering_wheel_m_per_rad
    # the rigid rack is a constraint: it holds to the Newton tolerance (about 1e-9 m)
    assert rigid_turn["rack_travel_mm"] == pytest.approx(p * STEER_RAD * 1e3, abs=1e-5)
    # 1e5 N m/rad: 125 times the car's, still well conditioned at the Newton tolerance
    stiff = steady_turn(with_stiffness(reference_vehicle, 1.0e5), speed_hold)
    for name in ("steer_fl_deg", "steer_fr_deg", "yaw_rate_deg_per_s", "chassis_ay_m_per_s2"):
        assert stiff[name] == pytest.approx(rigid_turn[name], rel=2e-3), name
    assert stiff["steering_wheel_torque_nm"] == pytest.approx(
        rigid_turn["steering_wheel_torque_nm"], rel=0.02
    )
    assert 1.0 < rigid_turn["steering_wheel_torque_nm"] < 30.0  # left turn: held left (+)


def test_the_rack_gives_way_by_p_torque_over_stiffness(reference_vehicle, rigid_turn, speed_hold):
    k = 400.0  # N m/rad, soft end of an FSAE steering
    p = reference_vehicle.steering.rack_travel_per_steering_wheel_m_per_rad
    soft = steady_turn(with_stiffness(reference_vehicle, k), speed_hold)
    torque = soft["steering_wheel_torque_nm"]
    given_way_m = p * STEER_RAD - soft["rack_travel_mm"] * 1e-3
    assert given_way_m == pytest.approx(p * torque / k, rel=0.02)
    # the road wheels turn less and the car turns less at the same steering-wheel angle
    assert soft["steer_fl_deg"] < rigid_turn["steer_fl_deg"] - 0.1
    assert soft["yaw_rate_deg_per_s"] < rigid_turn["yaw_rate_deg_per_s"]


def test_compliance_adds_understeer_by_steering_wheel(reference_vehicle):
    tau_s = 0.18  # one ratio for both cars: the gradients differ only by the compliance
    k = 400.0
    summaries = {}
    for name, stiffness in (("rigid", None), ("soft", k)):
        outcome = run_event(
            "step-steer", with_stiffness(reference_vehicle, stiffness), quick=True, tau_s=tau_s
        )
        summaries[name] = outcome.summary
    rigid, soft = summaries["rigid"], summaries["soft"]
    assert rigid["linear_points"] >= 3 and soft["linear_points"] >= 3
    # the torque gradient of the rigid car's steady states
    linear = rigid["points"][: rigid["linear_points"]]
    ay_g = [p["lat_acc_g"] for p in linear]
    torque_per_g = np.polyfit(ay_g, [p["steering_wheel_torque_nm"] for p in linear], 1)[0]
    expected = tau_s * torque_per_g / k  # rad/g
    added = soft["k_us_rad_per_g"] - rigid["k_us_rad_per_g"]
    assert expected > 0.002
    assert added == pytest.approx(expected, rel=0.35)
    # the road wheels see the same car: their gradient barely moves
    road = soft["k_us_road_wheel_rad_per_g"] - rigid["k_us_road_wheel_rad_per_g"]
    assert abs(road) < 0.3 * added
