"""The understeer report's analysis (fsae_mbs.events.steady_state_analysis) on the steady
states of a linear bicycle model, whose figures are known in closed form (Milliken &
Milliken, Race Car Vehicle Dynamics, ch. 5; docs/understeer_report.md):

    K_us = W_f / C_f - W_r / C_r (rad/g),   delta = l / R + K_us a_y / g,
    beta = b / R - alpha_r,   alpha_r = m a_y a / (l C_r),   r = v / R.

Both test methods (constant speed, constant radius) must return these numbers exactly,
and so must the gradients built on the model channels (roll, steer, slip angles, loads).
"""

import math

import numpy as np
import pytest

from fsae_mbs.events import steady_state_analysis as understeer
from fsae_mbs.units import KPH, G

MASS, A, B, TRACK, CG_HEIGHT = 275.0, 0.80, 0.75, 1.2, 0.28
L = A + B
C_FRONT, C_REAR = 32000.0, 41000.0  # axle cornering stiffness, N/rad
TAU_S = 0.18
ROLL_GRADIENT_DEG = 1.4  # deg/g
LLTD = 0.47  # front share of the lateral load transfer
REAR_ROLL_STEER, FRONT_ROLL_STEER = -0.002, 0.001  # rad per g of the steer channels
K_US = MASS * G * B / L / C_FRONT - MASS * G * A / L / C_REAR


def bicycle_point(speed, radius, k_us=K_US) -> dict:
    """A steady state of the linear bicycle model, keyed as the events write points."""
    ay = speed**2 / radius
    delta = L / radius + k_us * ay / G
    alpha_f = MASS * ay * B / L / C_FRONT
    alpha_r = MASS * ay * A / L / C_REAR
    transfer = MASS * ay * CG_HEIGHT / TRACK  # total (Fz_out - Fz_in) / 2 summed over axles
    rack_only = math.degrees(delta)  # the rack's own front steer
    point = {
        "lat_acc_g": ay / G,
        "speed_kph": speed / KPH,
        "yaw_rate_deg_per_s": math.degrees(speed / radius),
        "steering_wheel_deg": math.degrees(delta / TAU_S),
        "side_slip_deg": math.degrees(B / radius - alpha_r),
        "roll_deg": ROLL_GRADIENT_DEG * ay / G,
        "rack_mm": rack_only,  # any monotonic stand-in; the rack-only steer is given apart
        "steer_fl_deg": rack_only + math.degrees(FRONT_ROLL_STEER * ay / G),
        "steer_fr_deg": rack_only + math.degrees(FRONT_ROLL_STEER * ay / G),
        "steer_rl_deg": math.degrees(REAR_ROLL_STEER * ay / G),
        "steer_rr_deg": math.degrees(REAR_ROLL_STEER * ay / G),
        # ISO slip angles: a tyre with alpha > 0 pushes to the right
        "slip_angle_fl_deg": -math.degrees(alpha_f),
        "slip_angle_fr_deg": -math.degrees(alpha_f),
        "slip_angle_rl_deg": -math.degrees(alpha_r),
        "slip_angle_rr_deg": -math.degrees(alpha_r),
    }
    static_f, static_r = MASS * G * B / L / 2, MASS * G * A / L / 2
    for code, static, share, sign in (
        ("fl", static_f, LLTD, -1),
        ("fr", static_f, LLTD, 1),
        ("rl", static_r, 1 - LLTD, -1),
        ("rr", static_r, 1 - LLTD, 1),
    ):
        point[f"fz_{code}_n"] = static + sign * share * transfer
    return point


def constant_speed_points(speed=50 * KPH, count=8):
    return [bicycle_point(speed, speed**2 / (G * g)) for g in np.linspace(0.1, 0.8, count)]


def constant_radius_points(radius=15.0, count=30):
    return [bicycle_point(math.sqrt(g * G * radius), radius) for g in np.linspace(0.1, 1.2, count)]


def rack_only(points):
    return np.array([p["rack_mm"] for p in points])


@pytest.mark.parametrize("method", ["constant speed", "constant radius"])
def test_k_us_of_a_linear_bicycle_is_exact_by_both_methods(method):
    points = constant_speed_points() if method == "constant speed" else constant_radius_points()
    found = understeer.point_gradients(points, L, TAU_S, rack_only(points))
    assert found["k_us_rad_per_g"] == pytest.approx(K_US, abs=1e-12)
    assert found["k_us_low_rad_per_g"] == pytest.approx(K_US, abs=1e-9)  # a perfect line
    assert found["k_us_high_rad_per_g"] == pytest.approx(K_US, abs=1e-9)
    assert found["linear_points"] == len(points)
    assert found["linear_limit_g"] == pytest.approx(points[-1]["lat_acc_g"])
    assert found["roll_gradient_deg_per_g"] == pytest.approx(ROLL_GRADIENT_DEG)
    assert found["lltd_front"] == pytest.approx(LLTD)
    slip = MASS * G * B / L / C_FRONT - MASS * G * A / L / C_REAR  # alpha_f - alpha_r per g
    assert found["slip_difference_gradient_rad_per_g"] == pytest.approx(slip)
    roll_steer = REAR_ROLL_STEER - FRONT_ROLL_STEER
    assert found["roll_steer_gradient_rad_per_g"] == pytest.approx(roll_steer, abs=1e-12)


