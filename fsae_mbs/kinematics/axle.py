"""Both corners of an axle: roll and steer sweeps, roll stiffness, design metrics.

Frame: the chassis frame (ISO 8855 vehicle axes at design: x forward, y left, z up, m);
metrics in the road frame (:mod:`fsae_mbs.kinematics.metrics` states the signs).

Roll (ISO 8855): rotation of the chassis about the x axis through the ground under the
vehicle centre line; positive rolls the right side down. The wheels stand on the road (no
tyre deflection in the kinematic sweep). Roll stiffness is that of the suspension alone
(coil springs and anti-roll bar, wheels on the road, tyres rigid), ``d^2 V / d phi^2`` of
the elastic energy at design without the preload term; the tyres' series compliance is
in :mod:`fsae_mbs.kinematics.elastic`.

Anti-roll bar: its twist is the mean of the two levers' angles about the bar axis (a
balance beam at the lever tip leaves heave free, see :mod:`fsae_mbs.kinematics`), so the
bar's roll stiffness is
``k_bar (d twist / d phi)^2`` with ``k_bar = AntiRollBar.torsional_rate_nm_per_rad``.
"""

from __future__ import annotations

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.kinematics import metrics as m
from fsae_mbs.kinematics.corner import CornerKinematics
from fsae_mbs.units import G

DEG, MM = m.DEG, m.MM
ROLL_STEP_RAD = 1e-4  #: central-difference step of the design-position roll rates
RACK_STEP_M = 1e-5  #: central-difference step of the steering ratio
ACKERMANN_STEERING_WHEEL_DEG = 90.0  #: steering-wheel angle at which Ackermann is quoted

#: Keys of a corner that describe the wheel alone (left and right give equal numbers).
WHEEL_KEYS = (
    "camber_deg", "toe_deg", "caster_deg", "kpi_deg", "scrub_radius_mm",
    "mechanical_trail_mm", "spindle_length_mm", "roll_centre_height_mm",
    "half_track_change_mm", "wheelbase_change_mm", "spring_motion_ratio",
    "arb_motion_ratio", "wheel_rate_n_per_m", "camber_gain_deg_per_mm",
    "bump_steer_deg_per_mm", "spring_compression_mm",
)  # fmt: skip


def axle_corners(vehicle, axle: str) -> dict[str, CornerKinematics]:
    """The left and right :class:`CornerKinematics` of ``axle``."""
    return {side: CornerKinematics(vehicle, axle, side) for side in ("left", "right")}


def sweep_roll(vehicle, axle: str, roll_rad, corners=None, rack_m=0.0) -> dict:
    """The axle rolled with both wheels on the road.

    Parameters
    ----------
    vehicle : Vehicle
    axle : {"front", "rear"}
    roll_rad : float or array
        Chassis roll angle, rad (ISO 8855: positive = right side down).
    corners : dict, optional
        Ready :func:`axle_corners` (saves rebuilding them).
    rack_m : float or array, optional
        Rack travel at the same time (front), m, broadcast with ``roll_rad``.

    Returns
    -------
    dict
        ``roll_deg``; axle values ``roll_centre_height_mm`` (above the road, where the
        two front-view force lines meet), ``roll_centre_lateral_mm`` (road frame, + left),
        ``arb_twist_deg``, ``track_change_mm``; and ``left`` / ``right``: each corner's
        metric dict (road-frame metrics, its own wheel travel ``travel_mm``; without the
        single-corner roll centre, which assumes a mirror-image partner).
    """
    corners = corners or axle_corners(vehicle, axle)
    roll, rack = np.broadcast_arrays(
        np.asarray(roll_rad, dtype=float), np.asarray(rack_m, dtype=float)
    )
    shape = roll.shape
    flat = roll.ravel()
    sides = {side: corner.solve_on_ground(roll, rack) for side, corner in corners.items()}
    left, right = sides["left"], sides["right"]
    rc_y, rc_z = m.intersect(left["_front_view_line"], right["_front_view_line"])
    out = {
        "roll_deg": flat * DEG,
        "roll_centre_height_mm": rc_z * MM,
        "roll_centre_lateral_mm": rc_y * MM,
        "arb_twist_deg": 0.5 * (left["_lever_angle"] + right["_lever_angle"]) * DEG,
        "track_change_mm": left["half_track_change_mm"] + right["half_track_change_mm"],
    }
    out = {key: value.reshape(shape) for key, value in out.items()}
    for corner in (left, right):  # a lone corner's (mirror-image) roll centre means nothing here
        corner.pop("roll_centre_height_mm")
    out["left"], out["right"] = left, right
    return out


