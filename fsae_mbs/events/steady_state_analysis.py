"""The understeer report's analysis: pure functions over steady-state points.

A point is a mapping of unit-bearing keys, as the step-steer series and the constant-radius
test write them in their summaries (``lat_acc_g``, ``steering_wheel_deg``, ``speed_kph``,
``yaw_rate_deg_per_s``, ``side_slip_deg``; the constant-radius test adds model channels
such as ``roll_deg``, ``steer_fl_deg``, ``slip_angle_fl_deg``, ``fz_fl_n``). ISO 8855 signs:
a left turn has a_y > 0 and steer > 0.

Definitions (docs/understeer_report.md):

- steer angle delta = tau_s x steering-wheel angle (tau_s: the overall steering ratio of
  the Ackermann test); understeer angle delta - l r / v (the kinematic steer of the
  path curvature r / v the car drives);
- K_us = d(understeer angle) / d(a_y / g) over the linear range, by least squares with a
  Student-t confidence interval (scipy.stats.linregress); at constant speed this is the
  steer slope minus l g / v^2, on a constant radius the steer slope itself;
- the linear range: the points from the lowest a_y while the understeer angle stays
  within a tolerance of the line fitted to them; its highest a_y is the linear limit;
- yaw-rate gain r / delta = v / (l + K_us v^2 / g); characteristic speed sqrt(l g / K_us)
  (K_us > 0), critical speed sqrt(-l g / K_us) (K_us < 0);
- lateral load transfer distribution: the front axle's share of the total lateral load
  transfer, from the slopes of (Fz_outer - Fz_inner) / 2 of each axle against a_y.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from fsae_mbs.units import KPH, G

CORNERS = ("fl", "fr", "rl", "rr")


@dataclass(frozen=True)
class Slope:
    """A least-squares line y = value x + intercept with a confidence interval on the slope.

    ``low`` and ``high`` bound the slope at ``confidence`` (Student-t with n - 2 degrees
    of freedom; NaN with two points); ``stderr`` is the slope's standard error.
    """

    value: float
    intercept: float
    stderr: float
    low: float
    high: float
    points: int
    r_squared: float
    confidence: float = 0.95

    def scaled(self, factor: float) -> Slope:
        """The same line with y in other units (y x ``factor``)."""
        low, high = sorted((self.low * factor, self.high * factor))
        return Slope(
            self.value * factor,
            self.intercept * factor,
            abs(self.stderr * factor),
            low,
            high,
            self.points,
            self.r_squared,
            self.confidence,
        )

    def as_dict(self) -> dict:
        return {
            "value": self.value,
            "intercept": self.intercept,
            "stderr": self.stderr,
            "low": self.low,
            "high": self.high,
            "points": self.points,
            "r_squared": self.r_squared,
            "confidence": self.confidence,
        }


def fit_slope(x, y, confidence: float = 0.95) -> Slope:
    """Least-squares slope of ``y`` on ``x`` with its ``confidence`` interval.

    Raises
    ------
    ValueError
        With fewer than two points or no spread in ``x``.
    """
    from scipy import stats  # lazy: scipy

    x, y = np.asarray(x, float), np.asarray(y, float)
    if x.size < 2 or np.ptp(x) <= 0.0:
        raise ValueError(f"a slope needs two or more points apart in x (got {x.size})")
    fit = stats.linregress(x, y)
    if x.size > 2:
        half = stats.t.ppf(0.5 + 0.5 * confidence, x.size - 2) * fit.stderr
    else:
        half = math.nan
    return Slope(
        float(fit.slope),
        float(fit.intercept),
        float(fit.stderr),
        float(fit.slope - half),
        float(fit.slope + half),
        int(x.size),
        float(fit.rvalue**2),
        confidence,
    )


def linear_range(
    x,
    y,
    start_x: float = 0.3,
    relative_tolerance: float = 0.1,
    absolute_tolerance: float = math.radians(0.05),
    min_points: int = 3,
) -> np.ndarray:
    """Mask of the points (ordered by ``x``) on the straight part of ``y(x)``.

    The line is first fitted to the points with ``x <= start_x`` (at least ``min_points``);
    walking up in ``x``, each next point joins (and the line is refitted) while its
    distance from the line stays within ``max(absolute_tolerance, relative_tolerance *
    |slope x|)``. The first point out ends the range, unless it is a lone outlier (the
    point after it is back within the tolerance).
    """
    x, y = np.asarray(x, float), np.asarray(y, float)
    order = np.argsort(x)
    xs, ys = x[order], y[order]
    count = max(min(min_points, xs.size), int(np.sum(xs <= start_x)))
    slope, intercept = np.polyfit(xs[:count], ys[:count], 1) if count >= 2 else (0.0, ys[0])

    def out(i: int) -> bool:
        bound = max(absolute_tolerance, relative_tolerance * abs(slope * xs[i]))
        return abs(ys[i] - (slope * xs[i] + intercept)) > bound

    while count < xs.size:
        if out(count) and (count + 1 >= xs.size or out(count + 1)):
            break
        count += 1
        slope, intercept = np.polyfit(xs[:count], ys[:count], 1)
    mask = np.zeros(x.size, bool)
    mask[order[:count]] = True
    return mask


def column(points: Sequence[Mapping], key: str) -> np.ndarray | None:
    """The values of ``key`` over the points; None when a point lacks it."""
    if not points or any(point.get(key) is None for point in points):
        return None
    return np.array([point[key] for point in points], float)


def understeer_angle_rad(points, wheelbase_m: float, tau_s: float) -> np.ndarray:
    """delta - l r / v of each point, rad (delta = tau_s x steering-wheel angle)."""
    steer = tau_s * np.radians(column(points, "steering_wheel_deg"))
    speed = column(points, "speed_kph") * KPH
    yaw_rate = np.radians(column(points, "yaw_rate_deg_per_s"))
    return steer - wheelbase_m * yaw_rate / speed


def axle_slip_angles_deg(points) -> dict[str, np.ndarray] | None:
    """Front and rear axle slip angles, deg, signed as the lateral force (> 0 in a left
    turn): minus the mean of the two wheels' ISO slip angles (a tyre with alpha > 0 pushes
    to the right). None without the slip-angle channels."""
    angles = {}
    for axle, codes in (("front", ("fl", "fr")), ("rear", ("rl", "rr"))):
        left, right = (column(points, f"slip_angle_{code}_deg") for code in codes)
        if left is None or right is None:
            return None
        angles[axle] = -0.5 * (left + right)
    return angles


def mean_steer_deg(points, axle: str) -> np.ndarray | None:
    """Mean road-wheel angle of an axle's two wheels, deg; None without the channels."""
    codes = ("fl", "fr") if axle == "front" else ("rl", "rr")
    left, right = (column(points, f"steer_{code}_deg") for code in codes)
    return None if left is None or right is None else 0.5 * (left + right)


