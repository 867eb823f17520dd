"""Minimum-lap-time optimal control with suspension set-up parameters.

The procedure: docs/procedures.md, "Minimum-lap-time optimal control".

Frames: the track's curvilinear coordinates (arc length ``s``, lateral offset ``n``
positive left, heading relative to the centreline) and the ISO 8855 vehicle frame of
:mod:`fsae_mbs.ocp.model`; the racing line is returned in the track's ground
frame too. SI inside; results carry units in their names.

The problem: minimise the lap time ``T = integral dt/ds ds`` of the curvilinear
double-track model (:mod:`~fsae_mbs.ocp.model`) of a car model
(:class:`~fsae_mbs.ocp.car.CarModel`: the car's numbers, its tyre's forces in CasADi, the
suspension meta-models and the aero map) over a closed lap (periodic) or an open track (start
state given), transcribed by direct collocation along ``s``
(:mod:`~fsae_mbs.ocp.collocation`) and solved by IPOPT with exact derivatives from
CasADi's automatic differentiation. The static parameters (ride-height offsets and
spring-rate offsets of each axle) are decision variables when freed, constants (zero
offsets = the set-up) otherwise. A small penalty on the rates of steer and longitudinal
force along ``s`` regularises the controls (its share of the cost is reported).

Choices, as measured on the FSG track (308 m; ``benchmarks/bench_ocp.py``):

- Transcription: trapezoidal collocation on the 1 m track nodes. Radau collocation of
  degree 2 or 3 on the same nodes gives the same lap to 1 ms (6e-5) at three times the
  solve time, and halving the trapezoidal step changes it by under 1 ms: the 1 m
  trapezoidal grid is converged, and the cheapest.
- Derivatives: CasADi's AD of the model at one point, mapped over the grid and
  assembled into the NLP's sparse Jacobian and Lagrangian Hessian by constant maps
  (:mod:`~fsae_mbs.ocp.derivatives`): the same exact derivatives as expanding
  the whole NLP to SX (tested), built in 0.1 s instead of about 6 s. The per-point
  functions are compiled to C and cached (:mod:`~fsae_mbs.ocp.compiled`): the function
  evaluations of a solve on FSG took 47 s of 61 s in CasADi's virtual machine and take
  2.6 s compiled.
- Initial guess: 0.9 of the quasi-static lap's speed on the centreline with kinematic
  steer, rigid-body load transfer and slips from the axle forces. (A guess trimmed to
  steady motion at every point was tried and measured worse: it starts IPOPT at the grip
  limit; so did the full quasi-static speed, see :data:`GUESS_SPEED_SHARE`.)
  A car given as data (no FSAE vehicle) starts from a point-mass lap of its own
  friction, power and brakes (:mod:`~fsae_mbs.ocp.guess`).
- Linear solver MUMPS (SPRAL, the other one bundled, took 2.5 times longer); warm starts
  keep the given primal-dual point with a small barrier parameter
  (:data:`WARM_START_OPTIONS`).
- Local optimality: the problem is nonconvex; IPOPT returns a local optimum.

Usage::

    problem = MinimumLapTimeProblem(car_from_vehicle(vehicle), track)
    baseline = problem.solve()
    tuned = problem.solve(free=("ride_height", "spring_rate"), warm_start=baseline)

A solve that does not reach IPOPT's optimal status returns a result with
``success = False``, the solver's status and the last iterate, and ``lap_time_s = None``
(the iterate's time is in ``best_iterate_lap_time_s``); :func:`solve_min_lap_time` raises
:class:`OcpSolveError` for it unless asked not to.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from fsae_mbs.errors import InputError, SimulationError
from fsae_mbs.ocp.car import CarModel, car_from_vehicle
from fsae_mbs.ocp.collocation import build_grid, to_casadi
from fsae_mbs.ocp.derivatives import AssembledDerivatives, Layout, rate_penalty
from fsae_mbs.ocp.model import (
    CHANNEL_NAMES,
    CONTROL_NAMES,
    CONTROL_SCALE,
    CORNER_KEYS,
    EQUALITY_NAMES,
    INEQUALITY_NAMES,
    PARAMETER_NAMES,
    PARAMETER_SCALE,
    STATE_NAMES,
    STATE_SCALE,
    build_model,
)
from fsae_mbs.units import G as G_STANDARD

#: Names of the static parameters as reported, in model order (SI).
PARAMETER_KEYS = (
    "ride_height_offset_front_m",
    "ride_height_offset_rear_m",
    "spring_rate_offset_front_n_per_m",
    "spring_rate_offset_rear_n_per_m",
)
#: Groups that ``free`` may name, and the parameters each frees.
FREE_GROUPS = {"ride_height": (0, 1), "spring_rate": (2, 3)}

IPOPT_OPTIMAL = ("Solve_Succeeded",)
#: Lateral offset a car held on the centreline may take either side, m.
CENTRELINE_TOLERANCE_M = 0.01
#: Lateral accelerations (g) of the start points tried by ``steady_state_limit``.
STEADY_STATE_GUESSES_G = (1.5, 0.8, 2.2)

#: IPOPT options of every solve: MUMPS's work space 10 % above its own estimate, not
#: IPOPT's 1000 %, which it allocated and cleared at each factorisation (measured on FSG:
#: the same iterates, system time 1.37 s -> 0.06 s of an 8.8 s solve).
SOLVER_OPTIONS = {"mumps_mem_percent": 10}

#: IPOPT options of a solve from an initial guess: the barrier parameter starts at 0.01
#: instead of IPOPT's 0.1 (measured: Catalunya's F1 at 500 points converged from all four
#: guesses tried, 0.7-1.0 of the friction, in 214-433 iterations, laps 75.10-75.54 s,
#: where 0.1 failed twice and found 75.39-76.05 s; the FSAE car found faster or equal
#: optima on FSG and the autocross centreline, 20.25 s instead of 20.70 s on FSG's,
#: and 19 ms slower on the autocross racing line).
COLD_START_OPTIONS = {"mu_init": 1e-2}

#: Share of a speed trace's speed (the quasi-static lap's by default) at which the initial
#: guess drives: inside the limit, as the point-mass guess. Measured on FSG and the
#: autocross, racing line and centreline, 1 m: 0.9 found 16.815, 20.249, 37.258 and
#: 45.462 s, the best optima known or within 0.05 % of them; the full speed found 16.856,
#: 20.249, 37.739 and 45.850 s, and 0.95 found 20.552 s on the FSG centreline.
GUESS_SPEED_SHARE = 0.9

#: IPOPT options of a warm-started solve: keep the given point and multipliers (tiny
#: bound pushes) and start the barrier parameter near its end value (measured on FSG: a
#: neighbouring parameter case in 9 iterations instead of 40-48 from cold).
WARM_START_OPTIONS = {
    "warm_start_init_point": "yes",
    "mu_init": 1e-5,
    "warm_start_bound_push": 1e-9,
    "warm_start_bound_frac": 1e-9,
    "warm_start_slack_bound_push": 1e-9,
    "warm_start_slack_bound_frac": 1e-9,
    "warm_start_mult_bound_push": 1e-9,
}


class OcpSolveError(SimulationError):
    """IPOPT did not reach its optimal status; ``partial`` holds the :class:`OcpResult`."""

    def __init__(self, result: OcpResult):
        self.result = result
        super().__init__(result.message, time_s=result.solve_time_s, partial=result)


@dataclass(frozen=True)
class StaticParameterBounds:
    """Bounds of the static parameters when they are free (offsets from the set-up).

    Attributes
    ----------
    ride_height_front_m, ride_height_rear_m : (float, float)
        Static ride-height offsets, m.
    spring_rate_front_n_per_m, spring_rate_rear_n_per_m : (float, float)
        Spring (or heave-spring) rate offsets, N/m; keep them inside the range the
        meta-model was sampled on.
    """

    ride_height_front_m: tuple[float, float] = (-0.010, 0.010)
    ride_height_rear_m: tuple[float, float] = (-0.015, 0.015)
    spring_rate_front_n_per_m: tuple[float, float] = (-20_000.0, 20_000.0)
    spring_rate_rear_n_per_m: tuple[float, float] = (-20_000.0, 20_000.0)

    def as_arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds in model order (SI)."""
        pairs = (
            self.ride_height_front_m,
            self.ride_height_rear_m,
            self.spring_rate_front_n_per_m,
            self.spring_rate_rear_n_per_m,
        )
        low, high = (np.array(v, dtype=float) for v in zip(*pairs, strict=True))
        for key, lo, hi in zip(PARAMETER_KEYS, low, high, strict=True):
            if not lo <= 0.0 <= hi:
                raise InputError(f"bounds [{lo}, {hi}] must contain 0 (the set-up)", key=key)
        return low, high