def sweep_steer_axle(vehicle, rack_m, travel_m=0.0, corners=None) -> dict:
    """Both front wheels over rack travel, with Ackermann.

    Returns
    -------
    dict
        ``rack_mm``, ``steering_wheel_deg``, ``road_wheel_angle_deg`` (mean of the two),
        ``ackermann_percent`` (100 = ideal Ackermann for the inner wheel's angle, 0 =
        parallel steer; undefined near centre, where it is reported as 0), and ``left`` /
        ``right`` corner dicts.
    """
    if not vehicle.front.steered:
        raise InputError("the front axle is not steered", key="front.steered")
    corners = corners or axle_corners(vehicle, "front")
    rack = np.asarray(rack_m, dtype=float)
    left = corners["left"].solve(travel_m, rack)
    right = corners["right"].solve(travel_m, rack)
    delta_l = np.radians(left["road_wheel_angle_deg"])
    delta_r = np.radians(right["road_wheel_angle_deg"])
    per_rad = vehicle.steering.rack_travel_per_steering_wheel_m_per_rad
    return {
        "rack_mm": rack * MM + 0.0 * delta_l,
        "steering_wheel_deg": rack / per_rad * DEG + 0.0 * delta_l,
        "road_wheel_angle_deg": 0.5 * (delta_l + delta_r) * DEG,
        "ackermann_percent": ackermann_percent(delta_l, delta_r, vehicle),
        "left": left,
        "right": right,
    }


def ackermann_percent(delta_left: np.ndarray, delta_right: np.ndarray, vehicle) -> np.ndarray:
    """Ackermann percentage from the two road-wheel angles (rad, positive left).

    ``100 (delta_inner - delta_outer) / (delta_inner - delta_outer_ideal)`` with the ideal
    outer angle ``atan(L / (L / tan(delta_inner) + t))`` (track t between the contact
    patches, wheelbase L). Below 0.5 deg of inner-wheel angle it is set to 0.
    """
    left_turn = 0.5 * (delta_left + delta_right) >= 0.0
    inner = np.where(left_turn, delta_left, -delta_right)
    outer = np.where(left_turn, delta_right, -delta_left)
    track, wheelbase = vehicle.front.track_m, vehicle.wheelbase_m
    safe = np.where(np.abs(inner) < 1e-9, 1e-9, inner)
    ideal = np.arctan(wheelbase / (wheelbase / np.tan(safe) + track))
    defined = np.abs(inner) > np.radians(0.5)
    denominator = np.where(defined, inner - ideal, 1.0)
    return np.where(defined, 100.0 * (inner - outer) / denominator, 0.0)