def lateral_transfer_n(points) -> dict[str, np.ndarray] | None:
    """Each axle's lateral load transfer (Fz_right - Fz_left) / 2, N (> 0 in a left turn);
    None without the normal-force channels."""
    transfer = {}
    for axle, (left, right) in (("front", ("fl", "fr")), ("rear", ("rl", "rr"))):
        fz_left, fz_right = column(points, f"fz_{left}_n"), column(points, f"fz_{right}_n")
        if fz_left is None or fz_right is None:
            return None
        transfer[axle] = 0.5 * (fz_right - fz_left)
    return transfer


def _optional_slope(x, y, scale: float = 1.0):
    return None if y is None else fit_slope(x, y).scaled(scale)


def point_gradients(
    points: Sequence[Mapping], wheelbase_m: float, tau_s: float, rack_only_steer_deg=None
) -> dict:
    """Every gradient of a set of steady points over its linear range.

    Parameters
    ----------
    points : sequence of mappings
        Steady states (see the module doc).
    wheelbase_m : float
    tau_s : float
        Overall steering ratio, road-wheel / steering-wheel angle.
    rack_only_steer_deg : array, optional
        The front road-wheel angle the rack alone gives at each point (the kinematics at
        design ride height, deg): with the steer channels, the front roll steer is the
        measured front steer minus it.

    Returns
    -------
    dict
        ``k_us_rad_per_g`` with ``k_us_low/high/stderr_rad_per_g`` (95 %), ``k_us_fit``
        (the :class:`Slope` as a dict), ``linear_limit_g``, ``linear_points``,
        ``steer_gradient_rad_per_g``, ``steering_wheel_gradient_deg_per_g``,
        ``beta_gradient_deg_per_g``, ``roll_gradient_deg_per_g``,
        ``slip_difference_gradient_rad_per_g`` (d(alpha_f - alpha_r) / d(a_y/g)),
        ``roll_steer_gradient_rad_per_g`` (d(delta_rear - delta_front,roll) / d(a_y/g)),
        ``lltd_front``, ``mean_speed_kph``; None where the points cannot give one.
    """
    keys = (
        "k_us_rad_per_g",
        "k_us_low_rad_per_g",
        "k_us_high_rad_per_g",
        "k_us_stderr_rad_per_g",
        "k_us_fit",
        "linear_limit_g",
        "linear_points",
        "steer_gradient_rad_per_g",
        "steering_wheel_gradient_deg_per_g",
        "beta_gradient_deg_per_g",
        "roll_gradient_deg_per_g",
        "slip_difference_gradient_rad_per_g",
        "roll_steer_gradient_rad_per_g",
        "lltd_front",
        "mean_speed_kph",
    )
    result = dict.fromkeys(keys)
    points = [p for p in points if abs(p["lat_acc_g"]) > 1e-6 and p["speed_kph"] > 0.0]
    if len(points) < 3:
        return result
    ay = column(points, "lat_acc_g")
    under = understeer_angle_rad(points, wheelbase_m, tau_s)
    linear = linear_range(ay, under)
    inside = [p for p, keep in zip(points, linear, strict=True) if keep]
    x = ay[linear]
    k_us = fit_slope(x, under[linear])
    result.update(
        k_us_rad_per_g=k_us.value,
        k_us_low_rad_per_g=k_us.low,
        k_us_high_rad_per_g=k_us.high,
        k_us_stderr_rad_per_g=k_us.stderr,
        k_us_fit=k_us.as_dict(),
        linear_limit_g=float(x.max()),
        linear_points=int(linear.sum()),
        mean_speed_kph=float(np.mean(column(inside, "speed_kph"))),
    )
    wheel = column(inside, "steering_wheel_deg")
    result["steer_gradient_rad_per_g"] = fit_slope(x, tau_s * np.radians(wheel)).value
    result["steering_wheel_gradient_deg_per_g"] = fit_slope(x, wheel).value
    for key, name in (
        ("beta_gradient_deg_per_g", "side_slip_deg"),
        ("roll_gradient_deg_per_g", "roll_deg"),
    ):
        values = column(inside, name)
        result[key] = None if values is None else fit_slope(x, values).value
    slips = axle_slip_angles_deg(inside)
    if slips is not None:
        difference = np.radians(slips["front"] - slips["rear"])
        result["slip_difference_gradient_rad_per_g"] = fit_slope(x, difference).value
    front, rear = mean_steer_deg(inside, "front"), mean_steer_deg(inside, "rear")
    if front is not None and rear is not None and rack_only_steer_deg is not None:
        front_roll = front - np.asarray(rack_only_steer_deg, float)[linear]
        result["roll_steer_gradient_rad_per_g"] = fit_slope(x, np.radians(rear - front_roll)).value
    transfer = lateral_transfer_n(inside)
    if transfer is not None:
        result["lltd_front"] = lltd_front(x, transfer["front"], transfer["rear"])
    return result


