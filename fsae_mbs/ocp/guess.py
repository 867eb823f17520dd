"""A start for IPOPT when the car has no quasi-static lap: a point-mass lap of its own data.

The car is a point mass on the centreline with the tyre's friction coefficients at the
static corner load (read from its CasADi forces, so any
:class:`~fsae_mbs.ocp.car.TyreForces` will do), its downforce and drag at design ride
heights, its drive-force table and its brakes. Corner speeds from the lateral limit, then
a forward pass under drive (friction ellipse) and a backward pass under braking, twice
round a closed lap. SI units; the speed it returns is along the centreline.
"""

from __future__ import annotations

from types import SimpleNamespace

import casadi as ca
import numpy as np

#: Share of the tyre's peak friction the guess uses: it should start inside the limit
#: (measured on Catalunya's F1 at 500 points: 0.7 and 0.8 converged in 223 and 214 IPOPT
#: iterations, 0.9 and 1.0 in 433 and 431).
FRICTION_SHARE = 0.7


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
