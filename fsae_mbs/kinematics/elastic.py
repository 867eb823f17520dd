"""Quasi-static elastic model of one axle: normal loads -> ride height and roll.

Frame: the chassis frame (ISO 8855 vehicle axes at design: x forward, y left, z up, m);
ride height and roll are of the chassis relative to the level road.

Model, for the two wheels of an axle carrying normal loads ``Fz_l``, ``Fz_r`` (N, tyre
plus unsprung weight included):

- Each corner's kinematics (from :class:`~fsae_mbs.kinematics.CornerKinematics`, tabulated
  over wheel travel ``z`` and interpolated by cubic splines): coil-over compression
  ``s(z)``, anti-roll lever angle ``lambda(z)``, wheel-centre position and spin axis.
- Elastic energy ``V = sum_i (F0 s_i + k s_i^2 / 2 + end stops) + k_bar theta^2 / 2
  + k_heave s_h^2 / 2`` with the bar twist ``theta = (lambda_l + lambda_r) / 2``, the heave
  (third) spring deflection ``s_h = (s_l + s_r) / 2`` and the coil preload ``F0`` that
  holds the static load at design: ``F0 s'(0) = Fz_static - m_unsprung g``. The end stops
  are linear beyond their clearances (damper travel from design, ``vehicle.<axle>.
  end_stops``). Equilibrium: ``dV/dz_i = (Fz_i - m_u g) n . dW_i/dz_i`` (the load along
  the road normal ``n`` through the wheel's motion), found for all samples at once by
  Newton with a line search on the energy and steps of at most 5 mm, so that it follows
  the loading path from design to the first equilibrium (as the car would settle).
- The tables span the wheel travel over which the linkage assembles, cut where the
  coil-over motion ratio falls below a quarter of its design value (the rocker going over
  centre: past that the wheel carries no more load). Loads that would need more travel
  raise :class:`~fsae_mbs.errors.InputError` naming the side.
- Tyres: radial deflection from the PAC2002 vertical model at the set-up pressure
  (``Pac2002Tyre.deflection``), measured from the static load, so the loaded radius is the
  design one at the static load; the wheel centre stands ``R sqrt(1 - (n.s)^2)`` above the
  road (a cambered disc).
- The chassis pose (heave and roll) follows from the two wheel-centre heights. Ride height
  is that of the ``ride_height`` points (mean of left and right) above the road.

Roll is ISO 8855: positive rolls the right side down (more load on the right gives
positive roll). At the static corner loads (``vehicle.static_axle_loads_n()[axle] / 2``
each) the model returns the design ride height and zero roll exactly.

Not modelled: tyre lateral forces and the jacking they cause, chassis and link compliance,
the change of the load's lever arm with lateral contact-patch movement beyond the term
above.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from fsae_mbs.errors import AssemblyError, InputError, SimulationError
from fsae_mbs.kinematics.axle import axle_corners, static_corner_load_n
from fsae_mbs.kinematics.corner import CornerKinematics
from fsae_mbs.units import G

MIN_TRAVEL_M, MAX_TRAVEL_M = 0.02, 0.15  #: bounds of each end of the spline table, m
REACH_MARGIN_M = 0.002  #: kept clear of the travel where the linkage stops assembling
MIN_MOTION_RATIO_SHARE = 0.25  #: the table ends where the motion ratio falls below this
MAX_STEP_M = 0.005  #: trust region of the equilibrium Newton: follows the loading path
TABLE_POINTS = 201
NEWTON_TOLERANCE_N = 1e-7
MAX_ITERATIONS = 100

_MODELS: dict[tuple[int, str], tuple[weakref.ref, AxleElasticModel]] = {}


@dataclass(frozen=True)
class _CornerTable:
    """Splines of one corner's kinematics over wheel travel (m)."""

    spring: CubicSpline  # coil-over compression, m
    lever: CubicSpline  # anti-roll lever angle about the bar axis, rad
    centre_y: CubicSpline  # wheel centre y, m
    centre_z: CubicSpline  # wheel centre z, m
    spin_y: CubicSpline
    spin_z: CubicSpline
    travel_range_m: tuple[float, float]  # (rebound end < 0, bump end > 0)


def _assembles(corner: CornerKinematics, travel: float) -> bool:
    try:
        corner.sweep_bump(np.array([travel]))
    except AssemblyError:
        return False
    return True


