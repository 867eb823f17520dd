"""Understeer gradient of a step-steer series from the steering-wheel angle.

The procedure takes the front steer angle as ``delta_p = tau_s delta_v``: the steering
ratio ``tau_s`` of the slow Ackermann test times the steering-wheel angle the driver holds.
That angle includes what the steering system gives way under the tyres' aligning moments
(compliance understeer), which the road-wheel angle does not show. Both gradients are
returned: the procedure's (by steering wheel) and the road-wheel channel's.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from fsae_mbs.events.analysis import SteadyPoint, understeer_gradient


def understeer_by_steering_wheel(
    steering_wheel_rad: Sequence[float],
    lat_acc_m_per_s2: Sequence[float],
    speed_m_per_s: Sequence[float],
    tau_s: float,
    wheelbase_m: float,
    *,
    road_wheel_rad: Sequence[float] | None = None,
    side_slip_rad: Sequence[float] | None = None,
) -> dict:
    """K_us from ``tau_s`` x steering-wheel angle, and from the road-wheel angle beside it.

    Parameters
    ----------
    steering_wheel_rad, lat_acc_m_per_s2, speed_m_per_s : sequence
        One value per steady state: steering-wheel angle, rad; lateral acceleration, m/s^2;
        speed, m/s.
    tau_s : float
        Steering ratio, road-wheel / steering-wheel angle (Ackermann test).
    wheelbase_m : float
    road_wheel_rad : sequence, optional
        Mean front road-wheel angle of each steady state, rad.
    side_slip_rad : sequence, optional
        Side-slip angle of each steady state, rad (for the side-slip gradient).

    Returns
    -------
    dict
        ``k_us_rad_per_g``, ``slope_rad_per_g``, ``intercept_rad``, ``linear_limit_g``,
        ``linear_points``, ``beta_gradient_deg_per_g``, ``speed_m_per_s`` of the
        steering-wheel fit (:func:`fsae_mbs.events.analysis.understeer_gradient`), ``tau_s``,
        and ``k_us_road_wheel_rad_per_g`` / ``slope_road_wheel_rad_per_g`` (None without
        road-wheel angles).

    Raises
    ------
    ValueError
        For fewer than two steady states, mismatched lengths or a non-positive ``tau_s``.
    """
    if not tau_s > 0.0:
        raise ValueError(f"tau_s must be > 0, got {tau_s}")
    sw = np.asarray(steering_wheel_rad, float)
    ay = np.asarray(lat_acc_m_per_s2, float)
    v = np.asarray(speed_m_per_s, float)
    beta = np.zeros_like(sw) if side_slip_rad is None else np.asarray(side_slip_rad, float)
    if not sw.shape == ay.shape == v.shape == beta.shape:
        raise ValueError("one steering-wheel angle, lateral acceleration and speed per point")

    def points(steer):
        return [
            SteadyPoint(float(d), float(s), float(a), float(b), float(u), 0.0)
            for d, s, a, b, u in zip(sw, steer, ay, beta, v, strict=True)
        ]

    out = understeer_gradient(points(tau_s * sw), wheelbase_m)
    out["tau_s"] = float(tau_s)
    out["k_us_road_wheel_rad_per_g"] = out["slope_road_wheel_rad_per_g"] = None
    if road_wheel_rad is not None:
        road = np.asarray(road_wheel_rad, float)
        if road.shape != sw.shape:
            raise ValueError("one road-wheel angle per point")
        by_road = understeer_gradient(points(road), wheelbase_m)
        out["k_us_road_wheel_rad_per_g"] = by_road["k_us_rad_per_g"]
        out["slope_road_wheel_rad_per_g"] = by_road["slope_rad_per_g"]
    return out


__all__ = ["understeer_by_steering_wheel"]
