"""Starts for IPOPT: the car on the centreline at a speed trace, and where the trace comes from.

:func:`centreline_guess` turns a speed trace into states and controls on the centreline
(kinematic steer, rigid-body load transfer, slips from the axle forces). The trace
(:func:`guess_speed`) is a share of the quasi-static lap's speed, or, when the car has no
quasi-static lap (a car given as data), :func:`point_mass_lap`: a point mass on the
centreline with the tyre's friction coefficients at the static corner load (read from its
CasADi forces, so any :class:`~fsae_mbs.ocp.car.TyreForces` will do), its downforce and
drag at design ride heights, its drive-force table and its brakes. Corner speeds from the
lateral limit, then a forward pass under drive (friction ellipse) and a backward pass
under braking, twice round a closed lap. A previous solution on another grid starts a
solve as it is (:func:`interpolated_solution`). SI units; speeds along the centreline.
"""

from __future__ import annotations

from types import SimpleNamespace

import casadi as ca
import numpy as np

from fsae_mbs.ocp.model import CONTROL_NAMES, STATE_NAMES

#: Share of the tyre's peak friction the guess uses: it should start inside the limit
#: (measured on Catalunya's F1 at 500 points: 0.7 and 0.8 converged in 223 and 214 IPOPT
#: iterations, 0.9 and 1.0 in 433 and 431).
FRICTION_SHARE = 0.7

#: Share of a speed trace's speed (the quasi-static lap's by default) at which the initial
#: guess drives: inside the limit, as the point-mass guess. Measured on FSG and the
#: autocross, racing line and centreline, 1 m: 0.9 found 16.815, 20.249, 37.258 and
#: 45.462 s, the best optima known or within 0.05 % of them; the full speed found 16.856,
#: 20.249, 37.739 and 45.850 s, and 0.95 found 20.552 s on the FSG centreline.
GUESS_SPEED_SHARE = 0.9


def guess_speed(problem, initial_guess) -> np.ndarray:
    """Speed of the initial guess at the points of ``problem.grid``, m/s.

    Parameters
    ----------
    problem : MinimumLapTimeProblem
        Its car model, track and grid are used.
    initial_guess : LapResult, optional
        A speed trace, driven at :data:`GUESS_SPEED_SHARE` of its speed; default the
        quasi-static lap on the centreline (a car model without a vehicle: the
        point-mass lap, driven as it is).
    """
    share = GUESS_SPEED_SHARE
    if initial_guess is None and problem.car_model.vehicle is None:
        # inside the limit already (its own share of the friction)
        initial_guess, share = point_mass_lap(problem, problem.grid.s_m), 1.0
    elif initial_guess is None:
        initial_guess = quasi_static_lap(problem.car_model.vehicle, problem.track)
    s = np.asarray(initial_guess.s_m, dtype=float)
    v = np.asarray(initial_guess.speed_m_per_s, dtype=float)
    if problem.track.closed:
        period = problem.track.length_m
        return share * np.interp(problem.grid.s_m % period, s, v, period=period)
    return share * np.interp(problem.grid.s_m, s, v)


def quasi_static_lap(vehicle, track):
    """The quasi-static lap on the centreline (:func:`fsae_mbs.lapsim.simulate_lap`)."""
    from fsae_mbs.lapsim.lap import simulate_lap  # lazy: the lap simulation

    return simulate_lap(vehicle, track)


def interpolated_solution(result, s_m, track) -> tuple[np.ndarray, np.ndarray]:
    """States and controls (SI) of an :class:`~fsae_mbs.ocp.result.OcpResult` of another
    grid or scheme at the arc lengths ``s_m`` (m) of ``track``."""

    def along(values):
        if track.closed:
            return np.interp(s_m, result.s_m, values, period=track.length_m)
        return np.interp(s_m, result.s_m, values)

    states = np.vstack([along(result.states[name]) for name in STATE_NAMES])
    controls = np.vstack([along(result.controls[name]) for name in CONTROL_NAMES])
    return states, controls


def centreline_guess(car, track, s_m, speed, aero_map) -> tuple[np.ndarray, np.ndarray]:
    """States and controls on the centreline at the given speed trace (SI).

    Kinematic steer, yaw rate ``v kappa``, longitudinal force from ``v dv/ds`` plus drag,
    normal loads from rigid-body load transfer with the aero map at design ride heights.
    """
    s = np.asarray(s_m, dtype=float)
    v = np.maximum(np.asarray(speed, dtype=float), 1.0)
    kappa = track.curvature_at(s)
    dv_ds = _speed_slope(s, v, track)
    ax, ay = v * dv_ds, v**2 * kappa
    cl_f, cl_r, cd = aero_map.coefficients(0.0, 0.0)
    q = 0.5 * car.air_density_kg_per_m3 * v**2
    m, g, h = car.mass_kg, car.gravity_m_per_s2, car.cg_height_m
    wheelbase = car.x_front_m - car.x_rear_m
    fx = m * ax + q * cd
    front_axle = (m * g * -car.x_rear_m - m * ax * h) / wheelbase + q * cl_f
    rear_axle = (m * g * car.x_front_m + m * ax * h) / wheelbase + q * cl_r
    lateral = m * ay * h / (car.half_track_front_m + car.half_track_rear_m)
    share = 0.5
    loads = [
        front_axle / 2 - share * lateral,
        front_axle / 2 + share * lateral,
        rear_axle / 2 - (1 - share) * lateral,
        rear_axle / 2 + (1 - share) * lateral,
    ]
    loads = [np.maximum(load, 100.0) for load in loads]
    # slip from force over the axle's slip stiffness (about 50 x its load for FSAE slicks)
    kappa_f = np.clip(
        np.minimum(fx, 0.0) * car.brake_balance_front / (50.0 * front_axle), -0.1, 0.0
    )
    rear_force = np.maximum(fx, 0.0) + np.minimum(fx, 0.0) * (1 - car.brake_balance_front)
    kappa_r = np.clip(rear_force / (50.0 * rear_axle), -0.1, 0.1)
    states = np.vstack([np.zeros_like(s), np.zeros_like(s), v, np.zeros_like(s), v * kappa])
    controls = np.vstack([wheelbase * kappa, fx, kappa_f, kappa_r, *loads])
    return states, controls