def roll_rates(vehicle, axle: str, corners=None, sweep=None) -> dict[str, float]:
    """Design-position rates of the axle in roll (central differences, per rad).

    Parameters
    ----------
    vehicle : Vehicle
    axle : {"front", "rear"}
    corners : dict, optional
        Ready :func:`axle_corners`.
    sweep : dict, optional
        A :func:`sweep_roll` whose last two roll angles are ``-ROLL_STEP_RAD`` and
        ``+ROLL_STEP_RAD`` (so that a caller's own sweep carries them: saves a solve).

    Returns
    -------
    dict
        ``spring_compression_left/right`` (m/rad), ``arb_twist`` (rad/rad),
        ``camber_left/right``, ``road_wheel_angle_left/right`` (rad/rad),
        ``roll_centre_lateral`` (m/rad).
    """
    h = ROLL_STEP_RAD
    if sweep is None:
        roll = sweep_roll(vehicle, axle, np.array([-h, h]), corners)
    elif np.allclose(sweep["roll_deg"][-2:], np.array([-h, h]) * DEG, rtol=0, atol=1e-12):
        roll = sweep
    else:
        raise ValueError("the sweep's last two roll angles must be -/+ ROLL_STEP_RAD")

    def rate(values) -> float:
        return float((values[-1] - values[-2]) / (2.0 * h))

    out = {"arb_twist": rate(roll["arb_twist_deg"]) / DEG}
    out["roll_centre_lateral"] = rate(roll["roll_centre_lateral_mm"]) / MM
    for side in ("left", "right"):
        corner = roll[side]
        out[f"spring_compression_{side}"] = rate(corner["spring_compression_mm"]) / MM
        out[f"camber_{side}"] = rate(corner["camber_deg"]) / DEG
        out[f"road_wheel_angle_{side}"] = rate(corner["road_wheel_angle_deg"]) / DEG
    return out


def roll_stiffness(vehicle, axle: str, corners=None, sweep=None) -> dict[str, float]:
    """Suspension roll stiffness of the axle at design, N m/rad (springs, bar, total).

    ``corners`` and ``sweep`` as :func:`roll_rates` takes them.
    """
    rates = roll_rates(vehicle, axle, corners, sweep)
    return _roll_stiffness_from_rates(vehicle, axle, rates)


def _roll_stiffness_from_rates(vehicle, axle: str, rates: dict[str, float]) -> dict[str, float]:
    """Roll stiffness, N m/rad, from the design-position :func:`roll_rates`."""
    k_spring = vehicle.setup.axle(axle).spring_rate_n_per_m
    springs = k_spring * sum(rates[f"spring_compression_{side}"] ** 2 for side in ("left", "right"))
    bar = vehicle.axle(axle).arb.torsional_rate_nm_per_rad * rates["arb_twist"] ** 2
    return {"springs": springs, "arb": bar, "total": springs + bar}


def steering_ratio(vehicle, corners=None) -> float:
    """Road-wheel angle / steering-wheel angle near centre (mean of both front wheels)."""
    corners = corners or axle_corners(vehicle, "front")
    h = RACK_STEP_M
    steer = sweep_steer_axle(vehicle, np.array([-h, h]), corners=corners)
    d_delta = np.radians(steer["road_wheel_angle_deg"][1] - steer["road_wheel_angle_deg"][0])
    per_rad = vehicle.steering.rack_travel_per_steering_wheel_m_per_rad
    return float(d_delta / (2.0 * h) * per_rad)


