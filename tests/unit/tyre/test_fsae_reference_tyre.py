"""The shipped reference FSAE tyre meets the targets it was fitted to.

The targets are the project's specification of its own Formula SAE tyre, an R25B-class
18 in. slick on a 10 in. rim on a tyre-test surface (a plausible synthetic fit, not
measured data): they are listed, with the fit that meets them, in
vehicles/fsae_reference/tyre/fit_targets.toml and README.md. The quoted words in the
docstrings are those targets. Tolerances are stated per test; where the target is a
range the range is the test. Loaded radius: the reference car's wheel centres stand at
232.45 mm (wheel_center rows of vehicles/fsae_reference/*_suspension.csv) at the static
corner load, total_mass_kg = 275 of vehicle.toml times standard gravity over four.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fsae_mbs.tyre import camber_from_inclination, inclination_from_camber, metrics
from fsae_mbs.units import G

DEG = math.pi / 180.0
STATIC_LOAD_N = 275.0 * G / 4.0
ALPHA = np.radians(np.linspace(0.0, 20.0, 2001))
GAMMA_DEG = np.linspace(-4.0, 4.0, 33)


def test_file_structure(fsae):
    assert fsae.fittyp == 6 and fsae.has_pressure_model
    assert fsae.nominal_pressure == 70e3 and fsae.inflation_pressure == 70e3


@pytest.mark.parametrize(("fz", "target"), [(700.0, 2.5), (1500.0, 2.2)])
def test_peak_lateral_friction_and_load_sensitivity(fsae, fz, target):
    """'about 2.5 at 700 N falling to about 2.2 at 1500 N': +-0.05."""
    assert metrics.lateral_peak(fsae, fz).mu == pytest.approx(target, abs=0.05)


@pytest.mark.parametrize(("fz", "target"), [(700.0, 2.5), (1500.0, 2.2)])
def test_peak_longitudinal_friction_similar(fsae, fz, target):
    """'peak longitudinal friction similar' (+-0.1 of the lateral targets), drive and brake."""
    assert metrics.longitudinal_peak(fsae, fz).mu == pytest.approx(target, abs=0.1)
    assert metrics.longitudinal_peak(fsae, fz, braking=True).mu == pytest.approx(target, abs=0.1)


@pytest.mark.parametrize("fz", [700.0, 1000.0, 1500.0])
def test_slip_ratio_at_peak(fsae, fz):
    """'at a slip ratio near 0.10-0.12'."""
    assert 0.10 <= metrics.longitudinal_peak(fsae, fz).slip <= 0.12
    assert -0.12 <= metrics.longitudinal_peak(fsae, fz, braking=True).slip <= -0.10


def test_cornering_stiffness_at_1000_n(fsae):
    """'about 40-50 kN/rad at 1,000 N'."""
    assert 40e3 <= metrics.cornering_stiffness(fsae, 1000.0) <= 50e3


@pytest.mark.parametrize("fz", [700.0, 1000.0, 1500.0])
def test_peak_lateral_force_slip_angle(fsae, fz):
    """'peak lateral force near 7-9 deg slip'."""
    assert 7 * DEG <= metrics.lateral_peak(fsae, fz).slip <= 9 * DEG


def _peak_mu_y(tyre, fz, gamma_deg, side=1.0):
    """Peak |Fy| / Fz over slip angles of one sign (side 1: alpha > 0, Fy < 0), per gamma."""
    fy = tyre.evaluate(fz, 0.0, side * ALPHA[None, :], np.radians(gamma_deg)[:, None]).fy
    return np.abs(fy).max(axis=1) / fz


def test_peak_grip_at_a_small_inclination_toward_the_turn_centre(fsae):
    """'peak lateral grip at a small inclination towards the turn centre (about -1 to -2 deg
    for the outside wheel)': the fitted -1.5 deg, +-0.3 deg, and within -1 to -2 deg.

    On the alpha > 0 side Fy < 0 pushes the car to the right: a right-hand turn, whose
    outside wheel is the left one. ISO gamma > 0 leans that wheel's top to the right,
    toward the turn centre: negative camber (top inboard) of the outside wheel.
    """
    best = metrics.best_inclination(fsae, 1000.0)
    outside_camber = -1.5 * DEG
    assert best == pytest.approx(inclination_from_camber(outside_camber, "left"), abs=0.3 * DEG)
    for fz in (700.0, 1500.0):
        assert 1.0 * DEG <= metrics.best_inclination(fsae, fz) <= 2.0 * DEG


@pytest.mark.parametrize(("side", "wheel"), [(1.0, "left"), (-1.0, "right")])
def test_peak_grip_falls_a_few_per_cent_three_degrees_away(fsae, side, wheel):
    """'noticeably less away from it: a few per cent of peak mu_y over 3 deg' (2-5 %).

    Peak |Fy| at 1000 N over alpha, gamma in -4..+4 deg: highest at -1.5 deg camber of the
    outside wheel (left in a right turn, alpha > 0; right in a left turn, alpha < 0) and
    lower by 2-5 % 3 deg of camber away, on either side of the best.
    """
    mu = _peak_mu_y(fsae, 1000.0, GAMMA_DEG, side)
    best_gamma = GAMMA_DEG[np.argmax(mu)]
    best_camber = math.degrees(camber_from_inclination(best_gamma * DEG, wheel))
    assert best_camber == pytest.approx(-1.5, abs=0.25)
    peak = mu.max()
    for away in (-3.0, 3.0):
        gamma = inclination_from_camber((best_camber + away) * DEG, wheel) / DEG
        loss = 1.0 - _peak_mu_y(fsae, 1000.0, np.array([gamma]), side)[0] / peak
        assert 0.02 <= loss <= 0.05, (away, loss)


def test_little_camber_thrust(fsae):
    """'little camber thrust': under 1 % of the load at 1 deg, toward the lean (ISO Fy < 0)."""
    thrust = metrics.camber_thrust(fsae, 1000.0, DEG)
    assert -0.01 * 1000.0 < thrust < 0.0


def test_relaxation_lengths(fsae):
    """'relaxation lengths of 0.1-0.25 m' over the working loads 700-1500 N."""
    sigma_kappa, sigma_alpha = fsae.relaxation_lengths(np.array([700.0, 1000.0, 1500.0]))
    assert np.all((0.1 <= sigma_kappa) & (sigma_kappa <= 0.25))
    assert np.all((0.1 <= sigma_alpha) & (sigma_alpha <= 0.25))


def test_vertical_stiffness_and_pressure(fsae):
    """'about 100 kN/m at 70 kPa rising with pressure': +-5 kN/m."""
    assert fsae.vertical_stiffness(70e3) == pytest.approx(100e3, abs=5e3)
    assert fsae.vertical_stiffness(100e3) > fsae.vertical_stiffness(70e3)


def test_rolling_resistance(fsae):
    """'rolling-resistance coefficient about 0.015': +-0.002, and My = -coef R0 Fz."""
    assert fsae.rolling_resistance.coefficient == pytest.approx(0.015, abs=0.002)
    my = fsae.evaluate(STATIC_LOAD_N, vx=10.0).my
    assert -my / (fsae.unloaded_radius * STATIC_LOAD_N) == pytest.approx(0.015, abs=0.002)


def test_loaded_radius_at_the_static_corner_load(fsae):
    """Wheel centres at 232.45 mm at design: +-0.05 mm at 674.2 N and 70 kPa."""
    assert fsae.loaded_radius(STATIC_LOAD_N) == pytest.approx(0.23245, abs=5e-5)


def test_higher_pressure_shrinks_the_contact_patch(fsae):
    """'70 -> 100 kPa: lower peak grip, higher cornering and vertical stiffness'."""
    lo, hi = 70e3, 100e3
    for fz in (700.0, 1500.0):
        assert (
            metrics.lateral_peak(fsae, fz, pressure=hi).mu
            < metrics.lateral_peak(fsae, fz, pressure=lo).mu
        )
        assert metrics.cornering_stiffness(fsae, fz, pressure=hi) > metrics.cornering_stiffness(
            fsae, fz, pressure=lo
        )
    assert fsae.vertical_stiffness(hi) > fsae.vertical_stiffness(lo)


def test_road_at_three_quarters_of_the_test_surface(fsae):
    """The events' road has 0.75 of the test surface's friction (through LMUX/LMUY)."""
    road = fsae.with_road_friction(0.75)
    assert metrics.lateral_peak(road, 700.0).mu == pytest.approx(0.75 * 2.5, abs=0.05)