def _reach(corner: CornerKinematics, direction: float) -> float:
    """Largest wheel travel (m, magnitude) in ``direction`` (+1 bump, -1 rebound) at which
    the corner still assembles (bisection to 1 mm, at most :data:`MAX_TRAVEL_M`), less a
    margin."""
    low, high = MIN_TRAVEL_M, MAX_TRAVEL_M
    if not _assembles(corner, direction * low):
        raise AssemblyError(
            f"the {corner.axle} {corner.side} corner does not assemble at "
            f"{direction * low * 1e3:+.0f} mm of wheel travel"
        )
    if _assembles(corner, direction * high):
        return high
    while high - low > 1e-3:
        middle = 0.5 * (low + high)
        low, high = (middle, high) if _assembles(corner, direction * middle) else (low, middle)
    return low - REACH_MARGIN_M


def _corner_table(corner: CornerKinematics) -> _CornerTable:
    """Splines over the travel the linkage reaches, cut where it goes over centre (the
    coil-over motion ratio falling below :data:`MIN_MOTION_RATIO_SHARE` of its design
    value: past that the wheel can carry no more load)."""
    rebound, bump = _reach(corner, -1.0), _reach(corner, 1.0)
    travel = np.linspace(-rebound, bump, TABLE_POINTS)
    sweep = corner.sweep_bump(travel)
    ratio = sweep["spring_motion_ratio"]
    design_ratio = float(corner.solve(0.0)["spring_motion_ratio"])
    weak = np.abs(ratio) < MIN_MOTION_RATIO_SHARE * abs(design_ratio)
    centre_index = TABLE_POINTS // 2
    above, below = np.flatnonzero(weak & (travel > 0.0)), np.flatnonzero(weak & (travel < 0.0))
    if above.size or below.size:
        first = below[-1] + 1 if below.size else 0
        last = above[0] - 1 if above.size else TABLE_POINTS - 1
        if not first < centre_index < last:
            raise AssemblyError(
                f"the {corner.axle} {corner.side} coil-over motion ratio collapses near design"
            )
        travel = np.linspace(travel[first], travel[last], TABLE_POINTS)
        sweep = corner.sweep_bump(travel)
    centre, spin = sweep["wheel_center_m"], sweep["spin_axis"]
    return _CornerTable(
        spring=CubicSpline(travel, sweep["spring_compression_mm"] * 1e-3),
        lever=CubicSpline(travel, sweep["_lever_angle"]),
        centre_y=CubicSpline(travel, centre[:, 1]),
        centre_z=CubicSpline(travel, centre[:, 2]),
        spin_y=CubicSpline(travel, spin[:, 1]),
        spin_z=CubicSpline(travel, spin[:, 2]),
        travel_range_m=(float(travel[0]), float(travel[-1])),
    )


