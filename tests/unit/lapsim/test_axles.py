"""The quasi-static car's rear axle carries the full model's differential law
(``fsae_mbs.vehicle.differential``; docs/model.md, Differential): its split and its
traction limit equal the law's closed forms.

The reference car's clutch pack: preload P = 20 N m, bias ratio B = 2.5 on both ramps
(vehicles/fsae_reference), capacity ``C = P + (T_in / 2) (B - 1) / (B + 1)``. The tyre
numbers below are chosen, not measured: the laws are exact for any.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fsae_mbs.lapsim import QuasiStaticCar
from fsae_mbs.lapsim.axles import (
    RearTyres,
    ellipse_limits,
    lateral_use,
    rear_split,
    traction_limit_n,
)
from fsae_mbs.vehicle import Differential


@pytest.fixture(scope="module")
def car(reference_vehicle):
    return QuasiStaticCar.from_vehicle(reference_vehicle)


def with_law(car, kind, preload=20.0, bias=2.5):
    return dataclasses.replace(car, differential=Differential(kind, preload, bias, bias))


def capacity(torque, preload=20.0, bias=2.5):
    return preload + 0.5 * abs(torque) * (bias - 1.0) / (bias + 1.0)


def tyres(traction, stiffness, braking=None):
    """Rear tyres, (left, right) each: traction (and braking) limits and slip stiffnesses."""
    return RearTyres(traction, braking or traction, stiffness)


def test_the_car_reads_the_vehicle_differential(car, reference_vehicle):
    assert car.differential == Differential.from_powertrain(reference_vehicle.powertrain)
    assert car.differential == Differential("limited_slip", 20.0, 2.5, 2.5)


def test_small_drive_in_a_tight_turn_goes_to_the_slower_inner_wheel(car):
    """Skidpad-like: left turn at 11.5 m/s and 15 m/s^2 (radius 8.8 m). A locked axle
    would drive the inner wheel at 0.125 more slip ratio than the outer (t_r ay / v^2), a
    demand far beyond the pack's capacity, so it slips: the inner wheel gets T_in / 2 + C,
    the outer T_in / 2 - C, and their yaw moment turns the car out of the turn."""
    radius, track = car.drive.wheel_radius_m, car.suspension.rear.track_m
    drive = 200.0
    torque = radius * drive
    locking = capacity(torque)
    left, right, moment = rear_split(
        car, 11.5, 15.0, torque, 0.0, tyres((600.0, 1800.0), (25e3, 65e3))
    )
    assert left == pytest.approx((0.5 * torque + locking) / radius, rel=1e-12)
    assert right == pytest.approx((0.5 * torque - locking) / radius, rel=1e-12)
    assert right < 0.0 < left  # the outer wheel brakes
    assert moment == pytest.approx(-track * locking / radius, rel=1e-12)  # out of the turn


def test_a_held_pack_gives_the_locked_axle_split(car):
    """A wide, fast bend under power (3 m/s^2 at 25 m/s): the locked axle's split on the
    tyres' slip stiffnesses, ``C_l (F + C_r dk) / (C_l + C_r)`` with ``dk = t_r ay / v^2``,
    asks for less than the pack's capacity, which holds it."""
    radius, track = car.drive.wheel_radius_m, car.suspension.rear.track_m
    drive, stiff = 1500.0, (50e3, 60e3)
    slip_difference = track * 3.0 / 25.0**2
    locked = stiff[0] * (drive + stiff[1] * slip_difference) / sum(stiff)
    assert radius * abs(locked - 0.5 * drive) < capacity(radius * drive)  # held
    left, right, _ = rear_split(car, 25.0, 3.0, radius * drive, 0.0, tyres((1500.0, 2000.0), stiff))
    assert left == pytest.approx(locked, rel=1e-12)
    assert left + right == pytest.approx(drive, rel=1e-12)


def test_a_spool_holds_the_locked_axle_within_the_tyres(car):
    """A spool holds any demand: the locked axle's split, with the inner wheel held at its
    limit when the split would ask more of it (the outer one takes the rest)."""
    spool = with_law(car, "spool")
    radius = car.drive.wheel_radius_m
    left, right, _ = rear_split(
        spool, 11.5, 15.0, radius * 200.0, 0.0, tyres((600.0, 1800.0), (25e3, 65e3))
    )
    assert (left, right) == pytest.approx((600.0, -400.0), rel=1e-12)
    assert traction_limit_n(spool, 600.0, 1800.0, 11.5, 15.0) == pytest.approx(2400.0)


def test_an_open_differential_shares_equally(car):
    open_law = with_law(car, "open")
    radius = car.drive.wheel_radius_m
    left, right, moment = rear_split(
        open_law, 11.5, 15.0, radius * 200.0, 0.0, tyres((600.0, 1800.0), (25e3, 65e3))
    )
    assert (left, right, moment) == pytest.approx((100.0, 100.0, 0.0), abs=1e-12)
    assert traction_limit_n(open_law, 600.0, 1800.0, 11.5, 15.0) == pytest.approx(1200.0)