def axle_metrics(vehicle, axle: str) -> dict[str, float]:
    """Design-position metrics of an axle, under unit-bearing keys.

    The wheel metrics are those of the left corner (the right one mirrors it); then the
    axle's roll behaviour, rates and, at the front, the steering.

    Returns
    -------
    dict[str, float]
        ``camber_deg``, ``toe_deg``, ``caster_deg``, ``kpi_deg``, ``scrub_radius_mm``,
        ``mechanical_trail_mm``, ``spindle_length_mm``, ``roll_centre_height_mm``,
        ``half_track_change_mm`` and ``wheelbase_change_mm`` (0 at design),
        ``spring_motion_ratio``,
        ``arb_motion_ratio``, ``wheel_rate_n_per_m``, ``camber_gain_deg_per_mm``,
        ``bump_steer_deg_per_mm``, ``roll_camber_deg_per_deg``, ``roll_steer_deg_per_deg``,
        ``roll_centre_lateral_mm_per_deg``, ``spring_roll_stiffness_nm_per_deg``,
        ``arb_roll_stiffness_nm_per_deg``, ``roll_stiffness_nm_per_deg``,
        ``arb_rate_nm_per_rad``, ``tyre_rate_n_per_m``, ``ride_rate_n_per_m``,
        ``ride_frequency_hz``,
        ``track_mm``, ``camber_shim_mm``, ``tierod_length_change_mm``, anti-dive (front)
        or anti-squat and anti-lift (rear) percentages; at a steered axle
        ``steering_ratio`` and ``ackermann_percent``.
    """
    corners = axle_corners(vehicle, axle)
    left = corners["left"]
    design = left.solve(0.0)
    out = {key: float(design[key]) for key in WHEEL_KEYS if key != "spring_compression_mm"}
    for key in ("anti_dive_percent", "anti_squat_percent", "anti_lift_percent"):
        if key in design:
            out[key] = float(design[key])
    rates = roll_rates(vehicle, axle, corners)
    stiffness = _roll_stiffness_from_rates(vehicle, axle, rates)
    # Outer wheel of positive roll (a left turn) is the right one.
    out["roll_camber_deg_per_deg"] = rates["camber_right"]
    out["roll_steer_deg_per_deg"] = 0.5 * (
        rates["road_wheel_angle_left"] + rates["road_wheel_angle_right"]
    )
    out["roll_centre_lateral_mm_per_deg"] = rates["roll_centre_lateral"] * MM / DEG
    out["spring_roll_stiffness_nm_per_deg"] = stiffness["springs"] / DEG
    out["arb_roll_stiffness_nm_per_deg"] = stiffness["arb"] / DEG
    out["roll_stiffness_nm_per_deg"] = stiffness["total"] / DEG
    out["arb_rate_nm_per_rad"] = vehicle.axle(axle).arb.torsional_rate_nm_per_rad
    tyre_rate = tyre_vertical_stiffness(vehicle, axle)
    wheel_rate = out["wheel_rate_n_per_m"]
    out["tyre_rate_n_per_m"] = tyre_rate
    out["ride_rate_n_per_m"] = wheel_rate * tyre_rate / (wheel_rate + tyre_rate)
    sprung = sprung_corner_mass_kg(vehicle, axle)
    out["ride_frequency_hz"] = float(np.sqrt(out["ride_rate_n_per_m"] / sprung) / (2.0 * np.pi))
    right_patch = corners["right"].solve(0.0)["contact_patch_m"]
    out["track_mm"] = float((design["contact_patch_m"][1] - right_patch[1]) * MM)
    out["camber_shim_mm"] = left.geometry.camber_shim_m * MM
    out["tierod_length_change_mm"] = left.geometry.tierod_length_change_m * MM
    if vehicle.axle(axle).steered:
        out["steering_ratio"] = steering_ratio(vehicle, corners)
        angle = np.radians(ACKERMANN_STEERING_WHEEL_DEG)
        rack = angle * vehicle.steering.rack_travel_per_steering_wheel_m_per_rad
        out["ackermann_percent"] = float(
            sweep_steer_axle(vehicle, rack, corners=corners)["ackermann_percent"]
        )
    return out


def static_corner_load_n(vehicle, axle: str, gravity: float = G) -> float:
    """Static normal load of one wheel, N: half the axle's static load (``gravity`` m/s^2)."""
    return 0.5 * vehicle.static_axle_loads_n(gravity)[axle]


def sprung_corner_mass_kg(vehicle, axle: str, gravity: float = G) -> float:
    """Sprung mass carried by one corner at rest, kg."""
    load = static_corner_load_n(vehicle, axle, gravity)
    return load / gravity - vehicle.mass.unsprung_mass_per_corner_kg


def tyre_vertical_stiffness(vehicle, axle: str) -> float:
    """Vertical stiffness of the tyre at the axle's set-up pressure, N/m."""
    return float(vehicle.tyre.vertical_stiffness(vehicle.setup.axle(axle).tyre_pressure_pa))