@dataclass(frozen=True)
class OcpSettings:
    """Numerical settings of the transcription and the solver.

    Attributes
    ----------
    step_m : float
        Arc-length step of the grid (the track is resampled), m.
    scheme : str
        ``"trapezoidal"`` or ``"radau"`` (see :mod:`~fsae_mbs.ocp.collocation`).
    radau_degree : int
    road_friction : float, optional
        Road friction relative to the tyre's test surface (LMUX, LMUY scaling for
        PAC2002); default the car model's road (for an FSAE car ``vehicle.road_friction``).
    max_iterations : int
        IPOPT iteration limit.
    max_wall_time_s : float
        IPOPT wall-clock limit, s.
    tolerance : float
        IPOPT ``tol`` (scaled NLP error).
    linear_solver : str
        IPOPT linear solver (``"mumps"``; ``"spral"`` is bundled too).
    steer_rate_weight, force_rate_weight : float
        Penalty weights of the squared rates of steer (per 0.1 rad/m) and of the
        longitudinal force command (per kN/m), s m.
    edge_margin_m : float
        Extra clearance from each track edge beyond the car's half width, m.
    min_speed_m_per_s, max_speed_m_per_s : float, optional
        Bounds of the longitudinal speed, m/s; default the car's
        (``DoubleTrackCar.min_speed_m_per_s``, ``max_speed_m_per_s``).
    centreline : bool
        Hold the car on the centreline (within :data:`CENTRELINE_TOLERANCE_M`): the same
        path as the quasi-static lap, for comparing the two models.
    max_slip_ratio : float
        Bound of the axle slip ratios (inside the tyre file's slip range).
    max_slip_angle_rad : float
        Bound of every tyre's slip angle, rad.
    print_level : int
        IPOPT print level (0 silent, 5 verbose).
    derivatives : str
        How the NLP derivatives are made: ``"assembled"`` (per-point AD, mapped and
        assembled, see :mod:`~fsae_mbs.ocp.derivatives`; fastest), ``"expanded"``
        (CasADi differentiates the NLP expanded to SX: slow to build) or ``"casadi"``
        (CasADi differentiates the MX graph).
    compile_to_c : bool
        With ``"assembled"`` derivatives: compile the per-point functions to C with the
        system's C compiler, kept in a disk cache (:mod:`~fsae_mbs.ocp.compiled`; about
        6 s the first time for an FSAE car, nothing after). Four to eight times faster
        function evaluations than CasADi's virtual machine; the same numbers. Without a
        compiler the solve falls back to the virtual machine with a warning.
    ipopt_options : mapping
        Extra IPOPT options (without the ``ipopt.`` prefix).
    """

    step_m: float = 1.0
    scheme: str = "trapezoidal"
    radau_degree: int = 3
    road_friction: float | None = None
    max_iterations: int = 1000
    max_wall_time_s: float = 600.0
    tolerance: float = 1e-6
    linear_solver: str = "mumps"
    steer_rate_weight: float = 1e-4
    force_rate_weight: float = 1e-5
    edge_margin_m: float = 0.0
    min_speed_m_per_s: float | None = None
    max_speed_m_per_s: float | None = None
    centreline: bool = False
    max_slip_ratio: float = 0.3
    max_slip_angle_rad: float = 0.25
    print_level: int = 0
    derivatives: str = "assembled"
    compile_to_c: bool = True
    ipopt_options: Mapping[str, object] = field(default_factory=dict)