def test_side_slip_gradient_differs_by_the_kinematic_term_between_the_methods():
    speed = 50 * KPH
    rear = MASS * G * A / L / C_REAR  # d(alpha_r) / d(a_y / g), rad/g
    at_speed = understeer.point_gradients(constant_speed_points(speed), L, TAU_S)
    on_circle = understeer.point_gradients(constant_radius_points(), L, TAU_S)
    assert at_speed["beta_gradient_deg_per_g"] == pytest.approx(
        math.degrees(B * G / speed**2 - rear)
    )
    assert on_circle["beta_gradient_deg_per_g"] == pytest.approx(math.degrees(-rear))
    # at constant speed the steer slope holds l g / v^2 on top of K_us; on a circle it is K_us
    assert at_speed["steer_gradient_rad_per_g"] == pytest.approx(K_US + L * G / speed**2)
    assert on_circle["steer_gradient_rad_per_g"] == pytest.approx(K_US, abs=1e-12)


def test_linear_limit_is_where_the_curve_leaves_the_line():
    points = constant_radius_points(count=40)
    for point in points:  # the understeer angle grows faster past 0.9 g
        extra = 0.05 * max(point["lat_acc_g"] - 0.9, 0.0) ** 1.0
        point["steering_wheel_deg"] += math.degrees(extra / TAU_S)
    found = understeer.point_gradients(points, L, TAU_S)
    inside = [p["lat_acc_g"] for p in points if p["lat_acc_g"] <= 0.9 + 1e-9]
    # the first point past the kink lies 0.05 x 0.028 g = 1.4 mrad off: beyond the
    # tolerance (10 % of 0.9 K_us = 0.3 mrad); every point before it is on the line
    assert found["linear_limit_g"] == pytest.approx(max(inside))
    assert found["k_us_rad_per_g"] == pytest.approx(K_US, abs=1e-12)


def test_confidence_interval_is_the_student_t_interval_and_holds_the_true_slope():
    from scipy import stats

    rng = np.random.default_rng(4)
    x = np.linspace(0.1, 1.0, 12)
    y = 0.02 * x + 0.001 + rng.normal(0.0, 2e-4, x.size)
    slope = understeer.fit_slope(x, y)
    half = stats.t.ppf(0.975, x.size - 2) * slope.stderr
    assert (slope.low, slope.high) == pytest.approx((slope.value - half, slope.value + half))
    assert slope.low < 0.02 < slope.high
    assert slope.stderr > 0.0


def test_yaw_rate_gain_peaks_at_the_characteristic_speed():
    speed = understeer.characteristic_speed(K_US, L)
    assert speed["kind"] == "characteristic"
    v = np.linspace(1.0, 80.0, 8001)
    gain = understeer.yaw_rate_gain(v, K_US, L)
    assert v[np.argmax(gain)] == pytest.approx(speed["speed_m_per_s"], abs=0.01)
    assert gain.max() == pytest.approx(speed["speed_m_per_s"] / (2 * L), rel=1e-6)


def test_an_oversteering_car_has_a_critical_speed_where_the_gain_diverges():
    speed = understeer.characteristic_speed(-0.01, L)
    assert speed["kind"] == "critical"
    assert L - 0.01 * speed["speed_m_per_s"] ** 2 / G == pytest.approx(0.0, abs=1e-12)
    assert understeer.characteristic_speed(0.0, L)["kind"] == "neutral"


def test_budget_parts_add_up_to_the_total_with_the_residual():
    budget = understeer.understeer_budget(0.010, 0.008, 0.012, -0.0035)
    parts = budget["parts_rad_per_g"]
    assert parts["camber"] == pytest.approx(0.002)
    assert parts["compliance_steer"] == 0.0
    assert sum(parts.values()) + budget["residual_rad_per_g"] == pytest.approx(0.010)
    assert budget["residual_rad_per_g"] == pytest.approx(0.008 - 0.012 + 0.0035)


def test_agreement_of_two_estimates():
    def estimate(value, stderr):
        return {
            "k_us_rad_per_g": value,
            "k_us_stderr_rad_per_g": stderr,
            "k_us_low_rad_per_g": value - 2 * stderr,
            "k_us_high_rad_per_g": value + 2 * stderr,
        }

    assert (
        understeer.agreement(estimate(0.010, 0.001), estimate(0.011, 0.001))["verdict"] == "agree"
    )
    assert understeer.agreement(estimate(0.010, 0.001), estimate(0.013, 0.001))["verdict"] == (
        "intervals overlap"
    )
    apart = understeer.agreement(estimate(0.010, 0.0005), estimate(0.020, 0.0005))
    assert apart["verdict"] == "differ"
    assert apart["difference_in_stderr"] == pytest.approx(-0.010 / math.hypot(0.0005, 0.0005))
