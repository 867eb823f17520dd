"""Kinematic metrics: hand-computed values, a closed-form mechanism, mirror symmetry,
rates against finite differences, and roll behaviour.

Reference values: the design hardpoints (front table) worked by hand below; a
parallel, equal-length double wishbone whose upright only translates (no camber, toe,
caster or KPI change; half-track change and roll-centre height in closed form); the
steering ratio of about 0.18 near centre (docs/fsae_reference.md, Assumed data); docs/procedures.md:
K_w = K_s MR^2 and K_roll = 0.5 K_w t^2 (plus the anti-roll bar).
"""

from __future__ import annotations

import dataclasses
import math
from types import MappingProxyType

import numpy as np
import pytest

from fsae_mbs.kinematics import (
    CornerKinematics,
    ackermann_percent,
    axle_metrics,
    roll_rates,
    roll_stiffness,
    steering_ratio,
    sweep_roll,
)
from fsae_mbs.kinematics.axle import WHEEL_KEYS
from fsae_mbs.vehicle import Hardpoint


def test_design_steering_axis_of_the_reference_front_by_hand(reference_vehicle):
    """Front right hardpoints (Adams frame, mm): lca_outer (763.5, 529, 161), uca_outer
    (778.5, 513, 310), wheel_center (772.5, 575, 232.45); ground z = 0.

    Upper joint 15 mm rearward and 16 mm inboard over 149 mm height; the axis meets the
    ground at y = 529 + 161*16/149, x = 763.5 - 161*15/149 (Adams x rearward).
    """
    design = CornerKinematics(reference_vehicle, "front", "right").solve(0.0)
    dz = 310.0 - 161.0
    assert float(design["caster_deg"]) == pytest.approx(math.degrees(math.atan(15.0 / dz)))
    assert float(design["kpi_deg"]) == pytest.approx(math.degrees(math.atan(16.0 / dz)))
    ground_y = 529.0 + 161.0 * 16.0 / dz
    ground_x = 763.5 - 161.0 * 15.0 / dz
    assert float(design["scrub_radius_mm"]) == pytest.approx(575.0 - ground_y, abs=1e-9)
    assert float(design["mechanical_trail_mm"]) == pytest.approx(772.5 - ground_x, abs=1e-9)
    centre_y = 529.0 - (232.45 - 161.0) * 16.0 / dz
    assert float(design["spindle_length_mm"]) == pytest.approx(575.0 - centre_y, abs=1e-9)


# -- a closed-form mechanism --------------------------------------------------------------

ARM_MM = 280.0


def _parallel_arm_vehicle(vehicle):
    """Front axle with parallel, equal-length, horizontal wishbones and tie rod.

    Right side, ISO frame, mm: ball joints straight above each other at y = -530; arm
    pivots on x-parallel axes at y = -250; the tie rod parallel and as long (280 mm).
    The upright can then only translate: camber, toe, caster and KPI stay zero.
    """
    x0 = -772.5
    moved = {
        "lca_front": (x0 + 120.0, -250.0, 160.0), "lca_rear": (x0 - 120.0, -250.0, 160.0),
        "lca_outer": (x0, -530.0, 160.0),
        "uca_front": (x0 + 120.0, -250.0, 310.0), "uca_rear": (x0 - 120.0, -250.0, 310.0),
        "uca_outer": (x0, -530.0, 310.0),
        "tierod_inner": (x0 + 70.0, -250.0, 200.0), "tierod_outer": (x0 + 70.0, -530.0, 200.0),
    }  # fmt: skip
    points = dict(vehicle.front.hardpoints)
    for name, xyz in moved.items():
        points[name] = Hardpoint(np.array(xyz) * 1e-3, paired=True)
    front = dataclasses.replace(vehicle.front, hardpoints=MappingProxyType(points))
    return dataclasses.replace(vehicle, front=front)