@dataclass
class OcpResult:
    """The outcome of one solve.

    Attributes
    ----------
    success : bool
        True when IPOPT reports its optimal status.
    solver_status : str
        IPOPT's return status (e.g. ``Solve_Succeeded``, ``Maximum_Iterations_Exceeded``).
    message : str
        One line for a user: the lap time, or what failed and what the iterate is.
    iterations : int
    solve_time_s, build_time_s : float
        Wall time in IPOPT (with function evaluations) and to build the NLP, s.
    lap_time_s : float or None
        The optimal lap time, s; None when the solve failed.
    best_iterate_lap_time_s : float
        Lap time of the returned iterate (meaningful only with ``success``), s.
    constraint_violation : float
        Largest scaled constraint violation of the returned iterate.
    regularisation_s : float
        The control-rate penalty in the cost, s.
    parameters : dict
        The static parameters (:data:`PARAMETER_KEYS`), SI; ``free_parameters`` lists
        those that were optimised.
    s_m : ndarray
        Arc length of every grid point, m.
    states, controls, channels : dict of ndarray
        Per-point values by name (``STATE_NAMES``, ``CONTROL_NAMES``, ``CHANNEL_NAMES``),
        SI.
    time_s : ndarray
        Elapsed time at each point, s.
    x_m, y_m : ndarray
        The racing line in the track's ground frame, m.
    """

    success: bool
    solver_status: str
    message: str
    iterations: int
    solve_time_s: float
    build_time_s: float
    lap_time_s: float | None
    best_iterate_lap_time_s: float
    constraint_violation: float
    regularisation_s: float
    parameters: dict
    free_parameters: tuple[str, ...]
    s_m: np.ndarray
    states: dict
    controls: dict
    channels: dict
    time_s: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    scheme: str = "trapezoidal"
    solution: dict = field(default_factory=dict, repr=False)

    @property
    def speed_m_per_s(self) -> np.ndarray:
        """Speed over ground at each point, m/s."""
        return self.channels["speed"]

    def summary(self) -> dict:
        """The headline figures as a JSON-ready dict."""
        return {
            "success": self.success,
            "solver_status": self.solver_status,
            "message": self.message,
            "lap_time_s": self.lap_time_s,
            "best_iterate_lap_time_s": self.best_iterate_lap_time_s,
            "solve_time_s": self.solve_time_s,
            "build_time_s": self.build_time_s,
            "iterations": self.iterations,
            "constraint_violation": self.constraint_violation,
            "regularisation_s": self.regularisation_s,
            "scheme": self.scheme,
            "points": int(self.s_m.size),
            "parameters": dict(self.parameters),
            "free_parameters": list(self.free_parameters),
        }