@pytest.mark.parametrize("preload", [20.0, 0.0])
def test_traction_limit_is_the_weaker_wheel_at_its_limit(car, preload):
    """The traction limit is the law's ``min(l + r, (B + 1) (w + P / r))``: there the pack
    slips towards the outer wheel and the inner one, the weaker, is exactly at its limit
    (``T_in / 2 - C = w r``); a little less drive keeps it within (here the locked axle
    would ask more of it, so it stays at its limit with the pack held), a little more
    takes it beyond. Without preload the two wheels' forces are in the bias ratio."""
    law = with_law(car, "limited_slip", preload=preload)
    radius = car.drive.wheel_radius_m
    weak, strong, stiff = 400.0, 1600.0, (15e3, 60e3)
    limit = traction_limit_n(law, weak, strong, 20.0, 4.0)
    assert limit == pytest.approx(min(weak + strong, 3.5 * (weak + preload / radius)), rel=1e-12)
    limits = tyres((weak, strong), stiff)
    left, right, _ = rear_split(law, 20.0, 4.0, radius * limit, 0.0, limits)
    assert left == pytest.approx(weak, rel=1e-9)
    if preload == 0.0:
        assert right / left == pytest.approx(2.5, rel=1e-9)
    over, _, _ = rear_split(law, 20.0, 4.0, radius * 1.01 * limit, 0.0, limits)
    under, _, _ = rear_split(law, 20.0, 4.0, radius * 0.99 * limit, 0.0, limits)
    assert under <= weak < over


def test_coasting_the_preload_moves_torque_to_the_inner_wheel(car):
    """No torque into the differential (the quasi-static car has no engine braking) and
    the rear brakes on in a left turn: the pack still holds its preload, so the inner
    wheel brakes by 2 P / r less than the outer."""
    radius = car.drive.wheel_radius_m
    left, right, moment = rear_split(
        car, 11.5, 15.0, 0.0, 1000.0, tyres((600.0, 1800.0), (25e3, 65e3))
    )
    assert left == pytest.approx(-500.0 + 20.0 / radius, rel=1e-12)
    assert right == pytest.approx(-500.0 - 20.0 / radius, rel=1e-12)
    assert moment < 0.0


def test_ellipse_limits_sit_on_the_friction_ellipse(car):
    """Each wheel's limit is on its ellipse with the lateral use its own split makes: the
    left wheel at ``x = s p`` (the right one giving the rest) has ``s^2 + u^2 = 1``, u the
    rear axle's use with the yaw moment ``t_r / 2 (F_right - x)`` of that split."""
    track = car.suspension.rear.track_m
    lateral = np.array([1500.0, 2500.0, 1200.0, 2400.0])
    peaks = tyres((900.0, 1700.0), (20e3, 60e3), braking=(950.0, 1800.0))
    ay, total = 12.0, 700.0
    limits = ellipse_limits(car, ay, total, lateral, peaks)
    for side, (left_force, limit, peak) in enumerate(
        [
            (limits.traction_n[0], limits.traction_n[0], 900.0),
            (total - limits.traction_n[1], limits.traction_n[1], 1700.0),
            (-limits.braking_n[0], limits.braking_n[0], 950.0),
            (total + limits.braking_n[1], limits.braking_n[1], 1800.0),
        ]
    ):
        moment = 0.5 * track * (total - 2.0 * left_force)
        use = lateral_use(car, lateral, ay, moment)[1]
        assert (limit / peak) ** 2 + use**2 == pytest.approx(1.0, rel=1e-12), side


def test_a_viscous_coupling_follows_the_wheels_speeds(car):
    """A viscous coupling (k = 10.47 N m s/rad, the published F1 car's) carries ``k dw`` at
    the wheels' kinematic speed difference ``dw = t_r ay / (v r)`` whatever the tyres ask,
    to the slower inner wheel; its traction limit is ``2 min(l - k dw / r, r + k dw / r)``
    with the wheels' force limits."""
    law = dataclasses.replace(car, differential=Differential("viscous", viscous_nm_s_per_rad=10.47))
    radius, track = car.drive.wheel_radius_m, car.suspension.rear.track_m
    locking = 10.47 * track * 15.0 / (11.5 * radius)
    left, right, _ = rear_split(
        law, 11.5, 15.0, radius * 200.0, 0.0, tyres((600.0, 1800.0), (25e3, 65e3))
    )
    assert (left, right) == pytest.approx((100.0 + locking / radius, 100.0 - locking / radius))
    limit = traction_limit_n(law, 600.0, 1800.0, 11.5, 15.0)
    assert limit == pytest.approx(2.0 * min(600.0 - locking / radius, 1800.0 + locking / radius))