@pytest.mark.parametrize("side", ["left", "right"])
def test_parallel_equal_arms_give_the_closed_form(reference_vehicle, side):
    vehicle = _parallel_arm_vehicle(reference_vehicle)
    travel_mm = np.linspace(-40.0, 40.0, 17)
    result = CornerKinematics(vehicle, "front", side).sweep_bump(travel_mm * 1e-3)
    for key in ("camber_deg", "toe_deg", "caster_deg", "kpi_deg", "camber_gain_deg_per_mm",
                "bump_steer_deg_per_mm"):  # fmt: skip
        assert np.max(np.abs(result[key])) < 1e-9, key
    inward = ARM_MM - np.sqrt(ARM_MM**2 - travel_mm**2)
    assert np.allclose(result["half_track_change_mm"], -inward, atol=1e-9)
    # Force line through the contact patch parallel to the arms (instant centre at
    # infinity) meets the centre plane at -|y_patch| tan(theta), theta the arm angle.
    tan_theta = travel_mm / np.sqrt(ARM_MM**2 - travel_mm**2)
    patch_y = 575.0 - inward
    assert np.allclose(result["roll_centre_height_mm"], -patch_y * tan_theta, atol=1e-7)
    assert np.allclose(result["scrub_radius_mm"], 45.0, atol=1e-9)
    assert np.allclose(result["spindle_length_mm"], 45.0, atol=1e-9)
    assert np.allclose(result["mechanical_trail_mm"], 0.0, atol=1e-9)


# -- symmetry and signs -------------------------------------------------------------------


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_left_and_right_mirror(reference_vehicle, axle):
    travel = np.linspace(-0.03, 0.03, 7)
    rack = np.linspace(-0.02, 0.02, 7) if axle == "front" else np.zeros(7)
    left = CornerKinematics(reference_vehicle, axle, "left").solve(travel, rack)
    right = CornerKinematics(reference_vehicle, axle, "right").solve(travel, -rack)
    for key in WHEEL_KEYS:
        assert np.allclose(left[key], right[key], rtol=1e-9, atol=1e-9), key
    assert np.allclose(left["road_wheel_angle_deg"], -right["road_wheel_angle_deg"], atol=1e-9)
    mirror = np.array([1.0, -1.0, 1.0])
    assert np.allclose(left["wheel_center_m"], right["wheel_center_m"] * mirror, atol=1e-12)
    assert np.allclose(left["spin_axis"], right["spin_axis"] * [-1.0, 1.0, -1.0], atol=1e-12)


def test_left_steer_turns_both_wheels_left(reference_vehicle):
    for side in ("left", "right"):
        result = CornerKinematics(reference_vehicle, "front", side).sweep_steer(
            np.array([0.005, 0.02])
        )
        assert np.all(result["road_wheel_angle_deg"] > 0.0)
    left = CornerKinematics(reference_vehicle, "front", "left").sweep_steer(0.02)
    # A left wheel steering left points its front outboard: toe-out, negative toe.
    assert float(left["toe_deg"]) < 0.0


def test_steering_ratio_near_car_md(reference_vehicle):
    """Assumed steering: front road-wheel / steering-wheel angle about 0.18 near centre."""
    assert steering_ratio(reference_vehicle) == pytest.approx(0.18, rel=0.05)


def test_ackermann_percent_of_ideal_and_parallel_steer(reference_vehicle):
    track, base = reference_vehicle.front.track_m, reference_vehicle.wheelbase_m
    inner = np.radians(np.array([10.0, 20.0]))
    ideal_outer = np.arctan(base / (base / np.tan(inner) + track))
    assert np.allclose(ackermann_percent(inner, ideal_outer, reference_vehicle), 100.0)
    assert np.allclose(ackermann_percent(inner, inner, reference_vehicle), 0.0)
    # A right turn (negative angles, the right wheel inside) gives the same numbers.
    assert np.allclose(ackermann_percent(-ideal_outer, -inner, reference_vehicle), 100.0)