def lltd_front(lat_acc_g, front_transfer_n, rear_transfer_n) -> float | None:
    """Front share of the total lateral load transfer: the ratio of the slopes against
    a_y (a constant static offset, such as a cross-weight, drops out). None when there
    is no transfer."""
    front = fit_slope(lat_acc_g, front_transfer_n).value
    rear = fit_slope(lat_acc_g, rear_transfer_n).value
    total = front + rear
    return None if abs(total) < 1e-9 else float(front / total)


def yaw_rate_gain(speed_m_per_s, k_us_rad_per_g: float, wheelbase_m: float) -> np.ndarray:
    """Steady-state yaw-rate gain r / delta = v / (l + K_us v^2 / g), 1/s (per rad of
    road-wheel angle)."""
    speed = np.asarray(speed_m_per_s, float)
    return speed / (wheelbase_m + k_us_rad_per_g * speed**2 / G)


def characteristic_speed(k_us_rad_per_g: float, wheelbase_m: float) -> dict:
    """The characteristic speed sqrt(l g / K_us) of an understeering car (where its
    yaw-rate gain peaks) or the critical speed sqrt(-l g / K_us) of an oversteering one
    (where the gain grows without bound), m/s and km/h; neutral: no such speed."""
    if abs(k_us_rad_per_g) < 1e-12:
        return {"kind": "neutral", "speed_m_per_s": None, "speed_kph": None}
    kind = "characteristic" if k_us_rad_per_g > 0 else "critical"
    speed = math.sqrt(wheelbase_m * G / abs(k_us_rad_per_g))
    return {"kind": kind, "speed_m_per_s": speed, "speed_kph": speed / KPH}