class MinimumLapTimeProblem:
    """The NLP of one car on one track, built once and solved many times.

    Parameters
    ----------
    car_model : CarModel
        The car (:func:`~fsae_mbs.ocp.car.car_from_vehicle` for an FSAE vehicle).
    track : Track
        The track (:func:`fsae_mbs.track.load_track`); resampled to the step.
    settings : OcpSettings, optional
        Its ``road_friction``, when given, puts the car on that road.
    bounds : StaticParameterBounds, optional

    Attributes
    ----------
    car_model : CarModel
        On the road of the problem.
    car, tyre, metamodels, aero_map
        Its parts; ``tyre`` with the road friction applied.
    """

    def __init__(
        self,
        car_model: CarModel,
        track,
        settings: OcpSettings | None = None,
        bounds: StaticParameterBounds | None = None,
    ):
        started = time.perf_counter()
        if not isinstance(car_model, CarModel):
            raise InputError(
                f"takes a CarModel, got {type(car_model).__name__} (for a Vehicle: "
                "car_from_vehicle(vehicle), or solve_min_lap_time / run_ocp)",
                key="car_model",
            )
        self.settings = settings or OcpSettings()
        self.car_model = car_model = car_model.on_road(self.settings.road_friction)
        self.bounds = bounds or StaticParameterBounds()
        self.track = track.resample(self.settings.step_m)
        self.tyre = car_model.road_tyre()
        self.aero_map = car_model.aero_map
        self.metamodels = dict(car_model.metamodels)
        self.car = car_model.car
        self.model = build_model(
            self.car, self.tyre, self.metamodels, self.aero_map, self.settings.max_slip_angle_rad
        )
        self.grid = build_grid(
            self.track.s_m,
            self.track.length_m,
            self.track.closed,
            self.settings.scheme,
            self.settings.radau_degree,
        )
        self._build_nlp()
        self.build_time_s = time.perf_counter() - started

    # -- NLP --------------------------------------------------------------------------
    def _build_nlp(self) -> None:
        grid, settings = self.grid, self.settings
        m = grid.n_points
        nx, nu, npar = len(STATE_NAMES), len(CONTROL_NAMES), len(PARAMETER_NAMES)
        n_eq, n_in = len(EQUALITY_NAMES), len(INEQUALITY_NAMES)
        layout = Layout(nx, nu, npar, m)
        point = self._point = self._scaled_point_function()
        curvature = self.track.curvature_at(grid.s_m)
        penalty = rate_penalty(
            layout,
            grid.neighbours,
            grid.neighbour_steps_m,
            {0: settings.steer_rate_weight, 1: settings.force_rate_weight},
        )
        derivatives = None
        if settings.derivatives == "assembled":
            derivatives = AssembledDerivatives(
                layout,
                point,
                n_eq,
                n_in,
                grid.defect_states,
                grid.defect_derivatives,
                grid.time_weights,
                penalty,
                curvature,
                compile_to_c=settings.compile_to_c,
            )
            point = derivatives.point
        elif settings.derivatives not in ("expanded", "casadi"):
            raise InputError(
                f"unknown derivatives option {settings.derivatives!r} "
                "(assembled, expanded, casadi)",
                key="derivatives",
            )
        w = ca.MX.sym("w", layout.n_w)
        xs = ca.reshape(w[: nx * m], nx, m)
        us = ca.reshape(w[nx * m : (nx + nu) * m], nu, m)
        args = (xs, us, ca.repmat(w[(nx + nu) * m :], 1, m), ca.DM(curvature).T)
        out = point.map(m)(*args)
        defect = xs @ to_casadi(grid.defect_states) - out[:nx, :] @ to_casadi(
            grid.defect_derivatives
        )
        g_eq, g_in = out[nx + 1 : nx + 1 + n_eq, :], out[nx + 1 + n_eq :, :]
        # the objective needs dt/ds only: a much smaller function than the whole point
        dt_ds = derivatives.point_time.map(m)(*args) if derivatives else out[nx, :]
        lap_time = dt_ds @ ca.DM(grid.time_weights)
        regularisation = 0.5 * ca.dot(w, to_casadi(penalty) @ w)
        objective = lap_time + regularisation
        g = ca.veccat(defect, g_eq, g_in)
        self._sizes = (nx, nu, npar, m)
        self._g_sizes = (defect.numel(), g_eq.numel(), g_in.numel())
        self._nlp_functions = ca.Function("lap_parts", [w], [lap_time, regularisation])
        options = {
            "print_time": False,
            "calc_lam_p": False,  # no NLP parameters (it would differentiate compiled code)
            "ipopt.print_level": settings.print_level,
            "ipopt.max_iter": settings.max_iterations,
            "ipopt.max_wall_time": settings.max_wall_time_s,
            "ipopt.tol": settings.tolerance,
            "ipopt.linear_solver": settings.linear_solver,
            "ipopt.sb": "yes",
            **{f"ipopt.{key}": value for key, value in SOLVER_OPTIONS.items()},
            **{f"ipopt.{key}": value for key, value in COLD_START_OPTIONS.items()},
            **{f"ipopt.{key}": value for key, value in settings.ipopt_options.items()},
        }
        if derivatives:
            options.update(derivatives.functions(objective, g, w))
        elif settings.derivatives == "expanded":
            options["expand"] = True
        self._nlp, self._options = {"x": w, "f": objective, "g": g}, options
        self._solver = ca.nlpsol("ocp", "ipopt", self._nlp, options)
        self._warm_solver = None
        self._lbg = np.concatenate(
            [np.zeros(self._g_sizes[0] + self._g_sizes[1]), np.full(self._g_sizes[2], -np.inf)]
        )
        self._ubg = np.zeros(sum(self._g_sizes))
        self._variable_bounds()

    def _scaled_point_function(self) -> ca.Function:
        """The model at one point in the NLP's scaled variables (SX)."""
        xs = ca.SX.sym("xs", len(STATE_NAMES))
        us = ca.SX.sym("us", len(CONTROL_NAMES))
        ps = ca.SX.sym("ps", len(PARAMETER_NAMES))
        kappa = ca.SX.sym("curvature")
        dx_ds, dt_ds, g_eq, g_in = self.model.node(
            xs * STATE_SCALE, us * CONTROL_SCALE, ps * PARAMETER_SCALE, kappa
        )
        out = ca.vertcat(dx_ds / STATE_SCALE, dt_ds, g_eq, g_in)
        return ca.Function("ocp_point", [xs, us, ps, kappa], [out])

    def _variable_bounds(self) -> None:
        nx, nu, npar, m = self._sizes
        settings, car, track = self.settings, self.car, self.track
        edge = car.half_width_m + settings.edge_margin_m
        left = track.interpolate(self.grid.s_m, track.width_left_m) - edge
        right = track.interpolate(self.grid.s_m, track.width_right_m) - edge
        if settings.centreline:
            left = right = np.full(m, CENTRELINE_TOLERANCE_M)
        if np.any(left < -right):
            where = float(self.grid.s_m[int(np.argmax(-right - left))])
            raise InputError(
                f"the track is narrower than the car ({2 * edge:.2f} m) near s = {where:.1f} m",
                file=track.source,
            )
        v_low, v_high = self.speed_range_m_per_s
        x_low = np.tile(np.array([0.0, -1.2, v_low, -8.0, -6.0])[:, None], m)
        x_high = np.tile(np.array([0.0, 1.2, v_high, 8.0, 6.0])[:, None], m)
        x_low[0], x_high[0] = -right, left
        tyre_range = self.tyre.ranges
        fz_low = max(tyre_range["fz"][0], 20.0)
        wheel_load = car.max_wheel_load_n or 6.0 * car.mass_kg * car.gravity_m_per_s2 / 4.0
        fz_high = min(tyre_range["fz"][1], wheel_load)
        slip = min(settings.max_slip_ratio, -tyre_range["kappa"][0], tyre_range["kappa"][1])
        u_low = np.array([-car.max_steer_rad, -car.max_brake_force_n, -slip, -slip, *[fz_low] * 4])
        u_high = np.array(
            [car.max_steer_rad, float(car.drive_forces_n.max()), slip, slip, *[fz_high] * 4]
        )
        self._x_bounds = (x_low / STATE_SCALE[:, None], x_high / STATE_SCALE[:, None])
        self._u_bounds = (
            np.tile((u_low / CONTROL_SCALE)[:, None], m),
            np.tile((u_high / CONTROL_SCALE)[:, None], m),
        )

    @property
    def speed_range_m_per_s(self) -> tuple[float, float]:
        """Bounds of the longitudinal speed: the settings', else the car's, m/s."""
        low, high = self.settings.min_speed_m_per_s, self.settings.max_speed_m_per_s
        return (
            self.car.min_speed_m_per_s if low is None else low,
            self.car.max_speed_m_per_s if high is None else high,
        )

    def _bounds_vector(self, free_indices, fixed_values, start_state):
        x_low, x_high = (b.copy() for b in self._x_bounds)
        if start_state is not None and self.grid.start_index is not None:
            x_low[:, self.grid.start_index] = x_high[:, self.grid.start_index] = (
                np.asarray(start_state) / STATE_SCALE
            )
        p_low_si, p_high_si = self.bounds.as_arrays()
        p_low, p_high = fixed_values.copy(), fixed_values.copy()
        for index in free_indices:
            p_low[index], p_high[index] = p_low_si[index], p_high_si[index]
        lbx = np.concatenate(
            [x_low.ravel("F"), self._u_bounds[0].ravel("F"), p_low / PARAMETER_SCALE]
        )
        ubx = np.concatenate(
            [x_high.ravel("F"), self._u_bounds[1].ravel("F"), p_high / PARAMETER_SCALE]
        )
        return lbx, ubx

    # -- solve --------------------------------------------------------------------------
    def solve(
        self,
        free: Iterable[str] = (),
        parameters: Mapping[str, float] | None = None,
        initial_guess=None,
        warm_start: OcpResult | None = None,
        start_speed_m_per_s: float | None = None,
    ) -> OcpResult:
        """Solve for the minimum lap time.

        Parameters
        ----------
        free : iterable of str
            Parameter groups to optimise: ``"ride_height"``, ``"spring_rate"``.
        parameters : mapping, optional
            Values (SI, keys of :data:`PARAMETER_KEYS`) of the parameters held fixed, and
            the start values of the free ones; default 0 (the set-up).
        initial_guess : LapResult or OcpResult, optional
            A speed trace to start from, driven at :data:`GUESS_SPEED_SHARE` of its speed
            (an OcpResult: its states and controls as they are); default the
            quasi-static lap on the centreline
            (a car model without a vehicle: a point-mass lap from its own friction,
            power and brakes, :func:`fsae_mbs.ocp.guess.point_mass_lap`).
        warm_start : OcpResult, optional
            A previous solution of this problem (primal and dual) to start from.
        start_speed_m_per_s : float, optional
            Start speed on an open track; default that of the initial guess.

        Returns
        -------
        OcpResult
            ``success`` False (with IPOPT's status and the last iterate) when IPOPT did
            not reach its optimal status.
        """
        free_names = tuple(free)
        unknown = [name for name in free_names if name not in FREE_GROUPS]
        if unknown:
            raise InputError(
                f"unknown free parameter group {unknown[0]!r} (known: {', '.join(FREE_GROUPS)})",
                key="free",
            )
        free_indices = sorted({i for name in free_names for i in FREE_GROUPS[name]})
        values = _parameter_values(parameters)
        guess = self._initial_vector(initial_guess, warm_start, values)
        start_state = None
        if self.grid.start_index is not None:
            speed = start_speed_m_per_s
            if speed is None:
                speed = float(guess[2] * STATE_SCALE[2])  # vx at the start point
            start_state = np.array([0.0, 0.0, speed, 0.0, 0.0])
        lbx, ubx = self._bounds_vector(free_indices, values, start_state)
        guess = np.clip(guess, lbx, ubx)
        arguments = {"x0": guess, "lbx": lbx, "ubx": ubx, "lbg": self._lbg, "ubg": self._ubg}
        if warm_start is not None and "lam_g" in warm_start.solution:
            arguments["lam_g0"] = warm_start.solution["lam_g"]
            arguments["lam_x0"] = warm_start.solution["lam_x"]
        started = time.perf_counter()
        solver = self._solver
        if warm_start is not None and "lam_g" in warm_start.solution:
            solver = self._warm_start_solver()
        solution = solver(**arguments)
        solve_time = time.perf_counter() - started
        stats = solver.stats()
        return self._result(
            solution, stats, solve_time, lbx, ubx, tuple(PARAMETER_KEYS[i] for i in free_indices)
        )

    def _warm_start_solver(self) -> ca.Function:
        """IPOPT started at the given primal-dual point with a small barrier parameter."""
        if self._warm_solver is None:
            options = dict(self._options)
            for key, value in WARM_START_OPTIONS.items():
                if key not in self.settings.ipopt_options:  # the user's options win
                    options[f"ipopt.{key}"] = value
            self._warm_solver = ca.nlpsol("ocp_warm", "ipopt", self._nlp, options)
        return self._warm_solver

    def study(
        self, cases: Iterable[Mapping[str, float]], free: Iterable[str] = (), initial_guess=None
    ) -> list[OcpResult]:
        """Solve a sequence of parameter cases, each warm-started from the previous one.

        Parameters
        ----------
        cases : iterable of mapping
            Fixed parameter values per case (keys of :data:`PARAMETER_KEYS`, SI).
        free : iterable of str
            Groups optimised in every case (their values in a case are start values).
        """
        results: list[OcpResult] = []
        for case in cases:
            previous = next((r for r in reversed(results) if r.success), None)
            results.append(
                self.solve(
                    free=free, parameters=case, initial_guess=initial_guess, warm_start=previous
                )
            )
        return results

    def steady_state_limit(
        self,
        curvature_1_per_m: float,
        offset_m: float = 0.0,
        parameters: Mapping[str, float] | None = None,
    ) -> dict:
        """Highest steady speed of the same model on a path of constant curvature.

        The car holds a constant lateral offset ``offset_m`` from a centreline of constant
        curvature with every state derivative zero, the same path equalities, inequalities
        and bounds as the OCP; IPOPT maximises the speed along the path. On a circular
        track the optimal-control speed must equal this limit (a check of the
        transcription).

        Parameters
        ----------
        curvature_1_per_m : float
            Centreline curvature, 1/m (positive: left turn).
        offset_m : float
            Lateral offset of the path from the centreline, m (positive left).
        parameters : mapping, optional
            Static parameters (keys of :data:`PARAMETER_KEYS`, SI); default 0.

        Returns
        -------
        dict
            ``speed_m_per_s`` (along the path), ``success``, ``solver_status`` and the
            ``states`` and ``controls`` by name (SI).
        """
        nx, nu = len(STATE_NAMES), len(CONTROL_NAMES)
        values = _parameter_values(parameters)
        y = ca.SX.sym("y", nx - 1 + nu)
        n_scaled = offset_m / STATE_SCALE[0]
        xs = ca.vertcat(n_scaled, y[: nx - 1])
        out = self._point(xs, y[nx - 1 :], values / PARAMETER_SCALE, curvature_1_per_m)
        n_eq = len(EQUALITY_NAMES)
        speed = xs[2] * STATE_SCALE[2] * ca.cos(xs[1] * STATE_SCALE[1]) - xs[3] * STATE_SCALE[
            3
        ] * ca.sin(xs[1] * STATE_SCALE[1])
        g = ca.vertcat(out[:nx], out[nx + 1 : nx + 1 + n_eq], out[nx + 1 + n_eq :])
        solver = ca.nlpsol(
            "steady",
            "ipopt",
            {"x": y, "f": -speed / 10.0, "g": g},
            {
                "print_time": False,
                "ipopt.print_level": 0,
                "ipopt.sb": "yes",
                "ipopt.tol": 1e-10,
                "ipopt.max_iter": 500,
            },
        )
        radius = 1.0 / max(abs(curvature_1_per_m), 1e-6)
        low = np.concatenate([self._x_bounds[0][1:, 0], self._u_bounds[0][:, 0]])
        high = np.concatenate([self._x_bounds[1][1:, 0], self._u_bounds[1][:, 0]])
        n_in = len(INEQUALITY_NAMES)
        bounds = {
            "lbx": low,
            "ubx": high,
            "ubg": np.zeros(nx + n_eq + n_in),
            "lbg": np.r_[np.zeros(nx + n_eq), np.full(n_in, -np.inf)],
        }
        for lateral_g in STEADY_STATE_GUESSES_G:  # a nonconvex NLP: retry from other starts
            guess_speed = np.array([min(math.sqrt(lateral_g * G_STANDARD * radius), 25.0)])
            states, controls = centreline_guess(
                self.car, _Circle(curvature_1_per_m), np.zeros(1), guess_speed, self.aero_map
            )
            y0 = np.concatenate([states[1:, 0] / STATE_SCALE[1:], controls[:, 0] / CONTROL_SCALE])
            result = solver(x0=np.clip(y0, low, high), **bounds)
            stats = solver.stats()
            if stats["success"]:
                break
        y_opt = np.array(result["x"]).ravel()
        state_values = np.r_[offset_m, y_opt[: nx - 1] * STATE_SCALE[1:]]
        control_values = y_opt[nx - 1 :] * CONTROL_SCALE
        return {
            "speed_m_per_s": float(-result["f"]) * 10.0,
            "success": bool(stats["success"]),
            "solver_status": str(stats["return_status"]),
            "states": dict(zip(STATE_NAMES, state_values, strict=True)),
            "controls": dict(zip(CONTROL_NAMES, control_values, strict=True)),
        }

    # -- initial guess ----------------------------------------------------------------------
    def _initial_vector(self, initial_guess, warm_start, values) -> np.ndarray:
        if warm_start is not None:
            if warm_start.solution.get("x") is None or warm_start.solution["x"].size != self._n_w:
                raise InputError("warm start comes from a different problem (grid or scheme)")
            w = np.array(warm_start.solution["x"], dtype=float)
            w[-len(PARAMETER_NAMES) :] = values / PARAMETER_SCALE
            return w
        if isinstance(initial_guess, OcpResult):
            states, controls = self._interpolate_result(initial_guess)
        else:
            speed = self._guess_speed(initial_guess)
            states, controls = centreline_guess(
                self.car, self.track, self.grid.s_m, speed, self.aero_map
            )
        return np.concatenate(
            [
                (states / STATE_SCALE[:, None]).ravel("F"),
                (controls / CONTROL_SCALE[:, None]).ravel("F"),
                values / PARAMETER_SCALE,
            ]
        )

    def _interpolate_result(self, result: OcpResult) -> tuple[np.ndarray, np.ndarray]:
        """States and controls of another solution (other grid or scheme) on this grid."""
        s_new = self.grid.s_m

        def along(values):
            if self.track.closed:
                return np.interp(s_new, result.s_m, values, period=self.track.length_m)
            return np.interp(s_new, result.s_m, values)

        states = np.vstack([along(result.states[name]) for name in STATE_NAMES])
        controls = np.vstack([along(result.controls[name]) for name in CONTROL_NAMES])
        return states, controls

    @property
    def _n_w(self) -> int:
        nx, nu, npar, m = self._sizes
        return (nx + nu) * m + npar

    def _guess_speed(self, initial_guess) -> np.ndarray:
        share = GUESS_SPEED_SHARE
        if initial_guess is None and self.car_model.vehicle is None:
            from fsae_mbs.ocp.guess import point_mass_lap

            # inside the limit already (its own share of the friction)
            initial_guess, share = point_mass_lap(self, self.grid.s_m), 1.0
        elif initial_guess is None:
            initial_guess = quasi_static_lap(self.car_model.vehicle, self.track)
        s = np.asarray(initial_guess.s_m, dtype=float)
        v = np.asarray(initial_guess.speed_m_per_s, dtype=float)
        if self.track.closed:
            period = self.track.length_m
            return share * np.interp(self.grid.s_m % period, s, v, period=period)
        return share * np.interp(self.grid.s_m, s, v)

    # -- result -----------------------------------------------------------------------------
    def _result(self, solution, stats, solve_time, lbx, ubx, free) -> OcpResult:
        nx, nu, npar, m = self._sizes
        w = np.array(solution["x"]).ravel()
        g = np.array(solution["g"]).ravel()
        status = str(stats.get("return_status", "unknown"))
        success = bool(stats.get("success", False)) and status in IPOPT_OPTIMAL
        states = w[: nx * m].reshape((nx, m), order="F") * STATE_SCALE[:, None]
        controls = w[nx * m : (nx + nu) * m].reshape((nu, m), order="F") * CONTROL_SCALE[:, None]
        params = w[-npar:] * PARAMETER_SCALE
        lap_time, regularisation = (float(v) for v in self._nlp_functions(w))
        violation = _violation(g, self._lbg, self._ubg, w, lbx, ubx)
        channels = np.array(
            self.model.channels.map(m)(
                states,
                controls,
                ca.repmat(params, 1, m),
                self.track.curvature_at(self.grid.s_m).reshape(1, -1),
            )
        )
        iterations = int(stats.get("iter_count", -1))
        message = (
            f"optimal lap {lap_time:.3f} s after {iterations} IPOPT iterations"
            if success
            else f"IPOPT stopped with status {status} after {iterations} iterations; the "
            f"returned iterate (lap {lap_time:.3f} s, constraint violation {violation:.2e}) "
            "is not an optimal lap"
        )
        time_s = self._elapsed_time(states, controls, params)
        x_line, y_line = self._racing_line(states[0])
        return OcpResult(
            success=success,
            solver_status=status,
            message=message,
            iterations=iterations,
            solve_time_s=solve_time,
            build_time_s=self.build_time_s,
            lap_time_s=lap_time if success else None,
            best_iterate_lap_time_s=lap_time,
            constraint_violation=violation,
            regularisation_s=regularisation,
            parameters=dict(zip(PARAMETER_KEYS, (float(v) for v in params), strict=True)),
            free_parameters=free,
            s_m=self.grid.s_m.copy(),
            states=dict(zip(STATE_NAMES, states, strict=True)),
            controls=dict(zip(CONTROL_NAMES, controls, strict=True)),
            channels=dict(zip(CHANNEL_NAMES, channels, strict=True)),
            time_s=time_s,
            x_m=x_line,
            y_m=y_line,
            scheme=self.grid.scheme,
            solution={
                "x": w,
                "lam_g": np.array(solution["lam_g"]).ravel(),
                "lam_x": np.array(solution["lam_x"]).ravel(),
            },
        )

    def _elapsed_time(self, states, controls, params) -> np.ndarray:
        m = self.grid.n_points
        _, dt_ds, _, _ = self.model.node.map(m)(
            states,
            controls,
            ca.repmat(params, 1, m),
            self.track.curvature_at(self.grid.s_m).reshape(1, -1),
        )
        rate = np.array(dt_ds).ravel()
        gaps = np.diff(self.grid.s_m)
        return np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * gaps)])

    def _racing_line(self, offset) -> tuple[np.ndarray, np.ndarray]:
        x, y = self.track.position_at(self.grid.s_m)
        heading = self.track.heading_at(self.grid.s_m)
        return x - offset * np.sin(heading), y + offset * np.cos(heading)