# -- rates against finite differences -------------------------------------------------------


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_rates_match_finite_differences(reference_vehicle, axle):
    corner = CornerKinematics(reference_vehicle, axle, "left")
    travel = np.array([-0.02, 0.0, 0.025])
    h = 1e-6
    at = corner.sweep_bump(travel)
    up, down = corner.sweep_bump(travel + h), corner.sweep_bump(travel - h)

    def fd(key):
        return (up[key] - down[key]) / (2.0 * h * 1e3)  # per mm

    assert np.allclose(at["spring_motion_ratio"], fd("spring_compression_mm"), rtol=1e-6)
    assert np.allclose(at["camber_gain_deg_per_mm"], fd("camber_deg"), rtol=1e-5, atol=1e-9)
    assert np.allclose(at["bump_steer_deg_per_mm"], fd("toe_deg"), rtol=1e-5, atol=1e-9)
    k = reference_vehicle.setup.axle(axle).spring_rate_n_per_m
    assert np.allclose(at["wheel_rate_n_per_m"], k * at["spring_motion_ratio"] ** 2)


# -- roll -----------------------------------------------------------------------------------


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_roll_camber_is_bump_camber_minus_roll(reference_vehicle, axle):
    """One degree of freedom per corner: in roll each wheel takes the chassis-frame pose
    of its own wheel travel, tilted by the roll angle (left: -phi, right: +phi)."""
    phi = np.radians(np.linspace(-3.0, 3.0, 7))
    roll = sweep_roll(reference_vehicle, axle, phi)
    for side, sign in (("left", -1.0), ("right", 1.0)):
        bump = CornerKinematics(reference_vehicle, axle, side).sweep_bump(
            roll[side]["travel_mm"] * 1e-3
        )
        expected = bump["camber_deg"] + sign * np.degrees(phi)
        assert np.allclose(roll[side]["camber_deg"], expected, atol=0.01)


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_roll_travel_and_spring_roll_stiffness(reference_vehicle, axle):
    """Wheel travel ~ +-t/2 sin(phi); spring roll stiffness ~ 0.5 K_w t^2 (docs/procedures.md)."""
    track = reference_vehicle.axle(axle).track_m
    phi = np.radians(1.0)
    roll = sweep_roll(reference_vehicle, axle, np.array([phi]))
    assert float(roll["right"]["travel_mm"][0]) == pytest.approx(0.5e3 * track * phi, rel=0.02)
    assert float(roll["left"]["travel_mm"][0]) == pytest.approx(-0.5e3 * track * phi, rel=0.02)
    wheel_rate = float(CornerKinematics(reference_vehicle, axle, "left").solve(0.0)[
        "wheel_rate_n_per_m"])  # fmt: skip
    springs = roll_stiffness(reference_vehicle, axle)["springs"]
    assert springs == pytest.approx(0.5 * wheel_rate * track**2, rel=0.03)


def _pickup_radius_m(vehicle, axle: str) -> float:
    """Distance of the tabulated droplink pick-up from the rocker axis, m."""
    table = vehicle.axle(axle).points("right")
    axis = table["BC_center"] - table["BC_axis"]
    axis = axis / np.linalg.norm(axis)
    r = table["arb_droplink"] - table["BC_axis"]
    return float(np.linalg.norm(r - (r @ axis) * axis))


def _rocker_per_roll(vehicle, axle: str) -> float:
    """Rocker rotation per rad of chassis roll at design (kinematic sweeps), rad/rad."""
    corner = CornerKinematics(vehicle, axle, "right")
    h = 1e-5
    sweep = corner.sweep_bump(np.array([-h, h]))
    rocker_per_travel = np.radians(np.diff(sweep["rocker_angle_deg"])[0]) / (2.0 * h)
    roll = sweep_roll(vehicle, axle, np.array([-1e-4, 1e-4]))
    travel_per_roll = np.diff(roll["right"]["travel_mm"])[0] * 1e-3 / 2e-4
    return float(rocker_per_travel * travel_per_roll)


