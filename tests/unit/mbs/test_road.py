"""Road surfaces: heights, unit normals that match the height gradient, platform motion."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fsae_mbs.errors import InputError
from fsae_mbs.mbs.road import FlatRoad, Kerb, TiltingPlatform


def _numerical_normal(road, x, y, t, h=1e-6):
    """Upward unit normal from central differences of the height."""
    gx = (road.surface(x + h, y, t)[0] - road.surface(x - h, y, t)[0]) / (2 * h)
    gy = (road.surface(x, y + h, t)[0] - road.surface(x, y - h, t)[0]) / (2 * h)
    norm = math.sqrt(1 + gx * gx + gy * gy)
    return (-gx / norm, -gy / norm, 1 / norm)


def test_flat_road_is_level_and_still():
    road = FlatRoad(height_m=0.1)
    assert road.surface(3.0, -2.0, 5.0) == (0.1, 0.0, 0.0, 1.0)
    assert road.velocity(3.0, -2.0, 0.1, 5.0) == (0.0, 0.0, 0.0)


def test_tilting_platform_angle_height_and_normal():
    road = TiltingPlatform()  # FSAE tilt test: 1 deg/s up to 60 deg
    assert road.angle(30.0) == pytest.approx(math.radians(30.0))
    assert road.angle(100.0) == pytest.approx(math.radians(60.0))
    z, nx, ny, nz = road.surface(1.0, 0.5, 30.0)
    # the left side (+y) rises: z = y tan(phi); the normal is the rotated z axis
    assert z == pytest.approx(0.5 * math.tan(math.radians(30.0)))
    assert (nx, ny, nz) == pytest.approx((0.0, -0.5, math.cos(math.radians(30.0))))
    assert (nx, ny, nz) == pytest.approx(_numerical_normal(road, 1.0, 0.5, 30.0), abs=1e-6)


def test_tilting_platform_surface_velocity_is_rotation_about_hinge():
    road = TiltingPlatform(axis_y_m=0.2)
    rate = math.radians(1.0)
    # a point on the platform at (y, z) relative to the hinge moves with omega x r
    y, z = 0.8, road.surface(0.0, 0.8, 10.0)[0]
    vx, vy, vz = road.velocity(0.0, y, z, 10.0)
    assert (vx, vy, vz) == pytest.approx((0.0, -rate * z, rate * (y - 0.2)))
    assert road.velocity(0.0, y, z, 70.0) == (0.0, 0.0, 0.0)  # stopped at 60 deg


def test_a_ramped_platform_reaches_the_same_angle_smoothly_a_ramp_later():
    # trapezoidal rate: 0 -> 1 deg/s over 1 s, held, 1 deg/s -> 0 over 1 s at 60 deg
    road = TiltingPlatform(start_time_s=0.5, ramp_s=1.0)
    rate = math.radians(1.0)
    assert road.angle(0.5) == 0.0 and road.angle_rate(0.5) == 0.0
    assert road.angle(1.0) == pytest.approx(0.5 * rate * 0.5**2)  # constant acceleration
    assert road.angle_rate(1.0) == pytest.approx(0.5 * rate)
    assert road.angle(30.5) == pytest.approx(rate * (30.0 - 0.5))  # the ramp's half-second
    assert road.angle_rate(30.5) == rate
    assert road.angle(61.5) == pytest.approx(math.radians(60.0)) and road.angle_rate(61.5) == 0.0
    # the rate is continuous (no jolt) and is the derivative of the angle everywhere
    times = np.linspace(0.0, 63.0, 12601)
    angles = np.array([road.angle(t) for t in times])
    rates = np.array([road.angle_rate(t) for t in times])
    assert np.max(np.abs(np.diff(rates))) <= rate * 0.005 / 1.0 + 1e-15
    assert np.gradient(angles, times) == pytest.approx(rates, abs=rate * 0.003)


def test_a_ramp_longer_than_the_turn_is_refused():
    with pytest.raises(InputError, match="ramp_s"):
        TiltingPlatform(rate_rad_per_s=math.radians(10.0), max_angle_rad=math.radians(5.0),
                        ramp_s=1.0)  # fmt: skip


def test_tilting_platform_refuses_vertical():
    with pytest.raises(InputError, match="90 deg"):
        TiltingPlatform(max_angle_rad=math.radians(95.0))


@pytest.mark.parametrize("x, y", [(5.1, 1.0), (5.25, 0.27), (5.4, 0.32), (5.3, 0.6)])
def test_kerb_normal_matches_gradient(x, y):
    road = Kerb()
    z, nx, ny, nz = road.surface(x, y, 0.0)
    assert nx * nx + ny * ny + nz * nz == pytest.approx(1.0)
    assert (nx, ny, nz) == pytest.approx(_numerical_normal(road, x, y, 0.0), abs=1e-5)


def test_kerb_height_profile():
    road = Kerb(x_start_m=5.0, length_m=0.5, height_m=0.05, y_min_m=0.3)
    assert road.surface(5.25, 1.0, 0.0)[0] == pytest.approx(0.05)  # crest, full width
    assert road.surface(5.25, -1.0, 0.0)[0] == 0.0  # the right wheels miss it
    assert road.surface(4.9, 1.0, 0.0)[0] == 0.0
    assert road.surface(5.25, 0.275, 0.0)[0] == pytest.approx(0.025)  # half-way up the flank
