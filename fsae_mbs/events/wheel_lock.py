"""Wheel lock in a brake test: when each wheel stops turning while the car still moves.

Pure functions on result channels (time in s, SI, ISO slip signs: braking slip negative).

A wheel counts as locked when its longitudinal slip ratio ``kappa = (omega R_e - v) / v``
is at or below ``LOCK_SLIP_RATIO`` (the wheel turns at a tenth of its free-rolling speed or
less) and stays there for ``MIN_LOCK_DURATION_S`` while the car moves faster than
``MIN_MOVING_SPEED_M_PER_S``. A spin-speed threshold alone (``|omega|`` below some rad/s)
calls every braked wheel locked just before the stop, where any rolling wheel turns
slowly; the slip ratio is scaled by the car's speed, and the speed floor keeps the last
metre of the stop, where the slip ratio is ill-conditioned, out of the test.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

#: Slip ratio at or below which a wheel is locked (omega R_e <= 0.1 v).
LOCK_SLIP_RATIO = -0.9
#: Shortest time the slip ratio must stay at or below the lock level, s.
MIN_LOCK_DURATION_S = 0.05
#: The car must move faster than this for a lock to count, m/s.
MIN_MOVING_SPEED_M_PER_S = 1.5


def slip_ratios(
    speed_m_per_s, wheel_speeds_rad_per_s: Mapping[str, np.ndarray], rolling_radius_m
) -> dict[str, np.ndarray]:
    """Longitudinal slip ratio of each wheel from its spin speed, ISO sign.

    Parameters
    ----------
    speed_m_per_s : array
        Car speed over the ground at each sample, m/s (the wheels' own travel speed on a
        straight).
    wheel_speeds_rad_per_s : mapping
        Corner code -> spin speed, rad/s (+ rolling forward).
    rolling_radius_m : float or mapping
        Effective rolling radius, m: one for all wheels or one per corner code.

    Returns
    -------
    dict
        Corner code -> ``(omega R_e - v) / v``; 0 where the car stands (v <= 1 mm/s).
    """
    v = np.asarray(speed_m_per_s, float)
    moving = v > 1e-3
    out = {}
    for code, spin in wheel_speeds_rad_per_s.items():
        radius = (
            rolling_radius_m[code] if isinstance(rolling_radius_m, Mapping) else rolling_radius_m
        )
        if not radius > 0.0:
            raise ValueError(f"rolling radius of wheel {code} must be > 0 m, got {radius}")
        slip = np.asarray(spin, float) * radius - v
        out[code] = np.divide(slip, v, out=np.zeros_like(v), where=moving)
    return out


def lock_times(
    time_s,
    speed_m_per_s,
    slip_ratios_by_wheel: Mapping[str, np.ndarray],
    *,
    start_time_s: float = -np.inf,
    lock_slip_ratio: float = LOCK_SLIP_RATIO,
    min_duration_s: float = MIN_LOCK_DURATION_S,
    min_speed_m_per_s: float = MIN_MOVING_SPEED_M_PER_S,
) -> dict[str, float | None]:
    """Lock time of each wheel, s, or None for a wheel that never locked.

    The lock time is the first sample (at or after ``start_time_s``) of the first run of
    samples in which the slip ratio is at or below ``lock_slip_ratio`` with the car faster
    than ``min_speed_m_per_s``, and that run lasts ``min_duration_s`` or longer (from its
    first to its last sample).

    Parameters
    ----------
    time_s, speed_m_per_s : array
        Sample times (increasing), s, and car speed, m/s.
    slip_ratios_by_wheel : mapping
        Corner code -> slip ratio at each sample (ISO: braking negative); from the model's
        slip-ratio channels or :func:`slip_ratios`.
    """
    time_s = np.asarray(time_s, float)
    moving = (np.asarray(speed_m_per_s, float) > min_speed_m_per_s) & (time_s >= start_time_s)
    result: dict[str, float | None] = {}
    for code, kappa in slip_ratios_by_wheel.items():
        locked = moving & (np.asarray(kappa, float) <= lock_slip_ratio)
        result[code] = _first_held(time_s, locked, min_duration_s)
    return result


def _first_held(time_s: np.ndarray, flag: np.ndarray, min_duration_s: float) -> float | None:
    """Start time of the first run of True samples lasting ``min_duration_s``, or None."""
    edges = np.diff(np.concatenate(([0], flag.astype(np.int8), [0])))
    starts, ends = np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0] - 1
    for first, last in zip(starts, ends, strict=True):
        if time_s[last] - time_s[first] >= min_duration_s - 1e-9:
            return float(time_s[first])
    return None


__all__ = [
    "LOCK_SLIP_RATIO",
    "MIN_LOCK_DURATION_S",
    "MIN_MOVING_SPEED_M_PER_S",
    "lock_times",
    "slip_ratios",
]
