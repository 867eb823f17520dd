"""Post-processing of event runs: the figures each FSAE test reports.

Pure functions on arrays of result channels (time in s, SI, ISO 8855 axes), so that they
are tested on any model's output. Angles in the returned summaries carry their unit in
the key name.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from fsae_mbs.units import KPH, G


def ms(time_s: float | None) -> float | None:
    """A time rounded to 0.1 ms (drops the float noise of summed steps)."""
    return None if time_s is None else round(float(time_s), 4)


def crossing_times(time_s: np.ndarray, signal: np.ndarray, level: float, rising: bool = True):
    """Times at which ``signal`` crosses ``level`` (linear interpolation), s."""
    t, y = np.asarray(time_s, float), np.asarray(signal, float) - level
    if rising:
        index = np.nonzero((y[:-1] < 0.0) & (y[1:] >= 0.0))[0]
    else:
        index = np.nonzero((y[:-1] > 0.0) & (y[1:] <= 0.0))[0]
    fraction = -y[index] / (y[index + 1] - y[index])
    return t[index] + fraction * (t[index + 1] - t[index])


def first_time_over(time_s: np.ndarray, signal: np.ndarray, level: float) -> float | None:
    """First time ``signal`` reaches ``level`` (interpolated), or None, s."""
    signal = np.asarray(signal, float)
    if signal.size and signal[0] >= level:
        return float(time_s[0])
    times = crossing_times(time_s, signal, level)
    return float(times[0]) if times.size else None


# -- tilt ---------------------------------------------------------------------------------


def tilt_summary(angle_deg: np.ndarray, normal_forces_n: Mapping[str, np.ndarray],
                 min_normal_force_n: float = 0.0) -> dict:  # fmt: skip
    """Minimum normal force of each tyre over the tilt and the angle of the lowest one.

    Parameters
    ----------
    angle_deg : ndarray
        Platform angle at each sample, deg.
    normal_forces_n : mapping
        Corner code (``fl`` ...) -> normal force at each sample, N.
    min_normal_force_n : float
        Pass threshold: every tyre's load must stay above it.
    """
    minima = {code: float(np.min(fz)) for code, fz in normal_forces_n.items()}
    lowest = min(minima, key=minima.get)
    at = int(np.argmin(normal_forces_n[lowest]))
    return {
        "passed": bool(all(value > min_normal_force_n for value in minima.values())),
        "min_fz_n": minima,
        "lowest_wheel": lowest,
        "angle_deg_at_min": float(angle_deg[at]),
        "max_angle_deg": float(np.max(angle_deg)),
    }


# -- brake ---------------------------------------------------------------------------------


def lock_times(
    time_s: np.ndarray,
    speed_m_per_s: np.ndarray,
    wheel_speeds_rad_per_s: Mapping[str, np.ndarray],
    start_time_s: float,
    moving_speed_m_per_s: float = 0.1,
    locked_rad_per_s: float = 0.5,
) -> dict:
    """First time after ``start_time_s`` each wheel's spin speed falls to (near) zero while
    the car still moves faster than ``moving_speed_m_per_s``; None when it never locks.
    """
    time_s = np.asarray(time_s, float)
    moving = (np.asarray(speed_m_per_s) > moving_speed_m_per_s) & (time_s >= start_time_s)
    result = {}
    for code, spin in wheel_speeds_rad_per_s.items():
        locked = moving & (np.abs(np.asarray(spin)) <= locked_rad_per_s)
        result[code] = float(time_s[np.argmax(locked)]) if locked.any() else None
    return result


def stopping_distance_m(time_s, distance_m, brake, speed_m_per_s, stop_speed_m_per_s) -> dict:
    """Distance from the first touch of the brake pedal to the stop, m, with the speed then."""
    brake = np.asarray(brake, float)
    if not np.any(brake > 0.0):
        return {"stopping_distance_m": None, "brake_start_time_s": None, "brake_speed_kph": None}
    start = int(np.argmax(brake > 0.0))
    stopped = np.nonzero((np.asarray(speed_m_per_s) < stop_speed_m_per_s)
                         & (np.arange(brake.size) > start))[0]  # fmt: skip
    end = int(stopped[0]) if stopped.size else brake.size - 1
    return {
        "stopping_distance_m": float(distance_m[end] - distance_m[start]),
        "brake_start_time_s": float(time_s[start]),
        "brake_speed_kph": float(speed_m_per_s[start] / KPH),
        "stopped": bool(stopped.size),
    }


# -- acceleration ------------------------------------------------------------------------------


def photocell_time_s(time_s, distance_m, start_m: float, finish_m: float) -> float | None:
    """Time between the photocells at ``start_m`` and ``finish_m`` of travel, s."""
    start = first_time_over(time_s, distance_m, start_m)
    finish = first_time_over(time_s, distance_m, finish_m)
    if start is None or finish is None:
        return None
    return finish - start


def moving_average(time_s, signal, window_s: float) -> np.ndarray:
    """Centred moving average over ``window_s`` (an odd number of samples of a uniform time
    base, the ends padded with their values)."""
    time_s, signal = np.asarray(time_s, float), np.asarray(signal, float)
    if time_s.size < 2:
        return signal.copy()
    step = float(np.median(np.diff(time_s)))
    count = 2 * int(round(0.5 * window_s / step)) + 1
    kernel = np.ones(count) / count
    padded = np.pad(signal, (count // 2, count - 1 - count // 2), mode="edge")
    return np.convolve(padded, kernel, mode="valid")


# -- skidpad ---------------------------------------------------------------------------------


def skidpad_circle_time_s(time_s, x_m, timing_line_x_m: float, circle: int = 1):
    """Time of full circle number ``circle`` between crossings of the timing line, s.

    The timing line is x = ``timing_line_x_m`` (through the circles' common tangent point,
    perpendicular to the straights); the car crosses it forwards at the start of every
    circle. Returns (time, start time), or (None, None) when the circle was not completed.
    """
    crossings = crossing_times(time_s, x_m, timing_line_x_m, rising=True)
    if crossings.size < circle + 1:
        return None, None
    return float(crossings[circle] - crossings[circle - 1]), float(crossings[circle - 1])


# -- step steer and steering ratio ---------------------------------------------------------


@dataclass(frozen=True)
class SteadyPoint:
    """One steady state of a step-steer series (SI; steer is the road-wheel angle)."""

    steering_wheel_rad: float
    steer_rad: float
    lat_acc_m_per_s2: float
    side_slip_rad: float
    speed_m_per_s: float
    yaw_rate_rad_per_s: float


def understeer_gradient(points: Sequence[SteadyPoint], wheelbase_m: float,
                        linear_tolerance: float = 0.10, min_points: int = 3) -> dict:  # fmt: skip
    """Understeer gradient of a constant-speed step-steer series (docs/procedures.md,
    Step-steer series).

    delta_p = l / R + K_us a_y / g at constant speed, with R = v^2 / a_y, so
    K_us = d(delta_p) / d(a_y / g) - l g / v^2. The slope is the least-squares line
    (with an intercept, which takes up a small steer offset) over the linear range: from
    the first ``min_points`` on, each next point belongs to it while the local gradient
    from the point before stays within ``linear_tolerance`` (relative) of the fitted
    slope; the lateral acceleration of the last such point is the linear limit.

    Returns
    -------
    dict
        ``slope_rad_per_g``, ``intercept_rad``, ``k_us_rad_per_g``,
        ``beta_gradient_deg_per_g``, ``linear_limit_g``, ``linear_points`` and the mean
        ``speed_m_per_s`` of the linear points.
    """
    points = [p for p in points if abs(p.lat_acc_m_per_s2) > 1e-6]
    if len(points) < 2:
        raise ValueError("an understeer gradient needs two or more steady points")
    ay_g = np.array([p.lat_acc_m_per_s2 / G for p in points])
    steer = np.array([p.steer_rad for p in points])
    beta = np.array([p.side_slip_rad for p in points])
    count = min(min_points, len(points))
    slope, intercept = np.polyfit(ay_g[:count], steer[:count], 1)
    while count < len(points):
        run = ay_g[count] - ay_g[count - 1]
        local = (steer[count] - steer[count - 1]) / run if abs(run) > 1e-12 else math.inf
        if abs(local - slope) > linear_tolerance * abs(slope):
            break
        count += 1
        slope, intercept = np.polyfit(ay_g[:count], steer[:count], 1)
    speed = float(np.mean([p.speed_m_per_s for p in points[:count]]))
    beta_slope = np.polyfit(ay_g[:count], beta[:count], 1)[0]
    return {
        "slope_rad_per_g": float(slope),
        "intercept_rad": float(intercept),
        "k_us_rad_per_g": float(slope - wheelbase_m * G / speed**2),
        "beta_gradient_deg_per_g": float(math.degrees(beta_slope)),
        "linear_limit_g": float(abs(ay_g[count - 1])),
        "linear_points": int(count),
        "speed_m_per_s": speed,
    }


def _window(time_s: np.ndarray, end_time_s: float, window_s: float) -> np.ndarray:
    """Mask of the samples in the ``window_s`` before ``end_time_s`` (at least one)."""
    time_s = np.asarray(time_s)
    mask = (time_s > end_time_s - window_s) & (time_s <= end_time_s)
    if not mask.any():
        mask = np.argmin(np.abs(time_s - end_time_s)) == np.arange(time_s.size)
    return mask


def steady_mean(time_s: np.ndarray, signal: np.ndarray, end_time_s: float, window_s: float):
    """Mean of ``signal`` over the ``window_s`` before ``end_time_s``."""
    return float(np.mean(np.asarray(signal)[_window(time_s, end_time_s, window_s)]))


def steady_spread(time_s: np.ndarray, signal: np.ndarray, end_time_s: float, window_s: float):
    """Peak-to-peak of ``signal`` over the ``window_s`` before ``end_time_s``."""
    return float(np.ptp(np.asarray(signal)[_window(time_s, end_time_s, window_s)]))


# -- transient manoeuvres ------------------------------------------------------------------


def step_response(time_s, signal, reference_time_s: float, steady_window_s: float,
                  min_steady: float = 1e-9) -> dict:  # fmt: skip
    """Step-response figures of ``signal`` after a steering step (ISO 7401 definitions).

    The steady value is the mean over the last ``steady_window_s`` of the record; the
    response time is from ``reference_time_s`` (the steering input at half its step) to
    the first time the signal reaches 90 % of the steady value; the peak is the first
    local maximum (in the steady value's direction) after that, before the steady window,
    its response time measured from the same reference; the overshoot
    O = (peak - steady) / steady (negative when the first peak stays below a value the
    response creeps up to). A response without a peak before the steady window has its
    largest value there as the peak.

    Returns
    -------
    dict
        ``steady``, ``peak``, ``response_time_s``, ``peak_response_time_s``,
        ``overshoot``; all None but ``steady`` when ``|steady| < min_steady`` (no
        direction to measure against) or the response never reaches 90 %.
    """
    time_s, signal = np.asarray(time_s, float), np.asarray(signal, float)
    steady = steady_mean(time_s, signal, float(time_s[-1]), steady_window_s)
    figures = dict(steady=steady, peak=None, response_time_s=None, peak_response_time_s=None,
                   overshoot=None)  # fmt: skip
    if abs(steady) < min_steady:
        return figures
    sign = 1.0 if steady > 0.0 else -1.0
    after = time_s >= reference_time_s
    rising = first_time_over(time_s[after], sign * signal[after], 0.9 * abs(steady))
    if rising is None:
        return figures
    figures["response_time_s"] = rising - reference_time_s
    window = (time_s >= rising) & (time_s < time_s[-1] - steady_window_s)
    if window.sum() < 2:
        window = time_s >= rising
    times, values = time_s[window], sign * signal[window]
    turns = np.nonzero(values[:-1] >= values[1:])[0]
    index = int(turns[0]) if turns.size else int(np.argmax(values))
    peak = sign * float(values[index])
    figures.update(
        peak=peak,
        peak_response_time_s=float(times[index] - reference_time_s),
        overshoot=(peak - steady) / steady,
    )
    return figures


def rms(values) -> float:
    """Root mean square of ``values`` (0 for none)."""
    values = np.asarray(values, float)
    return float(np.sqrt(np.mean(values**2))) if values.size else 0.0


def rate_of(time_s, signal) -> np.ndarray:
    """Time derivative of ``signal`` by central differences, per s."""
    return np.gradient(np.asarray(signal, float), np.asarray(time_s, float))


def value_at(time_s, signal, at_s: float) -> float:
    """``signal`` at ``at_s`` (linear interpolation; held beyond the record)."""
    return float(np.interp(at_s, time_s, signal))


def arc_deviation_m(trace: Mapping[str, np.ndarray], start_s: float, end_s: float) -> float:
    """Lateral deviation at ``end_s`` from the path the car was on at ``start_s``.

    The reference path is the arc continued from the car's position and course at
    ``start_s`` (course = yaw + side-slip) with that moment's path curvature
    a_y / v^2, over the distance the car actually travelled. Positive: the car ends to the
    left of the continued arc (inside a left bend: it tucks in), m. ``trace``: the
    driver's trace (``time_s``, ``x_m``, ``y_m``, ``yaw_rad``, ``side_slip_rad``,
    ``speed_m_per_s``, ``ay_m_per_s2``, ``distance_m``).
    """
    t = trace["time_s"]

    def at(key: str, time: float) -> float:
        return value_at(t, trace[key], time)

    speed = max(at("speed_m_per_s", start_s), 0.1)
    curvature = at("ay_m_per_s2", start_s) / speed**2
    course = at("yaw_rad", start_s) + at("side_slip_rad", start_s)
    travelled = at("distance_m", end_s) - at("distance_m", start_s)
    x0, y0 = at("x_m", start_s), at("y_m", start_s)
    if abs(curvature) < 1e-9:
        x_ref = x0 + travelled * math.cos(course)
        y_ref = y0 + travelled * math.sin(course)
        heading = course
    else:
        heading = course + curvature * travelled
        x_ref = x0 + (math.sin(heading) - math.sin(course)) / curvature
        y_ref = y0 - (math.cos(heading) - math.cos(course)) / curvature
    dx, dy = at("x_m", end_s) - x_ref, at("y_m", end_s) - y_ref
    return float(math.cos(heading) * dy - math.sin(heading) * dx)