class AxleElasticModel:
    """The elastic model of one axle, built once and evaluated for many load cases.

    Parameters
    ----------
    vehicle : Vehicle
    axle : {"front", "rear"}
    """

    def __init__(self, vehicle, axle: str):
        self.vehicle, self.axle = vehicle, axle
        corners = axle_corners(vehicle, axle)
        self.tables = {side: _corner_table(corner) for side, corner in corners.items()}
        geometry = corners["left"].geometry
        self.loaded_radius_m = geometry.loaded_radius_m
        suspension, settings = vehicle.axle(axle), vehicle.setup.axle(axle)
        self.spring_rate_n_per_m = settings.spring_rate_n_per_m
        self.heave_rate_n_per_m = suspension.heave_spring_rate_n_per_m
        self.bar_rate_nm_per_rad = suspension.arb.torsional_rate_nm_per_rad
        self.stops = suspension.end_stops
        self.pressure_pa = settings.tyre_pressure_pa
        self.tyre = vehicle.tyre
        self.unsprung_weight_n = vehicle.mass.unsprung_mass_per_corner_kg * G
        self.static_load_n = static_corner_load_n(vehicle, axle, G)
        sprung_static = self.static_load_n - self.unsprung_weight_n
        self.preload_n = {
            side: sprung_static / float(table.spring(0.0, 1)) for side, table in self.tables.items()
        }
        ride = suspension.hardpoints["ride_height"]
        self.ride_height_point_z = float(ride.position[2])
        self.static_deflection_m = float(self.tyre.deflection(self.static_load_n, self.pressure_pa))

    # -- public -------------------------------------------------------------------------
    def solve(self, fz_left_n, fz_right_n, spring_rate_n_per_m=None, heave_rate_n_per_m=None):
        """Equilibrium for load cases (all arguments broadcast).

        Parameters
        ----------
        fz_left_n, fz_right_n : float or array
            Normal loads of the wheels, N (unsprung weight included).
        spring_rate_n_per_m, heave_rate_n_per_m : float or array, optional
            Coil and heave spring rates, N/m; default the set-up's and the vehicle's.

        Returns
        -------
        dict
            ``ride_height_m``, ``roll_rad`` and per side ``travel_<side>_m``,
            ``spring_compression_<side>_m``; ``arb_twist_rad``. Arrays of the broadcast
            shape.
        """
        fl, fr, k, kh = np.broadcast_arrays(
            np.asarray(fz_left_n, dtype=float),
            np.asarray(fz_right_n, dtype=float),
            np.asarray(
                self.spring_rate_n_per_m if spring_rate_n_per_m is None else spring_rate_n_per_m,
                dtype=float,
            ),
            np.asarray(
                self.heave_rate_n_per_m if heave_rate_n_per_m is None else heave_rate_n_per_m,
                dtype=float,
            ),
        )
        shape = fl.shape
        fl, fr, k, kh = (a.ravel().copy() for a in (fl, fr, k, kh))
        _check_loads(fl, fr, k, kh)
        load = {"left": fl - self.unsprung_weight_n, "right": fr - self.unsprung_weight_n}
        roll = np.zeros_like(fl)
        z = {"left": np.zeros_like(fl), "right": np.zeros_like(fl)}
        for _ in range(8):
            factor = {side: self._normal_factor(side, z[side], roll) for side in z}
            z = self._equilibrium({side: load[side] * factor[side] for side in z}, k, kh, z)
            heave, new_roll = self._pose(z, {"left": fl, "right": fr}, roll)
            change = np.max(np.abs(new_roll - roll))
            roll = new_roll
            if change < 1e-13:
                break
        else:
            if change > 1e-9:
                raise AssemblyError(
                    f"{self.axle} axle: roll did not settle (last change {change:.1e} rad)"
                )
        ride = heave + np.cos(roll) * self.ride_height_point_z
        out = {
            "ride_height_m": ride,
            "roll_rad": roll,
            "arb_twist_rad": 0.5 * (self.tables["left"].lever(z["left"])
                                    + self.tables["right"].lever(z["right"])),
        }  # fmt: skip
        for side in z:
            out[f"travel_{side}_m"] = z[side]
            out[f"spring_compression_{side}_m"] = self.tables[side].spring(z[side])
        return {key: value.reshape(shape) for key, value in out.items()}

    # -- internals ------------------------------------------------------------------------
    def _normal_factor(self, side, z, roll):
        """n . dW/dz: the share of the wheel's travel along the road normal."""
        table = self.tables[side]
        return np.sin(roll) * table.centre_y(z, 1) + np.cos(roll) * table.centre_z(z, 1)

    def _stop_force(self, s):
        """End-stop force (compression positive) and its rate at compression ``s``, m."""
        st = self.stops
        bump = s - st.bump_clearance_m
        rebound = s + st.rebound_clearance_m
        force = np.where(bump > 0.0, st.bump_rate_n_per_m * bump, 0.0) + np.where(
            rebound < 0.0, st.rebound_rate_n_per_m * rebound, 0.0
        )
        rate = np.where(bump > 0.0, st.bump_rate_n_per_m, 0.0) + np.where(
            rebound < 0.0, st.rebound_rate_n_per_m, 0.0
        )
        return force, rate

    def _equilibrium(self, load, k, kh, z):
        """Minimise ``V(z) - sum load_i z_i`` over the wheel travels (vectorised Newton
        with a backtracking line search on the energy, kept inside the spline tables)."""
        sides = ("left", "right")
        low = np.array([self.tables[side].travel_range_m[0] for side in sides])[:, None]
        high = np.array([self.tables[side].travel_range_m[1] for side in sides])[:, None]
        w = np.stack([load[side] for side in sides])
        x = np.stack([z[side] for side in sides])
        for _ in range(MAX_ITERATIONS):
            g, h = self._gradient_and_hessian(dict(zip(sides, x, strict=True)), k, kh)
            r = np.stack([g[side] for side in sides]) - w
            error = np.max(np.abs(r), axis=0)
            if np.all(error < NEWTON_TOLERANCE_N):
                return dict(zip(sides, x, strict=True))
            d = _newton_direction(r, h)
            room = np.where(
                d > 0.0,
                (high - x) / np.where(d > 0.0, d, 1.0),
                np.where(d < 0.0, (low - x) / np.where(d < 0.0, d, 1.0), np.inf),
            )
            alpha = np.minimum(1.0, np.min(room, axis=0))
            alpha = np.minimum(alpha, MAX_STEP_M / np.maximum(np.max(np.abs(d), axis=0), 1e-300))
            x = self._line_search(x, d, alpha, r, w, k, kh)
        self._raise_not_reached(x, low, high, error)

    def _line_search(self, x, d, alpha, r, w, k, kh):
        """Backtracking (Armijo) on the energy, per sample."""
        sides = ("left", "right")
        energy0 = self._energy(dict(zip(sides, x, strict=True)), k, kh) - np.sum(w * x, axis=0)
        slope = np.sum(r * d, axis=0)
        accepted = np.zeros(x.shape[1], dtype=bool)
        trial = x.copy()
        for _ in range(40):
            candidate = x + alpha * d
            energy = self._energy(dict(zip(sides, candidate, strict=True)), k, kh)
            energy = energy - np.sum(w * candidate, axis=0)
            good = ~accepted & (energy <= energy0 + 1e-4 * alpha * slope + 1e-12 * np.abs(energy0))
            trial[:, good] = candidate[:, good]
            accepted |= good
            if accepted.all():
                break
            alpha = np.where(accepted, alpha, 0.5 * alpha)
        return trial

    def _raise_not_reached(self, x, low, high, error):
        """No equilibrium found: at an end of the travel (loads too large), or not converged."""
        stuck = (x <= low + 1e-6) | (x >= high - 1e-6)  # (side, sample)
        stuck &= error >= NEWTON_TOLERANCE_N
        if stuck.any():
            j, i = (int(v[0]) for v in np.nonzero(stuck))
            side = ("left", "right")[j]
            raise InputError(
                f"the loads of sample {i} need more {side} wheel travel on the {self.axle} "
                f"axle than the {low[j, 0] * 1e3:+.0f} to {high[j, 0] * 1e3:+.0f} mm the "
                "suspension reaches",
                key="fz_left_n/fz_right_n",
            )
        raise SimulationError(
            f"{self.axle} axle equilibrium did not converge (largest residual "
            f"{float(np.max(error)):.3g} N)"
        )

    def _energy(self, z, k, kh):
        """Elastic energy of springs, end stops, bar and heave spring, J (per sample)."""
        st = self.stops
        s = {side: self.tables[side].spring(z[side]) for side in z}
        lam = {side: self.tables[side].lever(z[side]) for side in z}
        energy = 0.5 * self.bar_rate_nm_per_rad * (0.5 * (lam["left"] + lam["right"])) ** 2
        energy = energy + 0.5 * kh * (0.5 * (s["left"] + s["right"])) ** 2
        for side in z:
            bump = np.maximum(s[side] - st.bump_clearance_m, 0.0)
            rebound = np.minimum(s[side] + st.rebound_clearance_m, 0.0)
            energy = energy + self.preload_n[side] * s[side] + 0.5 * k * s[side] ** 2
            energy = energy + 0.5 * (st.bump_rate_n_per_m * bump**2
                                     + st.rebound_rate_n_per_m * rebound**2)  # fmt: skip
        return energy

    def _gradient_and_hessian(self, z, k, kh):
        tables = self.tables
        s = {side: tables[side].spring(z[side]) for side in z}
        ds = {side: tables[side].spring(z[side], 1) for side in z}
        dds = {side: tables[side].spring(z[side], 2) for side in z}
        lam = {side: tables[side].lever(z[side]) for side in z}
        dlam = {side: tables[side].lever(z[side], 1) for side in z}
        ddlam = {side: tables[side].lever(z[side], 2) for side in z}
        twist = 0.5 * (lam["left"] + lam["right"])
        heave = 0.5 * (s["left"] + s["right"])
        kb = self.bar_rate_nm_per_rad
        g, h = {}, {}
        for side, key in (("left", "ll"), ("right", "rr")):
            stop, stop_rate = self._stop_force(s[side])
            force = self.preload_n[side] + k * s[side] + stop
            g[side] = (force * ds[side] + kb * twist * 0.5 * dlam[side]
                       + kh * heave * 0.5 * ds[side])  # fmt: skip
            h[key] = (
                (k + stop_rate) * ds[side] ** 2
                + force * dds[side]
                + kb * (0.25 * dlam[side] ** 2 + 0.5 * twist * ddlam[side])
                + kh * (0.25 * ds[side] ** 2 + 0.5 * heave * dds[side])
            )
        h["lr"] = 0.25 * (kb * dlam["left"] * dlam["right"] + kh * ds["left"] * ds["right"])
        return g, h

    def _pose(self, z, loads, roll):
        """Chassis heave (m) and roll (rad) from the two wheel-centre heights."""
        height = {}
        for side, table in self.tables.items():
            radius = (
                self.loaded_radius_m
                + self.static_deflection_m
                - self.tyre.deflection(loads[side], self.pressure_pa)
            )
            n_dot_s = np.sin(roll) * table.spin_y(z[side]) + np.cos(roll) * table.spin_z(z[side])
            height[side] = radius * np.sqrt(1.0 - n_dot_s**2)
        yl, yr = self.tables["left"].centre_y(z["left"]), self.tables["right"].centre_y(z["right"])
        zl, zr = self.tables["left"].centre_z(z["left"]), self.tables["right"].centre_z(z["right"])
        a, b, c = yl - yr, zl - zr, height["left"] - height["right"]
        norm = np.hypot(a, b)
        new_roll = np.arcsin(np.clip(c / norm, -1.0, 1.0)) - np.arctan2(b, a)
        heave = height["left"] - np.sin(new_roll) * yl - np.cos(new_roll) * zl
        return heave, new_roll