def agreement(a: Mapping, b: Mapping) -> dict:
    """How two K_us estimates (``k_us_rad_per_g``, ``k_us_low/high/stderr_rad_per_g``)
    agree: their difference, its standard error (the two combined), and whether each lies
    inside the other's confidence interval or the intervals only overlap."""
    value_a, value_b = a["k_us_rad_per_g"], b["k_us_rad_per_g"]
    difference = value_a - value_b
    stderr = math.hypot(a["k_us_stderr_rad_per_g"], b["k_us_stderr_rad_per_g"])
    low_a, high_a = a["k_us_low_rad_per_g"], a["k_us_high_rad_per_g"]
    low_b, high_b = b["k_us_low_rad_per_g"], b["k_us_high_rad_per_g"]
    mutual = low_a <= value_b <= high_a and low_b <= value_a <= high_b
    overlap = max(low_a, low_b) <= min(high_a, high_b)
    verdict = "agree" if mutual else ("intervals overlap" if overlap else "differ")
    return {
        "difference_rad_per_g": difference,
        "difference_stderr_rad_per_g": stderr,
        "difference_in_stderr": difference / stderr if stderr > 0 else None,
        "relative_difference": difference / value_b if value_b else None,
        "verdict": verdict,
    }


def understeer_budget(
    total_rad_per_g: float,
    without_camber_rad_per_g: float,
    slip_gradient_without_camber_rad_per_g: float,
    roll_steer_rad_per_g: float,
    compliance_rad_per_g: float = 0.0,
) -> dict:
    """K_us split into its contributions, rad/g.

    - camber: the total minus the total of the rerun without the tyre's camber sensitivity;
    - roll steer: d(delta_rear - delta_front,roll) / d(a_y / g) from the steer channels;
    - compliance steer: given (the total minus the total of a rerun with a rigid steering);
    - tyres and load transfer: the slip-angle difference d(alpha_f - alpha_r) / d(a_y/g)
      of the rerun without camber sensitivity (what the tyres on their loads need).

    ``residual`` = total - sum of the parts: what the split leaves (the bicycle-model
    small-angle approximation, the roll steer's change between the two runs and the
    fits' scatter).
    """
    parts = {
        "tyres_and_load_transfer": slip_gradient_without_camber_rad_per_g,
        "camber": total_rad_per_g - without_camber_rad_per_g,
        "roll_steer": roll_steer_rad_per_g,
        "compliance_steer": compliance_rad_per_g,
    }
    residual = total_rad_per_g - sum(parts.values())
    gross = sum(abs(value) for value in parts.values())
    return {
        "total_rad_per_g": total_rad_per_g,
        "parts_rad_per_g": parts,
        "residual_rad_per_g": residual,
        # against the parts' sizes (the total itself may be near 0 for a neutral car)
        "residual_of_parts": residual / gross if gross else None,
    }