def _speed_slope(s, v, track) -> np.ndarray:
    """dv/ds of a speed trace (central differences, around the loop when closed), 1/s."""
    if np.size(s) < 2:
        return np.zeros(np.shape(v))
    if not track.closed:
        return np.gradient(v, s)
    ahead, behind = np.roll(s, -1), np.roll(s, 1)
    ahead[-1] += track.length_m
    behind[0] -= track.length_m
    return (np.roll(v, -1) - np.roll(v, 1)) / (ahead - behind)


def tyre_friction(tyre, car, fz_n: float) -> tuple[float, float]:
    """Peak longitudinal and lateral friction coefficients of ``tyre`` at load ``fz_n``, -."""
    kappa, alpha = ca.SX.sym("kappa"), ca.SX.sym("alpha")
    fx, fy = tyre.forces(fz_n, kappa, alpha, 0.0, 20.0, car.pressure_front_pa)
    forces = ca.Function("forces", [kappa, alpha], [fx, fy])
    slips = np.linspace(0.0, 0.3, 301)
    fx_pure = np.array(forces(slips.reshape(1, -1), np.zeros((1, slips.size)))[0]).ravel()
    fy_pure = np.array(forces(np.zeros((1, slips.size)), slips.reshape(1, -1))[1]).ravel()
    return float(np.max(np.abs(fx_pure))) / fz_n, float(np.max(np.abs(fy_pure))) / fz_n


def point_mass_lap(problem, s_m) -> SimpleNamespace:
    """Point-mass lap on the centreline of ``problem.track`` at the points ``s_m``.

    Parameters
    ----------
    problem : MinimumLapTimeProblem
        Its car, road tyre, aero map, track and speed bounds are used.
    s_m : ndarray
        Arc lengths, m.

    Returns
    -------
    namespace
        ``s_m`` and ``speed_m_per_s`` (m/s), as a lap result.
    """
    car, track = problem.car, problem.track
    s = np.asarray(s_m, dtype=float)
    m, g = car.mass_kg, car.gravity_m_per_s2
    mu_x, mu_y = (FRICTION_SHARE * mu for mu in tyre_friction(problem.tyre, car, m * g / 4.0))
    cl_f, cl_r, cd = (float(c) for c in problem.aero_map.coefficients(0.0, 0.0))
    half_rho = 0.5 * car.air_density_kg_per_m3
    v_low, v_high = problem.speed_range_m_per_s
    curvature = np.abs(track.curvature_at(s))
    # lateral limit: m v^2 k = mu_y (m g + q ClA)
    spare = m * curvature - mu_y * half_rho * (cl_f + cl_r)
    with np.errstate(divide="ignore", invalid="ignore"):
        corner = np.where(spare > 0.0, np.sqrt(mu_y * m * g / spare), v_high)
    v = np.clip(corner, v_low, v_high)
    loop = track.length_m if track.closed else None
    for _ in range(2 if track.closed else 1):
        v = _pass(s, v, corner, curvature, (mu_x, mu_y), car, (cl_f + cl_r, cd), loop, +1)
        v = _pass(s, v, corner, curvature, (mu_x, mu_y), car, (cl_f + cl_r, cd), loop, -1)
    return SimpleNamespace(s_m=s, speed_m_per_s=np.clip(v, v_low, v_high))


def _pass(s, v, corner, curvature, mu, car, aero, loop, direction):
    """One forward (+1, drive) or backward (-1, brake) pass; wraps round a loop of length
    ``loop`` (None: an open track)."""
    mu_x, mu_y = mu
    m, g = car.mass_kg, car.gravity_m_per_s2
    cl, cd = aero
    half_rho = 0.5 * car.air_density_kg_per_m3
    n = s.size
    order = range(n) if direction > 0 else range(n - 1, -1, -1)
    v = v.copy()
    order = list(order)
    previous = order[-1] if loop is not None else None
    for i in order:
        if previous is not None:
            ds = abs(s[i] - s[previous]) if loop is None else (s[i] - s[previous]) % loop
            ds = min(ds, loop - ds) if loop is not None else ds
            speed = v[previous]
            q = half_rho * speed**2
            grip = mu_x * (m * g + q * cl)
            used = min(1.0, (m * speed**2 * curvature[previous]) / (mu_y * (m * g + q * cl)))
            force = grip * np.sqrt(max(0.0, 1.0 - used**2))
            if direction > 0:
                limit = np.interp(speed, car.drive_speeds_m_per_s, car.drive_forces_n)
                force = min(force, limit)
                accel = (force - q * cd) / m
            else:
                accel = (min(force, car.max_brake_force_n) + q * cd) / m
            reach = np.sqrt(max(speed**2 + 2.0 * accel * ds, 0.0))
            v[i] = min(v[i], corner[i], reach)
        previous = i
    return v