def _newton_direction(r: np.ndarray, h: dict) -> np.ndarray:
    """Newton step (2, n) of the 2x2 systems; steepest descent scaled by the diagonal
    where the Hessian is not positive definite."""
    det = h["ll"] * h["rr"] - h["lr"] ** 2
    definite = (h["ll"] > 0.0) & (det > 0.0)
    safe = np.where(definite, det, 1.0)
    newton = -np.stack([h["rr"] * r[0] - h["lr"] * r[1], h["ll"] * r[1] - h["lr"] * r[0]]) / safe
    diagonal = np.stack([np.abs(h["ll"]), np.abs(h["rr"])]) + 1.0
    return np.where(definite, newton, -r / diagonal)


def _check_loads(fl, fr, k, kh) -> None:
    for name, value in (("fz_left_n", fl), ("fz_right_n", fr)):
        if not np.all(np.isfinite(value)) or np.any(value < 0.0):
            raise InputError("normal loads must be finite and not negative", key=name)
    if not np.all(np.isfinite(k)) or np.any(k <= 0.0):
        raise InputError("spring rate must be finite and positive", key="spring_rate_n_per_m")
    if not np.all(np.isfinite(kh)) or np.any(kh < 0.0):
        raise InputError("heave rate must be finite and not negative", key="heave_rate_n_per_m")


