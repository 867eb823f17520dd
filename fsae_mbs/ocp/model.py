"""The equations of the minimum-lap-time problem: a curvilinear double-track model in CasADi.

Frames: the vehicle frame is ISO 8855 (x forward, y left, z up) with its origin at the
centre of mass; the track frame is the curvilinear one of the centreline: arc length
``s``, lateral offset ``n`` (positive left) and heading ``xi`` of the car relative to the
centreline tangent (positive anticlockwise). Curvature positive for left-hand bends.
Tyres work in ISO-W wheel axes (the car model's :class:`~fsae_mbs.ocp.car.TyreForces`). SI
throughout. The car's numbers, tyre, meta-models and aero map come from :mod:`fsae_mbs.ocp.car`.

States ``x = (n, xi, vx, vy, r)``: offset (m), relative heading (rad), body-frame
longitudinal and lateral speed (m/s), yaw rate (rad/s).

Controls ``u = (delta, fx, kappa_f, kappa_r, fz_fl, fz_fr, fz_rl, fz_rr)``: front
road-wheel steer (rad, parallel steer), the total longitudinal force command (N; positive
is drive on the rear axle, negative is braking split by the brake balance), the slip
ratio of each axle (both wheels of an axle at one slip: a spool-like axle), and the four
normal loads (N), tied to the motion by path equalities.

Parameters ``p = (dh_f, dh_r, dk_f, dk_r)``: static ride-height offsets (m) and spring
(or heave-spring) stiffness offsets (N/m) of the front and rear axle.

Path equalities (each is zero on a solution):

1. front axle ``Fx_fl + Fx_fr = -bb F_brake - m_front dvx/dt`` (the tyre forces meet the
   brake torque less what spins the wheels up or down: quasi-static wheels with their
   spin inertia as an equivalent mass ``m_front``);
2. rear axle ``Fx_rl + Fx_rr = F_drive - (1 - bb) F_brake - m_driven dvx/dt`` (rear
   wheels plus the engine through the gear engaged);
3. vertical ``sum Fz = m g + downforce_f + downforce_r``;
4. pitch about the centre of mass (quasi-static, drag at the centre of mass, downforce at
   the axles, tyre forces at the ground);
5. roll about the centre of mass;
6. roll of the front axle equals roll of the rear axle (meta-models): this distributes the
   lateral load transfer between the axles as the suspension does.

``F_drive = (fx + |fx|_eps) / 2`` and ``F_brake = F_drive - fx`` with the smooth
``|fx|_eps = sqrt(fx^2 + eps^2)``, eps = the car model's ``drive_split_smoothing_n``.

Path inequalities (each <= 0): drive force within the full-throttle force of the
powertrain at the current speed (the lap room's drive model: engine map, gear by the
upshift rule, driveline efficiency), the front and rear aero-surface clearances at or
above the aero map's minimum, and every tyre's slip angle within ``max_slip_angle_rad``
(default 0.25 rad, about twice the reference tyre's peak slip: inactive at the optimum on
FSG, whose slip angles stay below 9 deg, but it keeps IPOPT's iterates off the flat far
side of the curve: 65 iterations instead of 113 without it).

Camber and roll centres (a car model with ``car.axle_geometry``, the FSAE car by
default): each wheel's camber is the static camber plus the change with its travel
(``(axle load - static) / (2 wheel rate)``) and with the axle's roll (the meta-model's),
through the quasi-static lap's kinematic curves; the roll-centre share of each axle's
lateral transfer, ``m_axle (vx r) h_rc / t`` (the kinematic lateral acceleration ``vx r``,
the steady-state one), goes through the links: the meta-model's roll sees the rest. Both
as the quasi-static lap (:mod:`fsae_mbs.lapsim.car`). A car without it (the published F1
case) keeps its static camber and sends the whole transfer through the meta-model, as in
the published method.

Not modelled (simplifications of this reduced model): tyre aligning moments in the yaw
balance; wheel lift
(normal loads stay >= FZMIN); the limited-slip differential's bias limit (both rear wheels
at one slip ratio); gear-shift torque cuts; tyre relaxation; track banking and grade.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from fsae_mbs.ocp.car import CORNER_KEYS, DoubleTrackCar

STATE_NAMES = ("n", "xi", "vx", "vy", "r")
CONTROL_NAMES = ("delta", "fx", "kappa_f", "kappa_r", "fz_fl", "fz_fr", "fz_rl", "fz_rr")
PARAMETER_NAMES = ("dh_f", "dh_r", "dk_f", "dk_r")
EQUALITY_NAMES = ("fx_front", "fx_rear", "vertical", "pitch", "roll", "roll_equal")
INEQUALITY_NAMES = (
    "drive_envelope",
    "clearance_front",
    "clearance_rear",
    *(f"slip_angle_{code}" for code in ("fl", "fr", "rl", "rr")),
)

#: Typical magnitudes: the NLP works in these units (scaled variables near 1).
STATE_SCALE = np.array([1.0, 0.1, 10.0, 1.0, 1.0])
CONTROL_SCALE = np.array([0.1, 1000.0, 0.1, 0.1, 1000.0, 1000.0, 1000.0, 1000.0])
PARAMETER_SCALE = np.array([0.01, 0.01, 1.0e4, 1.0e4])
EQUALITY_SCALE = np.array([1000.0, 1000.0, 1000.0, 1000.0, 1000.0, math.radians(1.0)])
INEQUALITY_SCALE = np.array([1000.0, 0.01, 0.01, 1.0, 1.0, 1.0, 1.0])


@dataclass(frozen=True)
class ModelFunctions:
    """CasADi functions of one point of the track (SX, for ``map`` over the grid).

    Attributes
    ----------
    node : casadi.Function
        ``(x, u, p, curvature) -> (dx_ds, dt_ds, g_eq, g_in)`` in physical units:
        derivatives along arc length, the time per metre (s/m), scaled path equalities
        and scaled inequalities (each <= 0).
    channels : casadi.Function
        ``(x, u, p, curvature) -> (ch)``: the diagnostic channels of :data:`CHANNEL_NAMES`.
    """

    node: ca.Function
    channels: ca.Function


CHANNEL_NAMES = (
    *(f"fx_{c}" for c in CORNER_KEYS),
    *(f"fy_{c}" for c in CORNER_KEYS),
    *(f"alpha_{c}" for c in CORNER_KEYS),
    *(f"inclination_{c}" for c in CORNER_KEYS),
    "ax",
    "ay",
    "speed",
    "side_slip",
    "downforce_front",
    "downforce_rear",
    "drag",
    "ride_height_front",
    "ride_height_rear",
    "roll_front",
    "roll_rear",
    "drive_force",
    "brake_force",
    "drive_limit",
)


def build_model(
    car: DoubleTrackCar, tyre, metamodels: dict, aero_map, max_slip_angle_rad: float = 0.25
) -> ModelFunctions:
    """Build the model functions of the OCP.

    Parameters
    ----------
    car : DoubleTrackCar
    tyre : TyreForces
        The tyre's CasADi forces (:class:`~fsae_mbs.ocp.car.TyreForces`), road friction
        already applied.
    metamodels : dict
        ``{"front": ..., "rear": ...}``: ride height and roll of each axle
        (:class:`~fsae_mbs.ocp.metamodel.AxleMetaModel`).
    aero_map : AeroMap
        Or any object with its ``coefficients`` and ``minimum_drop_*_m``.
    max_slip_angle_rad : float
        Bound of every tyre's slip angle, rad (see the module doc).
    """
    x = ca.SX.sym("x", len(STATE_NAMES))
    u = ca.SX.sym("u", len(CONTROL_NAMES))
    p = ca.SX.sym("p", len(PARAMETER_NAMES))
    curvature = ca.SX.sym("curvature")
    out = _equations(car, tyre, metamodels, aero_map, x, u, p, curvature, max_slip_angle_rad)
    args = [x, u, p, curvature]
    names = ["x", "u", "p", "curvature"]
    node = ca.Function(
        "ocp_node",
        args,
        [out["dx_ds"], out["dt_ds"], out["g_eq"], out["g_in"]],
        names,
        ["dx_ds", "dt_ds", "g_eq", "g_in"],
    )
    channels = ca.Function(
        "ocp_channels", args, [ca.vertcat(*(out[k] for k in CHANNEL_NAMES))], names, ["ch"]
    )
    return ModelFunctions(node, channels)


def _equations(
    car: DoubleTrackCar, tyre, metamodels, aero_map, x, u, p, curvature, max_alpha
) -> dict:
    n, xi, vx, vy, r = ca.vertsplit(x)
    delta, fx_cmd, kappa_f, kappa_r, *fz_list = ca.vertsplit(u)
    dh_f, dh_r, dk_f, dk_r = ca.vertsplit(p)
    fz = dict(zip(CORNER_KEYS, fz_list, strict=True))
    m, g, h = car.mass_kg, car.gravity_m_per_s2, car.cg_height_m
    out: dict = {}

    # suspension meta-models: ride heights (change from design) and axle roll; with the
    # axle geometry, the roll-centre share of the lateral transfer (at the kinematic
    # lateral acceleration vx r) goes through the links, not the springs
    heights, rolls = {}, {}
    geometry = car.axle_geometry
    for axle, code, dk, dh in (("front", "f", dk_f, dh_f), ("rear", "r", dk_r, dh_r)):
        meta = metamodels[axle]
        k = meta.baseline_stiffness_n_per_m + dk
        left, right = fz[code + "l"], fz[code + "r"]
        heights[axle] = meta.ride_height(left, right, k) - _static_ride_height(car, meta, axle) + dh
        if geometry is not None:
            links = geometry[axle].geometric_transfer_n(vx * r)
            left, right = left + links, right - links
        rolls[axle] = meta.roll(left, right, k)

    # aerodynamics: downforce at the axles, drag at the centre of mass
    speed_sq = vx**2 + vy**2
    speed = ca.sqrt(speed_sq)
    side_slip = ca.atan2(vy, vx)
    cl_f, cl_r, cd = aero_map.coefficients(
        heights["front"], heights["rear"], side_slip, delta, rolls["front"]
    )
    q = 0.5 * car.air_density_kg_per_m3 * speed_sq
    down_f, down_r, drag = q * cl_f, q * cl_r, q * cd

    # driveline split and tyre forces (wheel axes), rotated into the vehicle frame
    smooth_abs = ca.sqrt(fx_cmd**2 + car.drive_split_smoothing_n**2)
    f_drive = 0.5 * (fx_cmd + smooth_abs)
    f_brake = f_drive - fx_cmd
    bb = car.brake_balance_front
    body_fx, body_fy, yaw_moment, wheel_fx = {}, {}, 0.0, {}
    for code in CORNER_KEYS:
        front = code[0] == "f"
        xi_pos, yi_pos = car.corner_position(code)
        toe = car.toe_rad[code] * (-1.0 if code[1] == "l" else 1.0)
        steer = (delta if front else 0.0) + toe
        u_c, v_c = vx - r * yi_pos, vy + r * xi_pos
        u_w = u_c * ca.cos(steer) + v_c * ca.sin(steer)
        v_w = -u_c * ca.sin(steer) + v_c * ca.cos(steer)
        alpha = ca.atan2(v_w, u_w)
        inclination = car.inclination_rad[code]
        if geometry is not None:
            axle = "front" if front else "rear"
            side = "left" if code[1] == "l" else "right"
            change = geometry[axle].camber_change(
                side, fz[code[0] + "l"] + fz[code[0] + "r"], rolls[axle]
            )
            inclination = inclination + (change if side == "right" else -change)
        out[f"inclination_{code}"] = inclination
        fxw, fyw = tyre.forces(
            fz[code],
            kappa_f if front else kappa_r,
            alpha,
            inclination,
            u_w,
            car.pressure_front_pa if front else car.pressure_rear_pa,
        )
        wheel_fx[code] = fxw
        body_fx[code] = fxw * ca.cos(steer) - fyw * ca.sin(steer)
        body_fy[code] = fxw * ca.sin(steer) + fyw * ca.cos(steer)
        yaw_moment = yaw_moment + xi_pos * body_fy[code] - yi_pos * body_fx[code]
        out[f"fx_{code}"], out[f"fy_{code}"], out[f"alpha_{code}"] = fxw, fyw, alpha

    total_fz = sum(fz.values())
    rolling = car.rolling_resistance * total_fz
    ground_fx = sum(body_fx.values()) - rolling
    ground_fy = sum(body_fy.values())
    ax = (ground_fx - drag * vx / speed) / m
    ay = (ground_fy - drag * vy / speed) / m
    vx_dot = ax + vy * r
    # the spinning parts take part of the wheel torques: m_rot * (wheel acceleration ~ vx_dot)
    spin_front = _speed_table(car, "rotating_front", car.rotating_front_kg)(vx) * vx_dot
    spin_driven = _speed_table(car, "rotating_driven", car.rotating_driven_kg)(vx) * vx_dot
    vy_dot = ay - vx * r
    r_dot = yaw_moment / car.yaw_inertia_kg_m2

    # curvilinear kinematics, time -> arc length
    s_dot = (vx * ca.cos(xi) - vy * ca.sin(xi)) / (1.0 - n * curvature)
    dt_ds = 1.0 / s_dot
    n_dot = vx * ca.sin(xi) + vy * ca.cos(xi)
    xi_dot = r - curvature * s_dot
    out["dx_ds"] = ca.vertcat(n_dot, xi_dot, vx_dot, vy_dot, r_dot) * dt_ds
    out["dt_ds"] = dt_ds

    pitch = (
        -h * ground_fx
        - sum(car.corner_position(c)[0] * fz[c] for c in CORNER_KEYS)
        + car.x_front_m * down_f
        + car.x_rear_m * down_r
    )
    roll = sum(car.corner_position(c)[1] * fz[c] for c in CORNER_KEYS) + h * ground_fy
    equalities = ca.vertcat(
        wheel_fx["fl"] + wheel_fx["fr"] + bb * f_brake + spin_front,
        wheel_fx["rl"] + wheel_fx["rr"] - f_drive + (1.0 - bb) * f_brake + spin_driven,
        total_fz - m * g - down_f - down_r,
        pitch,
        roll,
        rolls["front"] - rolls["rear"],
    )
    out["g_eq"] = equalities / EQUALITY_SCALE
    drive_limit = _speed_table(car, "drive_limit", car.drive_forces_n)(vx)
    inequalities = ca.vertcat(
        fx_cmd - drive_limit,
        -aero_map.minimum_drop_front_m - heights["front"],
        -aero_map.minimum_drop_rear_m - heights["rear"],
        *((out[f"alpha_{code}"] / max_alpha) ** 2 - 1.0 for code in CORNER_KEYS),
    )
    out["g_in"] = inequalities / INEQUALITY_SCALE
    out.update(
        ax=ax,
        ay=ay,
        speed=speed,
        side_slip=side_slip,
        downforce_front=down_f,
        downforce_rear=down_r,
        drag=drag,
        ride_height_front=heights["front"],
        ride_height_rear=heights["rear"],
        roll_front=rolls["front"],
        roll_rear=rolls["rear"],
        drive_force=f_drive,
        brake_force=f_brake,
        drive_limit=drive_limit,
    )
    return out


def _static_ride_height(car: DoubleTrackCar, meta, axle: str) -> float:
    """Meta-model ride height at the static corner loads and baseline stiffness, m."""
    share = -car.x_rear_m if axle == "front" else car.x_front_m
    corner = 0.5 * car.mass_kg * car.gravity_m_per_s2 * share / (car.x_front_m - car.x_rear_m)
    return float(meta.ride_height(corner, corner, meta.baseline_stiffness_n_per_m))


def _speed_table(car: DoubleTrackCar, name: str, values: np.ndarray) -> ca.Function:
    """Cubic B-spline of a table over ``car.drive_speeds_m_per_s``."""
    return ca.interpolant(name, "bspline", [car.drive_speeds_m_per_s.tolist()], values.tolist())