@pytest.mark.parametrize("axle", ["front", "rear"])
@pytest.mark.parametrize("lever_m", [0.035, 0.050, 0.065])
def test_bar_twists_by_pickup_radius_over_lever_length(reference_vehicle, axle, lever_m):
    """Source model: the lever of length h turns (pick-up radius / h) times the rocker angle, so
    d twist/d phi = (r / h) x d rocker/d phi."""
    setup = reference_vehicle.setup.with_values({f"{axle}.arb_rocker_lever_m": lever_m})
    vehicle = reference_vehicle.with_setup(setup)
    rates = roll_rates(vehicle, axle)
    expected = _pickup_radius_m(vehicle, axle) / lever_m * _rocker_per_roll(vehicle, axle)
    assert abs(rates["arb_twist"]) == pytest.approx(abs(expected), rel=0.01)


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_longer_arb_lever_softens_the_bar_as_its_inverse_square(reference_vehicle, axle):
    """Source model: a larger anti-roll rocker height is a softer system, rate ~ h^-2."""
    stiffness = {}
    for lever in (0.035, 0.050, 0.065):
        setup = reference_vehicle.setup.with_values({f"{axle}.arb_rocker_lever_m": lever})
        stiffness[lever] = roll_stiffness(reference_vehicle.with_setup(setup), axle)["arb"]
    assert stiffness[0.035] > stiffness[0.050] > stiffness[0.065]
    for lever in (0.035, 0.065):
        assert stiffness[lever] / stiffness[0.050] == pytest.approx((0.050 / lever) ** 2, rel=0.01)


def test_front_and_rear_bars_differ_as_their_pickup_radii_and_lengths(reference_vehicle):
    """Same lever length both ends: the wheel-level bar stiffness ratio is
    (K_f r_f^2 rho_f^2) / (K_r r_r^2 rho_r^2), K = G pi d^4 / 32 L (200 / 130 mm bars),
    r the tabulated pick-up radii (55.0 / 20.0 mm), rho the rocker rotation per roll."""
    assert _pickup_radius_m(reference_vehicle, "front") == pytest.approx(0.0550, abs=1e-4)
    assert _pickup_radius_m(reference_vehicle, "rear") == pytest.approx(0.0200, abs=1e-4)
    bar = {}
    for axle in ("front", "rear"):
        k = reference_vehicle.axle(axle).arb.torsional_rate_nm_per_rad
        r = _pickup_radius_m(reference_vehicle, axle)
        bar[axle] = k * (r * _rocker_per_roll(reference_vehicle, axle)) ** 2
    front = roll_stiffness(reference_vehicle, "front")["arb"]
    rear = roll_stiffness(reference_vehicle, "rear")["arb"]
    assert front / rear == pytest.approx(bar["front"] / bar["rear"], rel=0.02)
    assert front > 3.0 * rear  # the rear pick-up radius is far smaller


def test_corner_roll_centre_matches_axle_roll_centre_at_design(reference_vehicle):
    for axle in ("front", "rear"):
        corner = CornerKinematics(reference_vehicle, axle, "left").solve(0.0)
        roll = sweep_roll(reference_vehicle, axle, np.array([0.0]))
        assert float(roll["roll_centre_height_mm"][0]) == pytest.approx(
            float(corner["roll_centre_height_mm"]), abs=1e-6
        )
        assert abs(float(roll["roll_centre_lateral_mm"][0])) < 1e-6


def test_axle_metrics_keys_and_design_values(reference_vehicle):
    metrics = axle_metrics(reference_vehicle, "front")
    for key in ("camber_deg", "toe_deg", "caster_deg", "kpi_deg", "scrub_radius_mm",
                "mechanical_trail_mm", "spindle_length_mm", "roll_centre_height_mm",
                "spring_motion_ratio", "wheel_rate_n_per_m", "roll_stiffness_nm_per_deg",
                "arb_motion_ratio", "camber_gain_deg_per_mm", "bump_steer_deg_per_mm",
                "roll_camber_deg_per_deg", "half_track_change_mm",
                "arb_roll_stiffness_nm_per_deg", "spring_roll_stiffness_nm_per_deg",
                "steering_ratio", "ackermann_percent"):  # fmt: skip
        assert key in metrics and math.isfinite(metrics[key]), key
    assert metrics["roll_stiffness_nm_per_deg"] == pytest.approx(
        metrics["spring_roll_stiffness_nm_per_deg"] + metrics["arb_roll_stiffness_nm_per_deg"]
    )
    # Baseline set-up: zero static camber and toe (docs/fsae_reference.md).
    assert abs(metrics["camber_deg"]) < 0.01 and abs(metrics["toe_deg"]) < 0.01
    assert "steering_ratio" not in axle_metrics(reference_vehicle, "rear")
