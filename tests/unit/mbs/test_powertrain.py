"""Per-step powertrain and brake laws (values from vehicle.toml / engine_torque.csv)."""

from __future__ import annotations

import math

import pytest

from fsae_mbs.mbs.powertrain import (
    BrakeLaw,
    EngineLaw,
    clutch_capacity_nm,
    crank_reaction_nm,
    driveline_loss_nm,
    gear_ratio,
    rotor_gyroscopic_moment_nm,
)
from fsae_mbs.units import RPM
from fsae_mbs.vehicle.differential import Differential


def test_engine_torque_map_and_throttle(reference_vehicle):
    pt = reference_vehicle.powertrain
    law = EngineLaw(pt)
    # engine_torque.csv: 42.1 N m at 7500 rpm; 41.7 at 8000 -> 41.9 at 7750
    assert law.full_load_nm(7750 * RPM) == pytest.approx(41.9)
    assert law.full_load_nm(pt.torque_curve_rpm[3] * RPM) == pytest.approx(pt.torque_curve_nm[3])
    # full throttle, mid-range: the whole map torque on the crank (losses on the wheel side)
    assert law.torque_nm(7500 * RPM, 1.0) == pytest.approx(42.1)
    # closed throttle: the drag torque (8 N m)
    assert law.torque_nm(7500 * RPM, 0.0) == pytest.approx(-8.0)
    assert law.torque_nm(7500 * RPM, 1.0, cut=True) == pytest.approx(-8.0)  # shift cut


def test_rev_limiter_and_idle_governor(reference_vehicle):
    pt = reference_vehicle.powertrain
    law = EngineLaw(pt)
    assert law.torque_nm(pt.limiter_speed_rpm * RPM, 1.0) == pytest.approx(-0.0, abs=1e-12)
    below = law.torque_nm((pt.limiter_speed_rpm - 300) * RPM, 1.0)
    assert below == pytest.approx(pt.full_load_torque_nm(pt.limiter_speed_rpm - 300))
    # below idle with the throttle shut the governor drives the crank
    assert law.torque_nm((pt.idle_speed_rpm - 100) * RPM, 0.0) > 0.0


def test_brakes_lag_and_balance(reference_vehicle):
    brakes = reference_vehicle.brakes
    law = BrakeLaw(brakes, 0.62)
    level = law.advance(1.0, brakes.time_constant_s)
    assert level == pytest.approx(1.0 - math.exp(-1.0))  # first order, one time constant
    front, _, rear, _ = law.wheel_torques(1.0)
    assert front == pytest.approx(0.5 * 0.62 * brakes.max_total_torque_nm)
    assert rear == pytest.approx(0.5 * 0.38 * brakes.max_total_torque_nm)


def test_clutch_differential_ratios(reference_vehicle):
    pt = reference_vehicle.powertrain
    assert clutch_capacity_nm(pt, 0.0, 1) == pt.clutch_capacity_nm
    assert clutch_capacity_nm(pt, 1.0, 1) == 0.0
    assert clutch_capacity_nm(pt, 0.0, 0) == 0.0  # neutral
    # bias ratio 2.5: locking torque preload + |T| / 2 (B - 1) / (B + 1); without preload
    # the wheel torques T/2 +- C stand in the ratio B
    lsd = Differential.from_powertrain(pt)
    assert lsd.capacity_nm(-300.0) == pytest.approx(20.0 + 150.0 * 1.5 / 3.5)
    c = lsd.capacity_nm(300.0) - pt.differential_preload_nm
    assert (150.0 + c) / (150.0 - c) == pytest.approx(pt.differential_bias_ratio)
    assert gear_ratio(pt, 1) == pytest.approx(1.60 * 2.50 * 3.50)


def test_driveline_loss_takes_one_minus_efficiency_of_the_driving_torque():
    # eta = 0.8: the wheels get 80 % of 500 N m at the carrier; overrun loses nothing
    assert driveline_loss_nm(500.0, 0.8) == pytest.approx(100.0)
    assert 500.0 - driveline_loss_nm(500.0, 0.8) == pytest.approx(0.8 * 500.0)
    assert driveline_loss_nm(-200.0, 0.8) == 0.0


def test_reactions_of_a_forward_turning_crank_on_the_chassis():
    # J dw/dt = engine + clutch torque on the crank: 50 - 20 = 30 N m accelerating it
    # forward (+y); the chassis gets -30 N m about y, nose up (ISO: + pitch is nose down)
    assert crank_reaction_nm(50.0, -20.0) == pytest.approx(-30.0)
    # left turn (yaw rate +z) with H = 0.05 kg m^2 x 1000 rad/s along +y: -Omega x H =
    # +J w r about x, the car rolls to the right (out of the turn, as the lateral load)
    mx, my, mz = rotor_gyroscopic_moment_nm((0.0, 0.0, 1.2), (0.0, 1.0, 0.0), 50.0)
    assert (mx, my, mz) == pytest.approx((60.0, 0.0, 0.0))
    # a pitch rate turns nothing: the spin axis stays where it is
    assert rotor_gyroscopic_moment_nm((0.0, 0.7, 0.0), (0.0, 1.0, 0.0), 50.0) == (0.0, 0.0, 0.0)
