"""Tyre force element: vertical law, rolling radius, contact geometry along the road normal.

References: the tyre package's vectorised functions (the scalar copies here must agree),
and the single-point contact geometry of the module doc (exudyn_notes "Lessons": the
deflection is measured along the road normal and the forces act at the contact point).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from support import REFERENCE_CAR

from fsae_mbs.mbs.road import FlatRoad, TiltingPlatform
from fsae_mbs.mbs.tyre_force import RECORD_FIELDS, WheelContact, WheelTyre
from fsae_mbs.tyre import Pac2002Tyre
from fsae_mbs.units import G

TIR = REFERENCE_CAR / "tyre" / "fsae_r25b_18x6-10.tir"
FIELD = {name: i for i, name in enumerate(RECORD_FIELDS)}
IDENTITY = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)


@pytest.fixture(scope="module")
def tyre():
    return Pac2002Tyre.from_tir(TIR)


@pytest.mark.parametrize("pressure", [60e3, 70e3, 100e3])
def test_scalar_vertical_law_and_radius_match_the_tyre(tyre, pressure):
    wheel = WheelTyre(tyre, pressure)
    for rho, rate in ((0.002, 0.0), (0.008, 0.1), (0.015, -0.05), (-0.001, 0.0)):
        expected = float(tyre.vertical_force(rho, rate, pressure=pressure))
        assert wheel.vertical_force(rho, rate) == pytest.approx(expected, rel=1e-12, abs=1e-9)
    for fz in (200.0, 674.4, 1500.0):
        assert wheel.deflection(fz) == pytest.approx(float(tyre.deflection(fz, pressure)))
        expected = float(tyre.effective_rolling_radius(fz, omega=60.0, pressure=pressure))
        assert wheel.rolling_radius(fz, 60.0) == pytest.approx(expected, rel=1e-12)


def test_static_corner_load_gives_design_loaded_radius(tyre):
    """docs/fsae_reference.md, Hardpoints: 232.45 mm loaded radius at the static corner load."""
    wheel = WheelTyre(tyre, 70e3)
    rho = wheel.deflection(275.0 * G / 4.0)
    assert tyre.unloaded_radius - rho == pytest.approx(0.23245, abs=2e-5)


def _evaluate(contact, centre, rotation=IDENTITY, velocity=(0.0, 0.0, 0.0), spin=0.0, t=0.0):
    return contact.evaluate(t, 0.002, list(centre), list(velocity), rotation, (0.0, 0.0, 0.0),
                            (0.0, 1.0, 0.0), spin)  # fmt: skip


def test_upright_wheel_on_flat_road(tyre):
    contact = WheelContact(WheelTyre(tyre, 70e3), FlatRoad())
    force, moment, axial, e, n, record = _evaluate(contact, (0.0, 0.5, 0.232))
    rho = tyre.unloaded_radius - 0.232
    assert record[FIELD["deflection"]] == pytest.approx(rho)
    assert record[FIELD["fz"]] == pytest.approx(float(tyre.vertical_force(rho)))
    assert record[FIELD["contact_z"]] == pytest.approx(0.0, abs=1e-15)
    assert force[2] == pytest.approx(record[FIELD["fz"]])
    assert record[FIELD["gamma"]] == pytest.approx(0.0)


def test_cambered_wheel_radius_along_its_plane(tyre):
    """A wheel leaning 5 deg: loaded radius = height / cos(gamma) in the wheel plane."""
    gamma = math.radians(5.0)
    c, s = math.cos(gamma), math.sin(gamma)
    rotation = (1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)  # about +x: top leans to -y
    contact = WheelContact(WheelTyre(tyre, 70e3), FlatRoad())
    *_, record = _evaluate(contact, (0.0, 0.5, 0.230), rotation)
    assert record[FIELD["loaded_radius"]] == pytest.approx(0.230 / c)
    assert record[FIELD["gamma"]] == pytest.approx(gamma)  # ISO: top to the right is +
    assert record[FIELD["contact_z"]] == pytest.approx(0.0, abs=1e-15)
    assert record[FIELD["contact_y"]] == pytest.approx(0.5 + 0.230 * math.tan(gamma))


def test_deflection_is_along_the_normal_of_a_tilted_road(tyre):
    """On a 45 deg platform, a wheel square to it and a radius h from it along the normal
    has deflection R0 - h, whatever its height above the platform measured vertically."""
    road = TiltingPlatform(rate_rad_per_s=math.radians(1.0), max_angle_rad=math.radians(45.0))
    t = 45.0
    phi = road.angle(t)
    _, nx, ny, nz = road.surface(0.0, 0.0, t)
    h = 0.232
    centre = (0.0, 0.3 * math.cos(phi) + h * ny, 0.3 * math.sin(phi) + h * nz)
    # upright turned with the platform: spin axis along the platform's y direction
    c, s = math.cos(phi), math.sin(phi)
    rotation = (1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
    contact = WheelContact(WheelTyre(tyre, 70e3), road)
    for _ in range(2):  # the second call uses the contact point found by the first
        force, moment, axial, e, n, record = _evaluate(contact, centre, rotation, t=t)
        contact.commit()
    assert record[FIELD["deflection"]] == pytest.approx(tyre.unloaded_radius - h, rel=1e-9)
    assert record[FIELD["gamma"]] == pytest.approx(0.0, abs=1e-12)
    fz = record[FIELD["fz"]]
    np.testing.assert_allclose(force, [0.0, fz * ny, fz * nz], atol=1e-9)  # along the normal
    point = np.array([record[FIELD[k]] for k in ("contact_x", "contact_y", "contact_z")])
    assert point[2] == pytest.approx(point[1] * math.tan(phi), abs=1e-12)  # on the platform


def test_lateral_force_acts_at_the_contact_point(tyre):
    """Sliding sideways: the moment about the wheel centre is R_l x F (the load transfer
    lever of a tyre force is the full loaded radius)."""
    contact = WheelContact(WheelTyre(tyre, 70e3), FlatRoad())
    speed = 15.0
    for _ in range(200):  # relax the slip state to its steady value
        force, moment, axial, e, n, record = _evaluate(
            contact, (0.0, 0.5, 0.232), velocity=(speed, 0.5, 0.0), spin=speed / 0.2312
        )
        contact.commit()
    fy = record[FIELD["fy"]]
    assert fy < -100.0  # slides left, pushed right
    loaded = record[FIELD["loaded_radius"]]
    mx_tyre = record[FIELD["mx"]]
    # about the wheel centre: r = (0, 0, -R_l), so Mx = R_l Fy (+ the tyre's own Mx)
    assert moment[0] == pytest.approx(loaded * force[1] + mx_tyre, rel=1e-9)
    assert axial == pytest.approx(-loaded * force[0] + record[FIELD["my"]], rel=1e-9, abs=1e-9)


def _rolling(contact, spin, steps=1, dt=0.005):
    """Steps at 15 m/s with the wheel at ``spin``; the record of the last one."""
    for _ in range(steps):
        *_, record = contact.evaluate(0.0, dt, [0.0, 0.5, 0.232], [15.0, 0.0, 0.0], IDENTITY,
                                      (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), spin)  # fmt: skip
        contact.commit()
    return record


def test_spin_damping_is_the_step_force_slope_in_the_spin(tyre):
    """``spin_damping`` is what the spin's damper carries implicitly: R_l dFx/dOmega of
    the step's force from a given start deflection (here against a finite difference of
    two first steps; R_e's own small change with Omega is the difference)."""
    free = 15.0 / 0.2312
    delta = 1e-4
    records = [
        _rolling(WheelContact(WheelTyre(tyre, 70e3), FlatRoad()), free * 1.04 + d, dt=0.05)
        for d in (0.0, delta)
    ]
    low, high = records
    assert 0.02 < low[FIELD["kappa"]] < 0.06  # driving, in the linear range
    slope = low[FIELD["loaded_radius"]] * (high[FIELD["fx"]] - low[FIELD["fx"]]) / delta
    assert low[FIELD["spin_damping"]] > 0.0
    assert low[FIELD["spin_damping"]] == pytest.approx(slope, rel=0.01)


def test_a_step_carries_its_deflection_with_the_slip_at_its_end(tyre):
    """The step's force took the end-of-step slip velocity implicitly; the deflection the
    next step starts from does too, so a wheel that reached a spin in the last step
    behaves as if it had had that spin all through it."""
    free = 15.0 / 0.2312
    jumped, steady = (WheelContact(WheelTyre(tyre, 70e3), FlatRoad()) for _ in range(2))
    _rolling(jumped, free)
    _rolling(steady, free * 1.03)
    assert _rolling(jumped, free * 1.03)[FIELD["kappa"]] == pytest.approx(
        _rolling(steady, free * 1.03)[FIELD["kappa"]], rel=1e-9
    )
