"""Transient slip: exact relaxation, standstill on a slope, locked wheel, steady state."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fsae_mbs.tyre.transient import advance_slip_state, low_speed_time_constant, steady_slips
from fsae_mbs.units import G

SIGMA_K, SIGMA_A = 0.12, 0.16  # m, inside the 0.1-0.25 m of the reference tyre


def test_steady_state_equals_the_steady_slips():
    """Constant slip velocities: the deflections settle on kappa = -V_sx/|V| and
    tan(alpha) = V_sy/|V|, in many small steps or in one long one (exact integration)."""
    vx, v_sx, v_sy = 12.0, -0.6, 0.9
    kappa, alpha = steady_slips(vx, v_sx, v_sy)
    u = v = 0.0
    for _ in range(2000):
        u, v, k, a = advance_slip_state(u, v, vx, v_sx, v_sy, 1e-3, SIGMA_K, SIGMA_A)
    assert k == pytest.approx(kappa, rel=1e-9) and a == pytest.approx(alpha, rel=1e-9)
    one = advance_slip_state(0.0, 0.0, vx, v_sx, v_sy, 100.0, SIGMA_K, SIGMA_A)
    assert one.kappa == pytest.approx(kappa, rel=1e-12) and one.alpha == pytest.approx(
        alpha, rel=1e-12
    )


def test_first_order_lag_with_the_relaxation_length():
    """After travelling one relaxation length the slip reaches 1 - 1/e of its final value."""
    vx, v_sy = 10.0, 1.0
    dt = SIGMA_A / vx
    state = advance_slip_state(0.0, 0.0, vx, 0.0, v_sy, dt, SIGMA_K, SIGMA_A)
    assert math.tan(state.alpha) == pytest.approx((1 - math.exp(-1)) * v_sy / vx, rel=1e-12)


def test_any_step_is_stable():
    """The exact exponential never overshoots, whatever dt (explicit Euler would)."""
    for dt in (1e-4, 1e-2, 1.0, 1e3):
        state = advance_slip_state(0.0, 0.0, 30.0, -3.0, 0.0, dt, 0.01, 0.01)
        assert 0.0 <= state.kappa <= 0.1 + 1e-12


def test_wheel_at_rest_with_a_lateral_push_stands_still(fsae):
    """A 70 kg corner at rest (vx = 0) pushed sideways by 30 % of its weight (a 17 deg
    slope) settles at a finite deflection with no drift and no oscillation left."""
    mass, fz = 70.0, 674.4
    push = 0.3 * mass * G
    point = fsae.operating_point()
    sigma_k, sigma_a = point.relaxation_lengths(fz)
    dt, y, vy, u, v = 1e-3, 0.0, 0.0, 0.0, 0.0
    history = []
    for _ in range(3000):
        u, v, kappa, alpha = advance_slip_state(u, v, 0.0, 0.0, vy, dt, sigma_k, sigma_a)
        fy = point.forces(fz, kappa, alpha, 0.0, 0.0)[1]
        vy += (push + fy) / mass * dt
        y += vy * dt
        history.append(y)
    tail = np.array(history[-500:])
    assert abs(vy) < 1e-5
    assert np.ptp(tail) < 1e-6  # standing still
    assert 0.0 < y < 0.05  # a finite carcass deflection, not a slide
    assert -fy == pytest.approx(push, rel=1e-3)


def test_standing_wheel_without_low_speed_damping_keeps_oscillating(fsae):
    """Control for the test above: the damping is what stops the oscillation."""
    mass, fz, push = 70.0, 674.4, 200.0
    point = fsae.operating_point()
    sigma_k, sigma_a = point.relaxation_lengths(fz)
    dt, vy, v, speeds = 1e-4, 0.0, 0.0, []
    for _ in range(20000):
        _, v, kappa, alpha = advance_slip_state(
            0.0, v, 0.0, 0.0, vy, dt, sigma_k, sigma_a, low_speed_damping_s=0.0
        )
        vy += (push + point.forces(fz, kappa, alpha, 0.0, 0.0)[1]) / mass * dt
        speeds.append(abs(vy))
    assert max(speeds[-2000:]) > 0.5 * max(speeds[:2000])


def test_locked_wheel_at_speed_goes_to_full_sliding_without_nan(fsae):
    """omega = 0 at 15 m/s: V_sx = V_x, kappa' -> -1 and the force is finite throughout,
    through the low-speed band down to standstill."""
    fz, vx = 700.0, 15.0
    point = fsae.operating_point()
    sigma_k, sigma_a = point.relaxation_lengths(fz)
    u = v = 0.0
    kappas = []
    for _ in range(300):
        u, v, kappa, alpha = advance_slip_state(u, v, vx, vx, 0.0, 1e-3, sigma_k, sigma_a)
        kappas.append(kappa)
    assert kappas[-1] == pytest.approx(-1.0, abs=1e-9)
    assert all(b <= a + 1e-15 for a, b in zip(kappas, kappas[1:], strict=False))  # no chatter
    for speed in np.linspace(15.0, 0.0, 400):
        u, v, kappa, alpha = advance_slip_state(u, v, speed, speed, 0.0, 1e-3, sigma_k, sigma_a)
        out = point.forces(fz, kappa, alpha, 0.0, speed)
        assert all(math.isfinite(f) for f in out)
    assert out[0] < 0.0  # still holding the car


def test_low_speed_damping_fades_out_at_vxlow():
    assert low_speed_time_constant(0.0, 1.0, 0.02) == 0.02
    assert low_speed_time_constant(0.5, 1.0, 0.02) == pytest.approx(0.01)
    assert low_speed_time_constant(1.0, 1.0, 0.02) == 0.0
    assert low_speed_time_constant(-3.0, 1.0, 0.02) == 0.0


def test_zero_relaxation_length_is_floored():
    state = advance_slip_state(0.0, 0.0, 5.0, 0.5, 0.5, 1e-3, 0.0, 0.0)
    assert all(math.isfinite(x) for x in state)
