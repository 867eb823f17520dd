"""The g-g-v envelope: the car's acceleration limits against speed, built once per set-up.

Frame: ISO 8855 vehicle axes; ``ax`` forward, ``ay`` left (a left turn has ``ay > 0``);
braking limits are stored as positive decelerations. SI units.

At every speed of a grid the envelope holds:

- the cornering limits for left and for right turns, from the yaw-moment balance (each
  axle's lateral force is ``m ay`` times its static weight share, moved between the axles
  by the yaw moment of the rear drive split, :func:`rear_drive_split`): the steady limit
  ``ay_steady(v)``, the largest lateral acceleration held at constant speed (the driven
  rear tyres also carry the drag and rolling resistance), and the largest one,
  ``ay_max(v)``, reached coasting or braking lightly. The g-g diagram leans: with the
  drag off the rear tyres and load moved onto the front, the car corners harder than it
  can at constant speed (the FSAE car: 0.45 % at 10 m/s, 1.2 % at 20 m/s);
- on a grid of lateral use ``ay = sin(theta) ay_steady(v)`` and at ``ay_max(v)``, the
  largest forward acceleration (traction through the differential, engine power, every
  tyre's friction ellipse) and the largest deceleration (fixed brake balance: the first
  axle to reach its limit decides, plus the brake torque limit). Beyond the steady limit
  the car must brake to hold ``ay``: there the forward limit is the least deceleration
  that does (negative), so a pass slows through a long bend to its steady speed. The
  look-ups interpolate linearly in ``ay`` between the steady and the largest limit.

Each tyre's limits come from its PAC2002 peaks at its own load and camber
(:class:`~fsae_mbs.lapsim.tyre_limits.TyreLimits`); a tyre's longitudinal and lateral
use combine on a friction ellipse between its pure-slip peaks, and the two tyres of an
axle share its lateral force in proportion to their peaks. Loads depend on ``ax``, so each
limit is the boundary of the feasibility test, found by a bracketing search on ``ax``.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from fsae_mbs.lapsim.car import QuasiStaticCar
from fsae_mbs.lapsim.tyre_limits import CornerPeaks, cached_tyre_limits
from fsae_mbs.vehicle import CORNERS

N_SPEEDS = 61  #: speed nodes from 0 to the top of the grid
N_THETA = 25  #: lateral-use nodes, theta from 0 to pi/2
#: Width of the final bracket of every limit, m/s^2 (1e-8 g: the lap time moves by under
#: 1e-7 s against 1e-10, and the search takes fewer steps).
TOLERANCE = 1e-7
ITP_K1, ITP_SLACK = 0.02, 3  #: truncation factor (per bracket width) and steps beyond bisection
FEASIBILITY_MARGIN = 1e-9
#: Decelerations beyond coasting at which the cornering limit is also sought, m/s^2.
#: Measured on the FSAE car: a finer set (0 to 3 in steps of 0.25) finds its largest
#: |ay| at these two below 25 m/s (at most 1.0 beyond coasting at 31 m/s) and gives the
#: same FSG lap to 0.1 ms, at four times the cost of the cornering search.
LEAN_DECELS = np.array([0.0, 0.25])


@dataclass(frozen=True, eq=False)
class GGVEnvelope:
    """Acceleration limits of one car on one road, on a (speed, lateral use) grid.

    Attributes
    ----------
    car : QuasiStaticCar
    speeds_m_per_s : ndarray, shape (nv,)
        Uniform speed grid from 0, m/s.
    theta_rad : ndarray, shape (nt,)
        Uniform grid of lateral use up to the steady limit, ``ay = sin(theta)
        ay_steady(v)``, 0 to pi/2; the tables have one column more, at ``ay_max(v)``.
    ay_max_m_per_s2 : dict
        ``"left"`` and ``"right"`` -> cornering limit at each speed (magnitudes), m/s^2:
        the largest lateral acceleration, coasting or braking lightly where that gives
        more than the steady limit.
    ay_steady_m_per_s2 : dict
        Side -> cornering limit holding the speed (ax = 0), m/s^2.
    ax_accel_m_per_s2 : dict
        Side -> largest forward acceleration, shape (nv, nt + 1), m/s^2 (negative where the
        car cannot hold speed; in the last column, minus the deceleration at which the
        car reaches ``ay_max``).
    ax_brake_m_per_s2 : dict
        Side -> largest deceleration (positive), shape (nv, nt + 1), m/s^2.
    ax_traction_m_per_s2 : dict
        Side -> largest forward acceleration the tyres allow whatever the engine (for the
        clutch-slip launch), shape (nv, nt + 1), m/s^2.
    coast_decel_m_per_s2 : ndarray, shape (nv,)
        Deceleration with neither drive nor brakes (drag and rolling resistance), m/s^2.
    build_time_s : float
        Wall time of :meth:`build`, s.
    """

    car: QuasiStaticCar
    speeds_m_per_s: np.ndarray
    theta_rad: np.ndarray
    ay_max_m_per_s2: dict
    ay_steady_m_per_s2: dict
    ax_accel_m_per_s2: dict
    ax_brake_m_per_s2: dict
    ax_traction_m_per_s2: dict
    coast_decel_m_per_s2: np.ndarray
    tyre_limits: dict = field(repr=False)
    build_time_s: float = 0.0

    @classmethod
    def build(
        cls,
        car: QuasiStaticCar,
        top_speed_m_per_s: float | None = None,
        n_speeds: int = N_SPEEDS,
        n_theta: int = N_THETA,
    ) -> GGVEnvelope:
        """Evaluate the car's limits over the grid.

        Parameters
        ----------
        car : QuasiStaticCar
        top_speed_m_per_s : float, optional
            Top of the speed grid, m/s; default the speed at the limiter in top gear.
        """
        start = time.perf_counter()
        v_top = top_speed_m_per_s or car.drive.top_gear_limiter_speed_m_per_s
        speeds = np.linspace(0.0, v_top, n_speeds)
        theta = np.linspace(0.0, 0.5 * np.pi, n_theta)
        limits = _build_tyre_limits(car, car.max_load_n(v_top))
        model = _Limits(car, limits)
        steady, ay_max, lean_decel = model.cornering_limits(speeds)
        ay = {
            side: sign * np.sin(theta)[None, :] * steady[side][:, None]
            for side, sign in (("left", 1.0), ("right", -1.0))
        }
        tables = model.grid_limits(speeds, ay)
        # the last column, at ay_max: the one deceleration that reaches it (or, where the
        # steady limit is the largest, the steady column again)
        leans = {side: ay_max[side] > steady[side] for side in ay}
        accel, traction, brake = (
            {
                side: np.column_stack(
                    [
                        table[side],
                        np.where(leans[side], sign * lean_decel[side], table[side][:, -1]),
                    ]
                )
                for side in table
            }
            for table, sign in zip(tables, (-1.0, -1.0, 1.0), strict=True)
        )
        coast = car.resistance_n(speeds) / car.mass_kg
        return cls(
            car,
            speeds,
            theta,
            ay_max,
            steady,
            accel,
            brake,
            traction,
            coast,
            limits,
            time.perf_counter() - start,
        )

    # -- look-ups ------------------------------------------------------------------------
    @property
    def top_speed_m_per_s(self) -> float:
        """Top of the speed grid, m/s."""
        return float(self.speeds_m_per_s[-1])

    def ay_max(self, speed, left=True, steady=False) -> np.ndarray:
        """Cornering limit at ``speed`` for a left (or right) turn, m/s^2; ``steady``: the
        limit holding the speed."""
        tables = self.ay_steady_m_per_s2 if steady else self.ay_max_m_per_s2
        return np.interp(speed, self.speeds_m_per_s, tables["left" if left else "right"])

    def ax_limits(self, speed, ay) -> tuple[np.ndarray, np.ndarray]:
        """Largest acceleration and largest deceleration at ``(speed, ay)``, m/s^2.

        ``ay`` beyond the cornering limit is treated as at the limit.
        """
        speed, ay = np.broadcast_arrays(np.asarray(speed, float), np.asarray(ay, float))
        accel = np.empty(speed.shape)
        brake = np.empty(speed.shape)
        for side, mask in (("left", ay >= 0.0), ("right", ay < 0.0)):
            column = self.column(speed[mask], np.abs(ay[mask]), side == "left")
            accel[mask] = self._grid_lookup(self.ax_accel_m_per_s2[side], speed[mask], column)
            brake[mask] = self._grid_lookup(self.ax_brake_m_per_s2[side], speed[mask], column)
        return accel, brake

    def column(self, speed, ay_abs, left=True) -> np.ndarray:
        """Where ``|ay|`` falls among the tables' columns (fractional): ``theta / dtheta``
        with ``theta = asin(|ay| / ay_steady(v))`` up to the steady limit, then the last
        column's share of the way from it to the largest limit (clipped there)."""
        steady, largest = self.ay_max(speed, left, steady=True), self.ay_max(speed, left)
        use = np.where(steady > 0.0, ay_abs / np.where(steady > 0.0, steady, 1.0), 1.0)
        step = self.theta_rad[1] - self.theta_rad[0]
        column = np.arcsin(np.clip(use, 0.0, 1.0)) / step
        span = largest - steady
        lean = np.where(span > 0.0, (ay_abs - steady) / np.where(span > 0.0, span, 1.0), 1.0)
        last = self.theta_rad.size - 1
        return np.where(use > 1.0, last + np.clip(lean, 0.0, 1.0), column)

    def boundary(self, speed: float, left_and_right: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """The g-g diagram at one speed: ``(ay, ax)`` around the envelope, m/s^2.

        Traced from full braking through the left limit to full acceleration (and back
        through the right limit when ``left_and_right``).
        """
        columns = np.arange(self.theta_rad.size + 1.0)
        out_ay, out_ax = [], []
        for side, sign in (("left", 1.0), ("right", -1.0)) if left_and_right else (("left", 1.0),):
            steady = self.ay_max(speed, side == "left", steady=True)
            ay = sign * np.append(
                np.sin(self.theta_rad) * steady, self.ay_max(speed, side == "left")
            )
            speeds = np.full(columns.shape, float(speed))
            accel = self._grid_lookup(self.ax_accel_m_per_s2[side], speeds, columns)
            brake = self._grid_lookup(self.ax_brake_m_per_s2[side], speeds, columns)
            path_ay = np.concatenate([ay, ay[::-1]])
            path_ax = np.concatenate([-brake, accel[::-1]])
            if sign < 0:
                path_ay, path_ax = path_ay[::-1], path_ax[::-1]
            out_ay.append(path_ay)
            out_ax.append(path_ax)
        return np.concatenate(out_ay), np.concatenate(out_ax)

    def cornering_speed(self, curvature_1_per_m, steady: bool = False) -> np.ndarray:
        """Highest speed on a path of curvature ``kappa``: ``v^2 |kappa| = ay_max(v)``, m/s.

        Solved exactly for ``ay_max`` linear between the grid speeds; the top of the grid
        where no curvature limits the speed. ``steady``: the speed the car can hold (the
        steady limit) instead of the highest it can pass at.
        """
        tables = self.ay_steady_m_per_s2 if steady else self.ay_max_m_per_s2
        kappa = np.asarray(curvature_1_per_m, float)
        result = np.full(kappa.shape, self.top_speed_m_per_s)
        for side, mask in (("left", kappa >= 0.0), ("right", kappa < 0.0)):
            result[mask] = _cornering_speed(self.speeds_m_per_s, tables[side], np.abs(kappa[mask]))
        return result

    def _grid_lookup(self, table, speed, column) -> np.ndarray:
        v_step = self.speeds_m_per_s[1] - self.speeds_m_per_s[0]
        xv = np.clip(speed / v_step, 0.0, self.speeds_m_per_s.size - 1.0)
        xt = np.clip(column, 0.0, table.shape[1] - 1.0)
        i = np.minimum(xv.astype(int), self.speeds_m_per_s.size - 2)
        k = np.minimum(xt.astype(int), table.shape[1] - 2)
        fi, fk = xv - i, xt - k
        return (table[i, k] * (1 - fk) + table[i, k + 1] * fk) * (1 - fi) + (
            table[i + 1, k] * (1 - fk) + table[i + 1, k + 1] * fk
        ) * fi


def build_envelope(vehicle, road_friction: float | None = None, **kwargs) -> GGVEnvelope:
    """The envelope of a :class:`~fsae_mbs.vehicle.Vehicle` (its set-up in force).

    Parameters
    ----------
    vehicle : Vehicle or QuasiStaticCar
    road_friction : float, optional
        Road friction scale (1.0 the tyre's test surface); default the vehicle's road.
    **kwargs
        Passed to :meth:`GGVEnvelope.build`.
    """
    car = vehicle
    if not isinstance(vehicle, QuasiStaticCar):
        car = QuasiStaticCar.from_vehicle(vehicle, road_friction=road_friction)
    return GGVEnvelope.build(car, **kwargs)


# -- the limits of one car ------------------------------------------------------------------
def _build_tyre_limits(car: QuasiStaticCar, max_load_n: float) -> dict:
    """One :class:`TyreLimits` per corner, shared where tyre and pressure are the same,
    and kept across envelopes (:func:`cached_tyre_limits`)."""
    shared: dict = {}
    limits = {}
    for corner in CORNERS:
        tyre, pressure = car.tyres[corner], car.tyre_pressure_pa[corner[0]]
        key = (id(tyre), pressure)
        if key not in shared:
            shared[key] = cached_tyre_limits(tyre, pressure, max_load_n)
        limits[corner] = shared[key]
    return limits


class _SpeedTerms:
    """What depends on the speed alone, found once per grid: resistance, drive force,
    rotating masses and an upper bound of the tyres' accelerations: no tyre gives more
    than ``mu_max`` times its load, so no acceleration exceeds ``mu_max`` times gravity
    and downforce over the mass (0.1 % added)."""

    def __init__(self, car: QuasiStaticCar, v, mu_max: float):
        self.v = v
        self.resistance_n = car.resistance_n(v)
        self.drive_n = car.drive.force_n(v)
        self.front_wheels_kg, self.driven_kg = car.drive.rotating_masses_kg(v)
        self.grip_bound = 1.001 * mu_max * (car.gravity + car.aero.downforce_n(v) / car.mass_kg)

    def take(self, index) -> _SpeedTerms:
        """The terms at ``index`` of the flattened speeds."""
        out = object.__new__(_SpeedTerms)
        for name, value in vars(self).items():
            setattr(out, name, np.ravel(value)[index])
        return out


class _Limits:
    """Feasibility of a quasi-steady state ``(v, ax, ay)`` and the limits it implies.

    Each limit is the largest acceleration (or deceleration) that the feasibility test
    accepts (where its margin, the smallest slack, is >= 0), found by a bracketing search;
    all the limits of one stage (cornering; then traction and braking over the whole
    grid) share one vectorised search, so each step evaluates the car's loads and the
    tyres' peaks once.
    """

    def __init__(self, car: QuasiStaticCar, limits: dict):
        self.car = car
        self.peaks = CornerPeaks([limits[corner] for corner in CORNERS])

    # -- per-tyre capacities ------------------------------------------------------------
    def capacities(self, v, ax, ay, traction=True, braking=True):
        """Lateral, traction and braking peaks of each tyre, shape (4, ...), N.

        The traction or braking peaks are None when not asked for.
        """
        state = self.car.corner_states(v, ax, ay)
        weights = self.peaks.weights(state["fz_n"], state["inclination_rad"])
        lateral = self.peaks.lateral_n(weights, np.asarray(ay) >= 0.0)
        drive = self.peaks.traction_n(weights) if traction else None
        brake = self.peaks.braking_n(weights) if braking else None
        return lateral, drive, brake

    def lateral_use(self, lateral, ay, yaw_moment_nm=0.0):
        """Each axle's lateral force over its capacity, shape (2, ...), with the yaw
        moment of the longitudinal forces (ISO, N m) balanced by the axles."""
        front, rear = axle_lateral_forces(self.car, ay, yaw_moment_nm)
        use_front = np.abs(front) / np.maximum(lateral[0] + lateral[1], 1e-9)
        use_rear = np.abs(rear) / np.maximum(lateral[2] + lateral[3], 1e-9)
        return np.array([use_front, use_rear])

    # -- feasibility ----------------------------------------------------------------------
    def drive_capacity(self, lateral, traction, ay, drive_n):
        """Largest total drive force the rear tyres can give (through the differential),
        and each axle's lateral use while they give ``drive_n``."""
        _, _, moment = rear_drive_split(
            self.car, np.maximum(drive_n, 0.0), traction[2], traction[3]
        )
        use = self.lateral_use(lateral, ay, moment)
        spare = np.sqrt(np.clip(1.0 - use[1] ** 2, 0.0, 1.0))
        left, right = traction[2] * spare, traction[3] * spare
        return self._differential(left, right), use

    def _differential(self, left, right):
        car = self.car
        if car.differential == "spool":
            return left + right
        if car.differential == "open":
            return 2.0 * np.minimum(left, right)
        bias = car.differential_bias_ratio
        return np.minimum(left + right, (1.0 + bias) * np.minimum(left, right))

    def traction_margin(self, terms: _SpeedTerms, ax, ay, caps):
        """How far the tyres are inside their limits accelerating the car at ``ax`` while
        turning at ``ay``: >= 0 exactly where they can (the smallest slack; forces over the
        weight), and no lower than -1: an axle lifted off the road has no lateral
        capacity, and its use of about 1e11 would leave the search's interpolation
        nothing to go on. Any drive torque is taken as available (the engine's limit is
        :meth:`grid_limits`'s closed form).

        The rear tyres push the car and spin up the front wheels
        (:meth:`Drive.rotating_masses_kg`). ``caps``: :meth:`capacities` at the state.
        """
        car = self.car
        tyre_force = (car.mass_kg + terms.front_wheels_kg) * ax + terms.resistance_n
        capacity, use = self.drive_capacity(caps[0], caps[1], ay, tyre_force)
        margin = (capacity + FEASIBILITY_MARGIN - tyre_force) / car.weight_n
        lateral = 1.0 + FEASIBILITY_MARGIN - np.maximum(use[0], use[1])
        return np.maximum(np.minimum(margin, lateral), -1.0)

    def brake_margin(self, terms: _SpeedTerms, decel, ay, caps):
        """As :meth:`traction_margin`, braking at ``decel`` (> 0) while turning at ``ay``
        (fixed brake balance: every wheel's share within its spare grip; the brake torque)."""
        car = self.car
        force = np.maximum(car.mass_kg * decel - terms.resistance_n, 0.0)
        lateral, _, braking = caps
        use = self.lateral_use(lateral, ay)
        beta = car.brake_balance_front
        margin = 1.0 + FEASIBILITY_MARGIN - np.maximum(use[0], use[1])
        slack = car.max_brake_force_n() + FEASIBILITY_MARGIN - force
        for index, share in ((0, beta), (1, beta), (2, 1.0 - beta), (3, 1.0 - beta)):
            axle_use = use[index // 2]
            spare = braking[index] * np.sqrt(np.clip(1.0 - axle_use**2, 0.0, 1.0))
            slack = np.minimum(slack, spare + FEASIBILITY_MARGIN - 0.5 * share * force)
        return np.maximum(np.minimum(margin, slack / car.weight_n), -1.0)

    # -- limits -------------------------------------------------------------------------
    def cornering_limits(self, speeds) -> tuple[dict, dict, dict]:
        """Cornering limits at each speed, m/s^2, each ``{"left": ..., "right": ...}``.

        Returns
        -------
        steady : dict
            Largest |ay| holding the speed (ax = 0, the tyres carrying the resistance).
        largest : dict
            Largest |ay| braking at coasting plus any of :data:`LEAN_DECELS`, or the
            steady limit where that is larger (magnitudes).
        decel : dict
            The deceleration at which ``largest`` is reached (positive), or the coasting
            deceleration where the steady limit is the largest.

        All found in one search: the steady limit and each deceleration's limit.
        """
        car, n_d = self.car, LEAN_DECELS.size + 1
        n = 2 * speeds.size
        sign = np.repeat([1.0, -1.0], speeds.size)
        terms = _SpeedTerms(car, np.tile(speeds, 2), self.peaks.mu_max)
        coast = terms.resistance_n / car.mass_kg
        # element e: speed and side e % n; candidate e // n (0 steady, then decelerations)
        decel = np.concatenate([np.zeros(n), (coast[None, :] + LEAN_DECELS[:, None]).ravel()])
        every = np.tile(np.arange(n), n_d)

        def margin(ay_abs, index):
            out = np.empty(index.shape)
            steady = index < n
            for part, is_steady in ((steady, True), (~steady, False)):
                if not part.any():  # the search's last steps often hold one kind only
                    continue
                at_speed = every[index[part]]
                at, ay = terms.take(at_speed), sign[at_speed] * ay_abs[part]
                if is_steady:
                    caps = self.capacities(at.v, 0.0, ay, braking=False)
                    out[part] = self.traction_margin(at, 0.0, ay, caps)
                else:
                    d = decel[index[part]]
                    caps = self.capacities(at.v, -d, ay, traction=False)
                    out[part] = self.brake_margin(at, d, ay, caps)
            return out

        everywhere = np.arange(n * n_d)
        low, high = np.zeros(n * n_d), np.tile(terms.grip_bound, n_d)
        at_high = margin(high, everywhere)
        for _ in range(8):  # make sure the upper bracket is infeasible
            bad = at_high >= 0.0
            if not bad.any():
                break
            high = np.where(bad, 2.0 * high, high)
            at_high = np.where(bad, margin(high, everywhere), at_high)
        found = _largest_feasible(low, high, margin, margin(low, everywhere), at_high)
        found = found.reshape(n_d, n)
        best = np.argmax(found, axis=0)  # ties keep the steady limit
        largest = found[best, np.arange(n)]
        at_decel = np.where(best > 0, decel.reshape(n_d, n)[best, np.arange(n)], coast)

        def by_side(values):
            return {"left": values[: speeds.size], "right": values[speeds.size :]}

        return by_side(found[0]), by_side(largest), by_side(at_decel)

    def grid_limits(self, speeds, ay_by_side: dict) -> tuple[dict, dict, dict]:
        """Forward acceleration (engine and tyres), traction (tyres alone) and braking
        limits at every ``(speed, ay)`` of the grid, each ``{side: (nv, nt)}``, m/s^2.

        The largest ax (down to the coasting value where nothing better is feasible) and
        the largest deceleration (>= the coasting deceleration). The tyres' limits are
        found by one search (traction and braking rows side by side); the engine's
        limit is linear in ax, ``(m + m_rot) ax + R <= F_drive``, so the forward limit
        is the smaller of it and the traction limit, within the bracket ``[coast,
        (F_drive - R) / m]`` a search over both would scan. The brake-torque limit
        never binds inside the braking bracket (its top is that limit, or the grip
        bound where that is lower).
        """
        car = self.car
        sides = tuple(ay_by_side)
        shape = ay_by_side[sides[0]].shape
        v = np.broadcast_to(speeds[:, None], (len(sides), *shape))
        ay = np.stack([ay_by_side[side] for side in sides])
        terms = _SpeedTerms(car, v, self.peaks.mu_max)
        mass, resistance = car.mass_kg, terms.resistance_n
        coast_accel, coast_decel = -resistance / mass, resistance / mass
        low = np.concatenate([coast_accel, coast_decel])
        brake_top = np.minimum(car.max_brake_force_n(), mass * terms.grip_bound) / mass
        high = np.concatenate([terms.grip_bound, coast_decel + brake_top])
        n = len(sides)
        flat_terms, flat_ay, size = terms.take(slice(None)), ay.ravel(), ay.size

        def margin(x, index):
            out = np.empty(x.shape)
            accel = index < size  # traction elements first, then the braking ones
            at = flat_terms.take(index[accel])
            ax, ay_at = x[accel], flat_ay[index[accel]]
            caps = self.capacities(at.v, ax, ay_at, braking=False)
            out[accel] = self.traction_margin(at, ax, ay_at, caps)
            brake = ~accel
            at = flat_terms.take(index[brake] - size)
            decel, ay_at = x[brake], flat_ay[index[brake] - size]
            caps = self.capacities(at.v, -decel, ay_at, traction=False)
            out[brake] = self.brake_margin(at, decel, ay_at, caps)
            return out

        found = _largest_feasible(low.ravel(), high.ravel(), margin).reshape(low.shape)
        traction, brake = found[:n], found[n:]
        engine = (terms.drive_n + FEASIBILITY_MARGIN - resistance) / (
            mass + terms.front_wheels_kg + terms.driven_kg
        )
        top = (terms.drive_n - resistance) / mass
        accel = np.maximum(coast_accel, np.minimum(np.minimum(traction, engine), top))
        return tuple(
            {side: table[s] for s, side in enumerate(sides)} for table in (accel, traction, brake)
        )


def rear_drive_split(car: QuasiStaticCar, drive_n, peak_left_n, peak_right_n):
    """The rear wheels' drive forces and their yaw moment.

    The differential shares the drive in proportion to the two tyres' traction peaks (so
    that both reach their limit together), as far as it can: an open differential
    equally, a limited-slip one by at most its bias ratio, a spool wholly. These are the
    splits its capacity in the envelope assumes.

    Parameters
    ----------
    car : QuasiStaticCar
    drive_n : array_like
        Total drive force of the rear axle, N (>= 0).
    peak_left_n, peak_right_n : array_like
        The rear tyres' traction peaks, N.

    Returns
    -------
    left_n, right_n, yaw_moment_nm : ndarray
        The two drive forces, N, and their yaw moment about the centre of mass,
        ``t_r / 2 (F_right - F_left)``, N m (ISO 8855: positive turns the car left; in a
        turn, the more loaded outer wheel pushing harder yaws the car into it).
    """
    drive = np.asarray(drive_n, float)
    left_peak, right_peak = np.broadcast_arrays(np.asarray(peak_left_n, float), peak_right_n)
    high, low = np.maximum(left_peak, right_peak), np.minimum(left_peak, right_peak)
    ratio = high / np.maximum(low, 1e-9)  # >= 1: the same numbers for a mirrored state
    if car.differential == "open":
        ratio = np.ones_like(ratio)
    elif car.differential != "spool":
        ratio = np.minimum(ratio, car.differential_bias_ratio)
    smaller = drive / (1.0 + ratio)
    larger = drive - smaller
    right_larger = right_peak > left_peak
    left, right = np.where(right_larger, smaller, larger), np.where(right_larger, larger, smaller)
    return left, right, 0.5 * car.suspension.rear.track_m * (right - left)


def axle_lateral_forces(car: QuasiStaticCar, ay, yaw_moment_nm=0.0):
    """Front and rear axle lateral forces in steady state, N (ISO 8855, + left).

    Together they give ``m ay``; about the centre of mass they balance the yaw moment of
    the longitudinal forces: ``F_front = (m ay b - M) / L``, ``F_rear = (m ay a + M) / L``
    (``a``, ``b``: centre of mass to the front and rear axle, ``L`` the wheelbase).
    """
    total = car.mass_kg * np.asarray(ay, float)
    front = total * car.front_weight_fraction - np.asarray(yaw_moment_nm) / car.wheelbase_m
    return front, total - front


def _largest_feasible(low, high, margin, at_low=None, at_high=None):
    """Element-wise largest ``x`` in ``[low, high]`` with ``margin(x, index) >= 0``, to
    :data:`TOLERANCE` (the feasible side of the last bracket).

    ``low``, ``high``: 1-D; ``margin(x, index)`` evaluates the elements ``index`` at ``x``
    (only those not yet converged are asked). It is continuous, >= 0 at the low end and
    < 0 at the high end (an element infeasible at ``low`` returns ``low``; one feasible
    at ``high`` returns ``high``). The ITP method (interpolate, truncate, project;
    Oliveira and Takahashi, ACM TOMS 47, 2021): false position steered towards the
    midpoint, so that the bracket always holds the boundary and needs at most
    :data:`ITP_SLACK` steps more than bisection, while smooth margins converge
    superlinearly. Its false position is the Illinois one (the value of an end kept
    twice running is halved), so that a margin bent like a minimum of two limits is
    approached from both sides instead of creeping in from one until the projection
    falls back to bisection.
    """
    low, high = np.array(low, float), np.array(high, float)
    everywhere = np.arange(low.size)
    f_low = margin(low, everywhere) if at_low is None else at_low
    f_high = margin(high, everywhere) if at_high is None else at_high
    start_low, start_high = f_low < 0.0, f_high >= 0.0
    result = np.where(start_high, high, low)
    active = np.flatnonzero(~(start_low | start_high) & (high - low > TOLERANCE))
    low, high, f_low, f_high = low[active], high[active], f_low[active], f_high[active]
    epsilon = 0.5 * TOLERANCE
    width = high - low
    n_max = int(np.ceil(np.log2(max(float(width.max(initial=0.0)), TOLERANCE) / TOLERANCE)))
    n_max += ITP_SLACK
    k1 = ITP_K1 / np.maximum(width, TOLERANCE)
    moved = np.zeros(active.size)  # +1 where the low end moved last, -1 the high end
    for j in range(n_max):
        if active.size == 0:
            break
        width = high - low
        middle = 0.5 * (low + high)
        radius = epsilon * 2.0 ** (n_max - j) - 0.5 * width
        falsi = (f_high * low - f_low * high) / (f_high - f_low)
        sign = np.sign(middle - falsi)
        delta = k1 * width**2
        truncated = np.where(delta <= np.abs(middle - falsi), falsi + sign * delta, middle)
        x = np.where(np.abs(truncated - middle) <= radius, truncated, middle - sign * radius)
        # at least half the tolerance from either end (Brent's rule): a step that lands on
        # a bracket end it cannot move, as false position next to a zero of the margin
        # does, instead closes the bracket from the other side
        x = np.clip(x, low + epsilon, high - epsilon)
        f = margin(x, active)
        ok = f >= 0.0
        # Illinois: an end kept twice running has its value halved in the interpolation
        f_high = np.where(ok & (moved > 0.0), 0.5 * f_high, f_high)
        f_low = np.where(~ok & (moved < 0.0), 0.5 * f_low, f_low)
        moved = np.where(ok, 1.0, -1.0)
        low, f_low = np.where(ok, x, low), np.where(ok, f, f_low)
        high, f_high = np.where(ok & (f > 0.0), high, x), np.where(ok, f_high, f)
        done = high - low <= TOLERANCE
        result[active[done]] = low[done]
        keep = ~done
        active, low, high, f_low, f_high, k1, moved = (
            a[keep] for a in (active, low, high, f_low, f_high, k1, moved)
        )
    result[active] = low
    return result


def _cornering_speed(speeds, ay_max, kappa_abs):
    """Solve ``kappa v^2 = ay_max(v)`` with ``ay_max`` linear between grid speeds."""
    v_top = speeds[-1]
    out = np.full(kappa_abs.shape, v_top)
    demand = kappa_abs[:, None] * speeds[None, :] ** 2
    over = demand > ay_max[None, :]
    limited = over.any(axis=1)
    if not limited.any():
        return out
    j = np.argmax(over[limited], axis=1)  # first grid speed beyond the limit (j >= 1)
    j = np.maximum(j, 1)
    k = kappa_abs[limited]
    v0, v1 = speeds[j - 1], speeds[j]
    a0, a1 = ay_max[j - 1], ay_max[j]
    slope = (a1 - a0) / (v1 - v0)
    # k v^2 - slope v - (a0 - slope v0) = 0, the larger root
    c = a0 - slope * v0
    root = (slope + np.sqrt(slope**2 + 4.0 * k * c)) / (2.0 * k)
    out[limited] = np.clip(root, v0, v1)
    return out
