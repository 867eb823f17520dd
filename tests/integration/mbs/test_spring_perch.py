"""The set-up's spring perch offset: the static ride height it gives, by wheel-rate
arithmetic, and today's behaviour (the design position at any mass) as its default."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fsae_mbs.kinematics import CornerKinematics
from fsae_mbs.mbs import solve_static

#: Pure heave asked of both axles, m.
HEAVE_M = 0.002


def _static_wheel_rate(vehicle, axle: str, spring_force_n: float) -> tuple[float, float]:
    """(motion ratio, static wheel rate N/m) at design: the vertical wheel force is
    F_spring x MR(z), so its rate is k MR^2 + F_spring dMR/dz (the rising installation
    ratio adds the second term: about a quarter of k MR^2 on the reference car)."""
    corner = CornerKinematics(vehicle, axle, "left")
    ratio = corner.sweep_bump(np.array([-1e-3, 0.0, 1e-3]))["spring_motion_ratio"]
    slope = (ratio[2] - ratio[0]) / 2e-3
    k = vehicle.setup.axle(axle).spring_rate_n_per_m
    return float(ratio[1]), k * ratio[1] ** 2 + spring_force_n * slope


def test_a_perch_offset_raises_the_axle_by_the_wheel_rate_arithmetic(reference_vehicle):
    """Guards the set-up key for ride height: without it the preloads always held the
    design position. Perch offsets that add k x offset of preload, chosen so that each
    axle's wheels droop 2 mm (offset = 2 mm x static wheel rate / (k MR)), lift both ride
    heights by 2 mm: a pure heave, the corner loads unchanged."""
    base = solve_static(reference_vehicle)
    offsets_mm = {}
    for axle, preload in (("front", base.preloads_n[0]), ("rear", base.preloads_n[2])):
        ratio, wheel_rate = _static_wheel_rate(reference_vehicle, axle, preload)
        k = reference_vehicle.setup.axle(axle).spring_rate_n_per_m
        offsets_mm[f"{axle}.spring_perch_offset_mm"] = 1e3 * HEAVE_M * wheel_rate / (k * ratio)
    setup = reference_vehicle.setup.with_values(offsets_mm)
    raised = solve_static(reference_vehicle.with_setup(setup))
    for axle in ("front", "rear"):
        rise_mm = raised.axles[axle]["ride_height_mm"] - base.axles[axle]["ride_height_mm"]
        assert rise_mm == pytest.approx(1e3 * HEAVE_M, rel=0.03), axle
    for code, wheel in raised.wheels.items():
        assert wheel["wheel_travel_mm"] == pytest.approx(-1e3 * HEAVE_M, rel=0.03), code
        assert wheel["fz_n"] == pytest.approx(base.wheels[code]["fz_n"], rel=1e-3)


def test_without_an_offset_a_heavier_car_still_sits_at_the_design_position(
    reference_vehicle,
):
    """The stated default (set-up files, docs): offset 0 is the perch that holds the design
    position at the car's own mass, so +15 kg changes the preloads, not the suspension's
    position; the tyres alone sit lower under the extra load."""
    assert reference_vehicle.setup.front.spring_perch_offset_m == 0.0
    mass = reference_vehicle.mass
    heavier = dataclasses.replace(
        reference_vehicle, mass=dataclasses.replace(mass, total_mass_kg=mass.total_mass_kg + 15)
    )
    base, heavy = solve_static(reference_vehicle), solve_static(heavier)
    assert all(abs(wheel["wheel_travel_mm"]) < 1e-3 for wheel in heavy.wheels.values())
    assert all(h > b for h, b in zip(heavy.preloads_n, base.preloads_n, strict=True))