def elastic_model(vehicle, axle: str) -> AxleElasticModel:
    """The (cached) :class:`AxleElasticModel` of a vehicle object and axle."""
    key = (id(vehicle), axle)
    cached = _MODELS.get(key)
    if cached is not None and cached[0]() is vehicle:
        return cached[1]
    model = AxleElasticModel(vehicle, axle)
    _MODELS[key] = (weakref.ref(vehicle), model)
    return model


def axle_ride_height_and_roll(
    vehicle,
    axle: str,
    fz_left_n,
    fz_right_n,
    spring_rate_n_per_m=None,
    heave_rate_n_per_m=None,
):
    """Ride height and roll of an axle under two normal loads (quasi-static, elastic).

    Parameters
    ----------
    vehicle : Vehicle
        The car with its set-up (springs, bar, tyre pressure, alignment).
    axle : {"front", "rear"}
    fz_left_n, fz_right_n : float or array
        Normal loads of the left and right wheels, N (unsprung weight included).
    spring_rate_n_per_m : float or array, optional
        Coil spring rate, N/m; default the set-up's. The preload is reset so that the
        static loads still give the design position.
    heave_rate_n_per_m : float or array, optional
        Heave (third) spring rate on the mean coil-over compression, N/m; default the
        vehicle's (0 = none).

    Returns
    -------
    ride_height_m : float or ndarray
        Height of the axle's ``ride_height`` points above the road, m.
    roll_rad : float or ndarray
        Chassis roll of the axle, rad (ISO 8855: positive = right side down).

    Raises
    ------
    InputError
        For negative or non-finite loads or rates, or loads beyond the suspension travel.
    """
    result = elastic_model(vehicle, axle).solve(
        fz_left_n, fz_right_n, spring_rate_n_per_m, heave_rate_n_per_m
    )
    ride, roll = result["ride_height_m"], result["roll_rad"]
    if ride.ndim == 0:
        return float(ride), float(roll)
    return ride, roll
