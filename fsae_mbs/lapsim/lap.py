"""Quasi-static lap simulation: cornering limit, forward and backward passes.

Frame: along the track (arc length s); ``ax`` along the path, ``ay = v^2 kappa``
positive in a left turn (ISO 8855 vehicle axes). SI units inside; the summary and the
channels carry their units in their names.

Method (docs/procedures.md, "Quasi-static lap simulation"): the cornering limit at every
point solves ``v^2 |kappa| = ay_max(v)`` on the g-g-v envelope (the largest lateral
acceleration, which may need light braking); a forward pass limited by traction, power
and gear shifts (and beyond the steady cornering limit by the braking that holds the
lateral acceleration) and a backward pass limited by braking integrate
``v^2 = u^2 + 2 a s`` between points (a trapezoidal predictor-corrector in ``a``), and
the speed is their point-wise minimum. A closed lap starts both passes at its slowest
corner (at the speed the forward pass arrives back there with), so the solution is
periodic; an open track starts from ``start_speed_m_per_s`` (standing start by
default). Time over each step is ``2 ds / (u + v)``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from fsae_mbs.errors import InputError, SimulationError
from fsae_mbs.lapsim.car import QuasiStaticCar
from fsae_mbs.lapsim.channels import gg_boundaries, lap_channels
from fsae_mbs.lapsim.envelope import (
    GGVEnvelope,
    axle_lateral_forces,
    build_envelope,
    rear_drive_split,
)
from fsae_mbs.lapsim.plots import write_lap_plots
from fsae_mbs.result import Outcome, Status
from fsae_mbs.track import Track
from fsae_mbs.units import KPH, RPM, G
from fsae_mbs.vehicle import CORNER_CODES, CORNERS

DOWNSHIFT_HYSTERESIS = 0.97  #: speed ratio below the last upshift before a downshift
CLOSING_PASSES = 3  #: forward passes a closed lap may repeat to start where it arrives
#: Why the speed is what it is at a point (the ``limit`` channel).
LIMIT_CODES = {"cornering": 0, "acceleration": 1, "braking": 2}


@dataclass(frozen=True, eq=False)
class LapResult:
    """Speed, time and channels of one quasi-static run over a track.

    Attributes
    ----------
    track : Track
        The track as simulated.
    s_m : ndarray, shape (n,)
        Arc length of each point, m.
    speed_m_per_s : ndarray, shape (n,)
    time_s : ndarray, shape (n,)
        Time at which each point is passed, from the start (0 at ``s = 0``), s.
    ax_m_per_s2, ay_m_per_s2 : ndarray, shape (n,)
        Longitudinal (along the path) and lateral acceleration, m/s^2.
    lap_time_s : float
        Time for the whole lap (closed) or from start to end (open), s.
    channels : dict of str to ndarray
        Per-point channels by unit-bearing name: ``fz_fl_n``, ``camber_fl_deg``,
        ``slip_angle_fl_deg``, ``slip_ratio_fl``, ``fx_fl_n``, ``fy_fl_n`` (each corner),
        ``gear``, ``engine_speed_rpm``, ``roll_deg``, ``cornering_limit_m_per_s``,
        ``limit`` (:data:`LIMIT_CODES`), ``x_m``, ``y_m``, ``curvature_1_per_m``.
    envelope : GGVEnvelope
        The envelope the run used.
    solve_time_s : float
        Wall time of the passes and channels (envelope excluded), s.
    """

    track: Track
    s_m: np.ndarray
    speed_m_per_s: np.ndarray
    time_s: np.ndarray
    ax_m_per_s2: np.ndarray
    ay_m_per_s2: np.ndarray
    lap_time_s: float
    channels: dict = field(repr=False)
    envelope: GGVEnvelope = field(repr=False)
    solve_time_s: float = 0.0

    @property
    def ax(self) -> np.ndarray:
        """Alias of ``ax_m_per_s2``."""
        return self.ax_m_per_s2

    @property
    def ay(self) -> np.ndarray:
        """Alias of ``ay_m_per_s2``."""
        return self.ay_m_per_s2

    def time_at(self, s_m) -> np.ndarray:
        """Time at which arc length ``s_m`` is passed (between 0 and the length), s."""
        s_points, t_points = self._time_nodes()
        return np.interp(s_m, s_points, t_points)

    def speed_at(self, s_m) -> np.ndarray:
        """Speed at arc length ``s_m``, m/s."""
        return self.track.interpolate(s_m, self.speed_m_per_s)

    @property
    def sector_times_s(self) -> list[float]:
        """Time over each sector of ``track.sector_edges_m``, s."""
        return np.diff(self.time_at(self.track.sector_edges_m)).tolist()

    def summary(self) -> dict:
        """The headline figures, with units in the keys (JSON-ready)."""
        speed, g = self.speed_m_per_s, G
        length = self.track.length_m
        return {
            "track": self.track.name,
            "vehicle": self.envelope.car.name,
            "setup": self.envelope.car.notes.get("setup", ""),
            "road_friction": self.envelope.car.road_friction,
            "closed": self.track.closed,
            "lap_time_s": self.lap_time_s,
            "distance_m": length,
            "n_points": int(self.s_m.size),
            "max_speed_kph": float(speed.max() / KPH),
            "min_speed_kph": float(speed.min() / KPH),
            "mean_speed_kph": float(length / self.lap_time_s / KPH),
            "sector_times_s": self.sector_times_s,
            # the same by sector number, as study metrics ``sector_time_s.1``, ...
            "sector_time_s": {str(i + 1): t for i, t in enumerate(self.sector_times_s)},
            "max_lat_acc_g": float(np.abs(self.ay_m_per_s2).max() / g),
            "max_long_acc_g": float(self.ax_m_per_s2.max() / g),
            "max_brake_g": float(-self.ax_m_per_s2.min() / g),
            "top_gear": int(self.channels["gear"].max()),
            "envelope_time_s": self.envelope.build_time_s,
            "solve_time_s": self.solve_time_s,
        }

    def _time_nodes(self):
        if self.track.closed:
            return np.append(self.s_m, self.track.length_m), np.append(self.time_s, self.lap_time_s)
        return self.s_m, self.time_s


def simulate_lap(
    model,
    track: Track,
    road_friction: float | None = None,
    start_speed_m_per_s: float | None = None,
    end_speed_m_per_s: float | None = None,
    launch: bool | None = None,
) -> LapResult:
    """Quasi-static run of a car over a track.

    Parameters
    ----------
    model : Vehicle, QuasiStaticCar or GGVEnvelope
        The car; pass a prebuilt envelope to reuse it across tracks (fast path).
    track : Track
    road_friction : float, optional
        Road friction scale, used only when ``model`` is a Vehicle (an envelope or car
        already carries its own); default the vehicle's road (``vehicle.road_friction``).
    start_speed_m_per_s : float, optional
        Open tracks only: speed at the start (default 0, a standing start).
    end_speed_m_per_s : float, optional
        Open tracks only: speed required at the end (default free).
    launch : bool, optional
        Model the standing start as the events do (engine at the launch speed, clutch
        engaged at full capacity, the engine's flywheel slowing until the clutch locks).
        Default: on for a standing start of an open track when the engine has inertia;
        otherwise the car pulls away with the clutch slipping at the launch speed.

    Raises
    ------
    InputError
        For start/end speeds on a closed lap, or negative speeds.
    SimulationError
        Where the car cannot move (no drive force at rest, say), naming the distance.
    """
    envelope = model if isinstance(model, GGVEnvelope) else build_envelope(model, road_friction)
    start = time.perf_counter()
    _check_boundary_speeds(track, start_speed_m_per_s, end_speed_m_per_s)
    kappa = track.curvature_1_per_m
    v_limit = envelope.cornering_speed(kappa)
    speed = _solve_speeds(envelope, track, v_limit, start_speed_m_per_s, end_speed_m_per_s, launch)
    bad = np.flatnonzero(~np.isfinite(speed))
    if bad.size:
        raise SimulationError(f"no finite speed at s = {track.s_m[bad[0]]:.2f} m (envelope?)")
    time_s, lap_time = _times(track, speed)
    ax = _point_accelerations(track, speed)
    ay = speed**2 * kappa
    channels = _channels(envelope, track, speed, ax, ay, v_limit)
    return LapResult(
        track,
        track.s_m,
        speed,
        time_s,
        ax,
        ay,
        lap_time,
        channels,
        envelope,
        time.perf_counter() - start,
    )


def run_lap(vehicle, track: Track, road_friction: float | None = None, **options) -> Outcome:
    """The quasi-static lap of ``vehicle`` on ``track`` as an :class:`~fsae_mbs.result.Outcome`.

    Parameters
    ----------
    vehicle : Vehicle
        The car with its set-up; its tyre is ``vehicle.tyre`` (read once at load).
    track : Track
    road_friction : float, optional
        Road friction scale (1.0 the tyre's test surface); default the vehicle's road.
    **options
        Passed to :func:`simulate_lap` (start and end speeds, launch).

    Returns
    -------
    Outcome
        ``"lap"``: passed with the lap time as reason, or error (the car cannot move)
        with the message; summary :meth:`LapResult.summary`; channels ``"lap"`` (every
        point, :func:`~fsae_mbs.lapsim.channels.lap_channels`) and ``"gg_envelope"``
        (:func:`~fsae_mbs.lapsim.channels.gg_boundaries`); plots
        :func:`fsae_mbs.lapsim.plots.write_lap_plots`.
    """
    vehicle = vehicle.on_road(road_friction)
    envelope = GGVEnvelope.build(QuasiStaticCar.from_vehicle(vehicle, tyre=vehicle.tyre))
    try:
        result = simulate_lap(envelope, track, **options)
    except SimulationError as error:
        summary = {
            "track": track.name,
            "vehicle": vehicle.name,
            "setup": vehicle.setup.name,
            "road_friction": vehicle.road_friction,
        }
        return Outcome.for_vehicle("lap", vehicle, Status.ERROR, str(error), summary=summary)
    return Outcome.for_vehicle(
        "lap",
        vehicle,
        Status.PASSED,
        f"lap {result.lap_time_s:.3f} s",
        summary=result.summary(),
        channels={"lap": lap_channels(result), "gg_envelope": gg_boundaries(result)},
        plots=write_lap_plots,
    )


def steady_state_cornering_speed(model, radius_m: float, left: bool = True) -> float:
    """Highest steady speed on a circle of ``radius_m`` (for cross-checks), m/s."""
    envelope = model if isinstance(model, GGVEnvelope) else build_envelope(model)
    kappa = (1.0 if left else -1.0) / radius_m
    return float(envelope.cornering_speed(np.array([kappa]), steady=True)[0])


# -- the passes ------------------------------------------------------------------------
def _check_boundary_speeds(track: Track, start, end) -> None:
    if track.closed and (start is not None or end is not None):
        raise InputError(
            "a closed lap starts from its own periodic solution: "
            "start and end speeds apply to open tracks only",
            key="start_speed_m_per_s",
        )
    for name, value in (("start_speed_m_per_s", start), ("end_speed_m_per_s", end)):
        if value is not None and not (value >= 0.0 and math.isfinite(value)):
            raise InputError(f"{name} must be a finite speed >= 0, got {value}", key=name)


def _solve_speeds(envelope, track, v_limit, start_speed, end_speed, launch):
    """Point-wise minimum of the forward and backward passes, m/s."""
    if track.closed:
        first = int(np.argmin(v_limit))
        order = np.roll(np.arange(track.n_points), -first)
        order = np.append(order, first)  # back round to the slowest point
        ds = np.roll(track.segment_lengths_m, -first)
        v0 = v_end = float(v_limit[first])
        launch = False
    else:
        order = np.arange(track.n_points)
        ds = track.segment_lengths_m
        v0 = 0.0 if start_speed is None else float(start_speed)
        v_end = float(v_limit[-1]) if end_speed is None else float(end_speed)
        v0 = min(v0, float(v_limit[0]))
        if launch is None:
            launch = v0 == 0.0 and envelope.car.drive.powertrain.engine_inertia_kg_m2 > 0.0
    passes = _Passes(envelope, track.curvature_1_per_m[order], v_limit[order], ds)
    forward = passes.forward(v0, passes.launch(envelope) if launch else None)
    if track.closed:
        # beyond the steady cornering limit the car must brake, so the lap may arrive back
        # at its slowest point below the limit it started at: start there again (the
        # arrival from a lower start is the same to 1e-9 m/s after one more pass)
        for _ in range(CLOSING_PASSES):
            if forward[-1] >= v0 - 1e-9:
                break
            v0 = v_end = float(forward[-1])
            forward = passes.forward(v0, rejoin=forward)
    backward = passes.backward(min(v_end, float(v_limit[order][-1])))
    speed = np.minimum(forward, backward)
    if track.closed:
        out = np.empty(track.n_points)
        out[order[:-1]] = speed[:-1]
        return out
    return speed


class _Passes:
    """The forward and backward integrations, in plain Python floats for speed.

    Limits are looked up at the actual speed: ``theta = asin(v^2 |kappa| / ay_steady(v))``
    up to the steady limit, linear in ``ay`` beyond it to the largest limit, then
    bilinear interpolation in the envelope's (speed, lateral use) tables.
    """

    def __init__(self, envelope: GGVEnvelope, kappa, v_limit, ds):
        speeds = envelope.speeds_m_per_s
        self.n_speeds, self.n_theta = speeds.size, envelope.theta_rad.size
        self.inv_dv = 1.0 / (speeds[1] - speeds[0])
        self.inv_dtheta = 1.0 / (envelope.theta_rad[1] - envelope.theta_rad[0])
        self.kappa = np.abs(kappa).tolist()
        self.side = (np.asarray(kappa) < 0.0).astype(int).tolist()  # 0 left, 1 right
        sides = ("left", "right")
        self.ay_max = [envelope.ay_max_m_per_s2[side].tolist() for side in sides]
        self.ay_steady = [envelope.ay_steady_m_per_s2[side].tolist() for side in sides]
        self.tables = {
            name: [getattr(envelope, name)[side].ravel().tolist() for side in sides]
            for name in ("ax_accel_m_per_s2", "ax_brake_m_per_s2", "ax_traction_m_per_s2")
        }
        self.coast = (-envelope.coast_decel_m_per_s2).tolist()
        self.v_limit = v_limit.tolist()
        self.ds = ds.tolist()
        drive = envelope.car.drive
        self.gears = drive.gear(speeds).tolist()
        self.shift_time = drive.powertrain.shift_time_s

    def limiter(self, name: str):
        """``limit(i, v)``: the envelope's ``name`` limit at point ``i`` and speed ``v``,
        m/s^2, as a closure over plain floats (the passes' inner loop calls it)."""
        inv_dv, inv_dtheta = self.inv_dv, self.inv_dtheta
        j_top, k_top, k_lean = self.n_speeds - 2, self.n_theta - 2, self.n_theta - 1
        n_columns = self.n_theta + 1  # the theta grid, then the largest limit
        kappa, sides, ay_max_by_side = self.kappa, self.side, self.ay_max
        ay_steady_by_side = self.ay_steady
        tables, asin = self.tables[name], math.asin

        def limit(i: int, v: float) -> float:
            x = v * inv_dv
            j = int(x)
            if j > j_top:
                j = j_top
            f = x - j
            if f > 1.0:
                f = 1.0
            side = sides[i]
            steady = ay_steady_by_side[side]
            ay_steady = steady[j] + (steady[j + 1] - steady[j]) * f
            ay = v * v * kappa[i]
            if ay <= ay_steady:
                t = asin(ay / ay_steady) * inv_dtheta if ay_steady > 0.0 else 0.0
                k = int(t)
                if k > k_top:
                    k = k_top
                g = t - k
            else:  # between the steady and the largest limit, linear in ay
                largest = ay_max_by_side[side]
                span = largest[j] + (largest[j + 1] - largest[j]) * f - ay_steady
                g = (ay - ay_steady) / span if span > 0.0 else 1.0
                if g > 1.0:
                    g = 1.0
                k = k_lean
            table = tables[side]
            base = j * n_columns + k
            low = table[base] + (table[base + 1] - table[base]) * g
            base += n_columns
            high = table[base] + (table[base + 1] - table[base]) * g
            return low + (high - low) * f

        return limit

    def _coast(self, v):
        x = min(v * self.inv_dv, self.n_speeds - 1.0)
        j = min(int(x), self.n_speeds - 2)
        return self.coast[j] + (self.coast[j + 1] - self.coast[j]) * (x - j)

    def _gear(self, v):
        j = min(int(v * self.inv_dv + 0.5), self.n_speeds - 1)
        return self.gears[j]

    def forward(
        self, v0: float, prefix: list[float] | None = None, rejoin: np.ndarray | None = None
    ) -> np.ndarray:
        """Traction-, power- and shift-limited acceleration from ``v0``.

        ``prefix``: speeds already known at the first points (a launch); the pass goes on
        from the last of them. ``rejoin``: an earlier pass from a higher start; where this
        one reaches the cornering limit at a point where that one was at it too (and no
        shift is under way), the rest is that pass's: both go on from the same speed in
        the gear that speed selects (tested against the whole pass).
        """
        n = len(self.v_limit)
        accel, ds, v_limit = self.limiter("ax_accel_m_per_s2"), self.ds, self.v_limit
        coast, gear_at, within, sqrt = self._coast, self._gear, self._within_limits, math.sqrt
        out = [0.0] * n
        out[0] = v = v0
        first = 0
        if prefix:
            first = min(len(prefix), n) - 1
            out[: first + 1] = prefix[: first + 1]
            v = out[first]
        gear, cut, v_shift = gear_at(v), 0.0, 0.0
        a_next = None  # the limit at point i and speed v, where the last step found it
        for i in range(first, n - 1):
            if cut > 0.0:
                a1 = coast(v)
            else:
                a1 = accel(i, v) if a_next is None else a_next
            step = ds[i]
            w = v * v + 2.0 * a1 * step
            predicted = sqrt(w) if w > 0.0 else 0.0
            if cut > 0.0:
                a2 = coast(predicted)
            else:
                a2 = accel(i + 1, predicted)
            w = v * v + (a1 + a2) * step
            new = sqrt(w) if w > 0.0 else 0.0
            capped = new >= v_limit[i + 1]
            if capped:
                new = v_limit[i + 1]
            if cut <= 0.0:
                new, a_next = within(accel, i + 1, v, a1, new, accel(i + 1, new), step)
                capped = capped and new >= v_limit[i + 1]
            else:
                a_next = None
                cut -= 2.0 * step / (v + new) if v + new > 0.0 else cut
            new_gear = gear_at(new)
            if new_gear > gear:
                if self.shift_time > 0.0 and not capped:
                    cut = self.shift_time  # torque cut of the upshift: coast meanwhile
                gear, v_shift = new_gear, new
            elif new_gear < gear and (capped or new < DOWNSHIFT_HYSTERESIS * v_shift):
                gear = new_gear  # no gear hunting: a downshift needs a clear drop in speed
            out[i + 1] = v = new
            if rejoin is not None and capped and rejoin[i + 1] == new and cut <= 0.0:
                out[i + 2 :] = rejoin[i + 2 :]
                break
        return np.array(out)

    @staticmethod
    def _within_limits(limit, end, v, a_start, new, a_new, step, iterations=50):
        """The step's end speed, lowered where its acceleration exceeds both ends' limits,
        and the limit there (the next step's start limit).

        The predictor-corrector takes the end limit at the predicted speed; where the
        speed reached differs (above all where it is capped at a rising cornering limit,
        where the limit with the tyres' lateral grip used up is near zero), the step's
        constant acceleration ``(new^2 - v^2) / (2 ds)`` can exceed the limit at both of
        its ends. There the end speed solves the trapezoidal step itself,
        ``new^2 = v^2 + (a_start + a_end(new)) ds`` (the largest root, by bisection), so
        that the step's acceleration is the mean of the limits at the speeds reached.

        Parameters
        ----------
        limit : callable
            The :meth:`limiter` of the pass's table: ``"ax_accel_m_per_s2"`` (forward
            pass) or ``"ax_brake_m_per_s2"`` (backward pass, decelerations).
        end : int
            Point at the step's end (in the pass's direction).
        v, a_start : float
            Speed and limit at the step's start, m/s and m/s^2.
        new, a_new : float
            End speed from the predictor-corrector (capped), m/s, and the limit there,
            m/s^2.
        step : float
            Step length, m.
        """
        rate = (new * new - v * v) / (2.0 * step)
        if rate <= a_start or rate <= a_new:
            return new, a_new

        def slack(u):  # >= 0 where u is within the trapezoidal step
            return v * v + (a_start + limit(end, u)) * step - u * u

        w = v * v + 2.0 * min(a_start, a_new) * step
        low, high = math.sqrt(w) if w > 0.0 else 0.0, new
        if slack(low) >= 0.0:  # else the limits rise with speed: the smaller end limit holds
            for _ in range(iterations):
                middle = 0.5 * (low + high)
                if slack(middle) >= 0.0:
                    low = middle
                else:
                    high = middle
        return low, limit(end, low)

    def backward(self, v_end: float) -> np.ndarray:
        """Braking-limited speeds, integrated from the end towards the start."""
        n = len(self.v_limit)
        brake, ds, v_limit = self.limiter("ax_brake_m_per_s2"), self.ds, self.v_limit
        within, sqrt = self._within_limits, math.sqrt
        out = [0.0] * n
        out[-1] = v = v_end
        d1 = brake(n - 1, v)
        for i in range(n - 2, -1, -1):
            step = ds[i]
            predicted = sqrt(v * v + 2.0 * d1 * step)
            d2 = brake(i, predicted)
            new = sqrt(v * v + (d1 + d2) * step)
            if new > v_limit[i]:
                new = v_limit[i]
            new, d1 = within(brake, i, v, d1, new, brake(i, new), step)
            out[i] = v = new
        return np.array(out)

    def launch(self, envelope: GGVEnvelope, substeps: int = 10) -> list[float]:
        """Speeds from a standing start until the clutch locks (first gear).

        As the events launch: engine at ``launch_speed_rpm`` with full throttle, clutch
        fully engaged, transmitting up to its capacity. The car's acceleration is the
        smaller of the tyres' limit (``ax_traction_m_per_s2``) and the clutch torque's; the
        engine's speed follows ``J_e domega/dt = T_engine - T_clutch`` until it meets the
        wheels' speed times the first-gear ratio. ``substeps`` per track step.
        """
        car = envelope.car
        drive, pt = car.drive, car.drive.powertrain
        ratio, eta, radius = pt.overall_ratio(1), pt.driveline_efficiency, drive.wheel_radius_m
        front_wheels, _ = drive.rotating_masses_kg(0.0)
        mass = car.mass_kg + 2.0 * float(front_wheels)  # car and all four wheels
        clutch_force = pt.clutch_capacity_nm * ratio * eta / radius
        omega = pt.launch_speed_rpm * RPM
        limiter = pt.limiter_speed_rpm * RPM
        traction = self.limiter("ax_traction_m_per_s2")
        v, out = 0.0, [0.0]
        for i, step in enumerate(self.ds):
            h = step / substeps
            for _ in range(substeps):
                resistance = float(car.resistance_n(v))
                grip = traction(i, v)
                a = min(grip, (clutch_force - resistance) / mass)
                clutch = (mass * a + resistance) * radius / (ratio * eta)
                torque = float(pt.full_load_torque_nm(omega / RPM)) if omega < limiter else 0.0
                new = math.sqrt(max(v * v + 2.0 * a * h, 0.0))
                if new <= 0.0:
                    raise SimulationError("the car cannot pull away: no drive at the launch")
                omega += (torque - clutch) / pt.engine_inertia_kg_m2 * 2.0 * h / (v + new)
                v = min(new, self.v_limit[i + 1])
                if omega <= v / radius * ratio:
                    out.append(v)
                    return out  # clutch locked: the engine drives through first gear
            out.append(v)
            if i + 2 >= len(self.v_limit):
                return out
        return out


# -- outputs -----------------------------------------------------------------------------
def _step_ends(track: Track, speed: np.ndarray) -> np.ndarray:
    """Speed at the end of each step (a closed lap's last step ends at the first point)."""
    return np.roll(speed, -1)[: track.segment_lengths_m.size] if track.closed else speed[1:]


def _times(track: Track, speed: np.ndarray) -> tuple[np.ndarray, float]:
    ds = track.segment_lengths_m
    ends = _step_ends(track, speed)
    mean = 0.5 * (speed[: ds.size] + ends)
    if np.any(mean <= 0.0):
        where = float(track.s_m[int(np.argmax(mean <= 0.0))])
        raise SimulationError(
            f"the car cannot move at s = {where:.2f} m (speed 0 at both ends "
            "of a step: no drive force?)"
        )
    dt = ds / mean
    cumulative = np.concatenate([[0.0], np.cumsum(dt)])
    return cumulative[: track.n_points], float(cumulative[-1])


def _point_accelerations(track: Track, speed: np.ndarray) -> np.ndarray:
    """Mean of the constant accelerations of the steps before and after each point."""
    ds = track.segment_lengths_m
    ends = _step_ends(track, speed)
    step_acc = (ends**2 - speed[: ds.size] ** 2) / (2.0 * ds)
    if track.closed:
        return 0.5 * (step_acc + np.roll(step_acc, 1))
    before = np.concatenate([[step_acc[0]], step_acc])
    after = np.concatenate([step_acc, [step_acc[-1]]])
    return 0.5 * (before + after)


def _channels(envelope, track, speed, ax, ay, v_limit) -> dict:
    car: QuasiStaticCar = envelope.car
    state = car.corner_states(speed, ax, ay)
    forces = _tyre_forces(envelope, car, speed, ax, ay, state)
    drive = car.drive
    channels = {
        "x_m": track.x_m,
        "y_m": track.y_m,
        "curvature_1_per_m": track.curvature_1_per_m,
        "gear": drive.gear(speed),
        "engine_speed_rpm": drive.engine_speed_rpm(speed),
        "roll_deg": np.degrees(state["roll_rad"]),
        "cornering_limit_m_per_s": v_limit,
        "limit": _limit_codes(speed, v_limit, ax),
    }
    for index, corner in enumerate(CORNERS):
        code = CORNER_CODES[corner]
        limits = envelope.tyre_limits[corner]
        fz, gamma = state["fz_n"][index], state["inclination_rad"][index]
        fx, fy = forces[0][index], forces[1][index]
        channels[f"fz_{code}_n"] = fz
        channels[f"camber_{code}_deg"] = np.degrees(state["camber_rad"][index])
        channels[f"fx_{code}_n"] = fx
        channels[f"fy_{code}_n"] = fy
        channels[f"slip_angle_{code}_deg"] = np.degrees(limits.slip_angle_for(fz, gamma, fy))
        channels[f"slip_ratio_{code}"] = limits.slip_ratio_for(fz, gamma, fx)
    return channels


def _tyre_forces(envelope, car, speed, ax, ay, state):
    """Each tyre's longitudinal and lateral force (tyre axes, no steer), shape (4, n): the
    envelope's split (the drive by :func:`rear_drive_split`, the braking equally on each
    axle, the lateral force of each axle by :func:`axle_lateral_forces` and shared by its
    tyres' peaks)."""
    fz, gamma = state["fz_n"], state["inclination_rad"]
    limits = [envelope.tyre_limits[corner] for corner in CORNERS]
    lateral = np.array(
        [lim.lateral_peak_n(fz[i], gamma[i], ay >= 0.0) for i, lim in enumerate(limits)]
    )
    longitudinal = car.mass_kg * ax + car.resistance_n(speed)
    drive = np.maximum(longitudinal, 0.0)
    braking = np.minimum(longitudinal, 0.0)
    peaks = [limits[i].traction_peak_n(fz[i], gamma[i]) for i in (2, 3)]
    left, right, moment = rear_drive_split(car, drive, *peaks)
    beta = car.brake_balance_front
    fx = np.zeros_like(lateral)
    fx[0] = fx[1] = 0.5 * beta * braking
    fx[2] = left + 0.5 * (1.0 - beta) * braking
    fx[3] = right + 0.5 * (1.0 - beta) * braking
    fy = np.empty_like(lateral)
    for axle, need in enumerate(axle_lateral_forces(car, ay, moment)):
        pair = lateral[2 * axle : 2 * axle + 2]
        fy[2 * axle : 2 * axle + 2] = need * pair / np.maximum(pair.sum(axis=0), 1e-9)
    return fx, fy


def _limit_codes(speed, v_limit, ax) -> np.ndarray:
    codes = np.where(ax >= 0.0, LIMIT_CODES["acceleration"], LIMIT_CODES["braking"])
    return np.where(speed >= v_limit * (1.0 - 1e-6), LIMIT_CODES["cornering"], codes)