class _Circle:
    """The curvature look-up of a constant-curvature path (for the steady-state guess)."""

    closed = False

    def __init__(self, curvature_1_per_m: float):
        self.curvature = float(curvature_1_per_m)

    def curvature_at(self, s_m):
        return np.full(np.shape(s_m), self.curvature)


def _violation(g, lbg, ubg, w, lbx, ubx) -> float:
    g_violation = np.maximum(lbg - g, 0.0) + np.maximum(g - ubg, 0.0)
    x_violation = np.maximum(lbx - w, 0.0) + np.maximum(w - ubx, 0.0)
    return float(max(np.max(g_violation, initial=0.0), np.max(x_violation, initial=0.0)))


def _parameter_values(parameters) -> np.ndarray:
    values = np.zeros(len(PARAMETER_KEYS))
    for key, value in dict(parameters or {}).items():
        if key not in PARAMETER_KEYS:
            raise InputError(f"unknown parameter (known: {', '.join(PARAMETER_KEYS)})", key=key)
        if not math.isfinite(float(value)):
            raise InputError(f"{value!r} is not a finite number", key=key)
        values[PARAMETER_KEYS.index(key)] = float(value)
    return values


def quasi_static_lap(vehicle, track):
    """The quasi-static lap on the centreline (:func:`fsae_mbs.lapsim.simulate_lap`)."""
    from fsae_mbs.lapsim.lap import simulate_lap

    return simulate_lap(vehicle, track)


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


def as_car_model(vehicle_or_car, **options) -> CarModel:
    """A :class:`CarModel` as it is, the one of an FSAE vehicle (``car_from_vehicle``
    with ``options``: ``metamodels``, ``aero_map``, ``geometry``) or of a double-track car
    given as data (``car_from_double_track``, options ``case``, ``road_friction``)."""
    if isinstance(vehicle_or_car, CarModel):
        if options:
            raise InputError(f"{', '.join(options)}: give them in the CarModel itself")
        return vehicle_or_car
    from fsae_mbs.vehicle.double_track import DoubleTrackVehicle

    if isinstance(vehicle_or_car, DoubleTrackVehicle):
        from fsae_mbs.ocp.double_track import car_from_double_track

        return car_from_double_track(vehicle_or_car, **options)
    return car_from_vehicle(vehicle_or_car, **options)


def solve_min_lap_time(
    vehicle_or_car,
    track,
    free: Iterable[str] = (),
    settings: OcpSettings | None = None,
    raise_on_failure: bool = True,
    bounds: StaticParameterBounds | None = None,
    **options,
) -> OcpResult:
    """Build and solve the minimum-lap-time problem once (see :class:`MinimumLapTimeProblem`).

    Parameters
    ----------
    vehicle_or_car : Vehicle or CarModel
        A vehicle becomes ``car_from_vehicle(vehicle, **options)``.

    Raises
    ------
    OcpSolveError
        When IPOPT does not reach its optimal status and ``raise_on_failure`` is True; its
        ``partial`` is the result with the status and the last iterate.
    """
    car_model = as_car_model(vehicle_or_car, **options)
    problem = MinimumLapTimeProblem(car_model, track, settings, bounds)
    result = problem.solve(free=free)
    if raise_on_failure and not result.success:
        raise OcpSolveError(result)
    return result


__all__ = [
    "CORNER_KEYS",
    "EQUALITY_NAMES",
    "INEQUALITY_NAMES",
    "PARAMETER_KEYS",
    "MinimumLapTimeProblem",
    "OcpResult",
    "OcpSettings",
    "OcpSolveError",
    "StaticParameterBounds",
    "as_car_model",
    "centreline_guess",
    "solve_min_lap_time",
]
