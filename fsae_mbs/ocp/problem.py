"""Minimum-lap-time optimal control with suspension set-up parameters: build once, solve.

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
(:mod:`~fsae_mbs.ocp.transcription`, :mod:`~fsae_mbs.ocp.collocation`) and solved by
IPOPT with exact derivatives from CasADi's automatic differentiation. The static
parameters (ride-height offsets and spring-rate offsets of each axle,
:mod:`~fsae_mbs.ocp.settings`) are decision variables when freed, constants (zero
offsets = the set-up) otherwise. A small penalty on the rates of steer and longitudinal
force along ``s`` regularises the controls (its share of the cost is reported). The
answer: :class:`~fsae_mbs.ocp.result.OcpResult`.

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
  limit; so did the full quasi-static speed, see
  :data:`~fsae_mbs.ocp.guess.GUESS_SPEED_SHARE`.) A car given as data (no FSAE vehicle)
  starts from a point-mass lap of its own friction, power and brakes
  (:mod:`~fsae_mbs.ocp.guess`).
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
:class:`~fsae_mbs.ocp.result.OcpSolveError` for it unless asked not to.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping

import casadi as ca
import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.ocp.car import CarModel, car_from_vehicle
from fsae_mbs.ocp.collocation import build_grid
from fsae_mbs.ocp.double_track import car_from_double_track
from fsae_mbs.ocp.guess import centreline_guess, guess_speed, interpolated_solution
from fsae_mbs.ocp.model import PARAMETER_NAMES, PARAMETER_SCALE, STATE_SCALE, build_model
from fsae_mbs.ocp.result import OcpResult, OcpSolveError, read_solution
from fsae_mbs.ocp.settings import (
    PARAMETER_KEYS,
    OcpSettings,
    StaticParameterBounds,
    free_parameter_indices,
    parameter_values,
)
from fsae_mbs.ocp.steady_state import steady_state_limit
from fsae_mbs.ocp.transcription import LapTranscription
from fsae_mbs.vehicle.double_track import DoubleTrackVehicle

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
    transcription : LapTranscription
        The NLP (:mod:`~fsae_mbs.ocp.transcription`).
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
        self.settings = settings = settings or OcpSettings()
        self.car_model = car_model = car_model.on_road(settings.road_friction)
        self.bounds = bounds or StaticParameterBounds()
        self.track = track.resample(settings.step_m)
        self.tyre = car_model.road_tyre()
        self.aero_map = car_model.aero_map
        self.metamodels = dict(car_model.metamodels)
        self.car = car_model.car
        self.model = build_model(
            self.car, self.tyre, self.metamodels, self.aero_map, settings.max_slip_angle_rad
        )
        self.grid = build_grid(
            self.track.s_m,
            self.track.length_m,
            self.track.closed,
            settings.scheme,
            settings.radau_degree,
        )
        self.transcription = LapTranscription(
            self.model, self.car, self.tyre, self.track, self.grid, settings
        )
        self._options = {**ipopt_options(settings), **self.transcription.derivative_options}
        self._solver = ca.nlpsol("ocp", "ipopt", self.transcription.nlp, self._options)
        self._warm_solver = None
        self.build_time_s = time.perf_counter() - started

    @property
    def speed_range_m_per_s(self) -> tuple[float, float]:
        """Bounds of the longitudinal speed: the settings', else the car's, m/s."""
        return self.settings.speed_range_m_per_s(self.car)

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
            Values (SI, keys of :data:`~fsae_mbs.ocp.settings.PARAMETER_KEYS`) of the
            parameters held fixed, and the start values of the free ones; default 0 (the
            set-up).
        initial_guess : LapResult or OcpResult, optional
            A speed trace to start from, driven at
            :data:`~fsae_mbs.ocp.guess.GUESS_SPEED_SHARE` of its speed (an OcpResult: its
            states and controls as they are); default the quasi-static lap on the
            centreline (a car model without a vehicle: a point-mass lap from its own
            friction, power and brakes, :func:`fsae_mbs.ocp.guess.point_mass_lap`).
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
        free_indices = free_parameter_indices(free)
        values = parameter_values(parameters)
        guess = self._initial_vector(initial_guess, warm_start, values)
        start_state = None
        if self.grid.start_index is not None:
            speed = start_speed_m_per_s
            if speed is None:
                speed = float(guess[2] * STATE_SCALE[2])  # vx at the start point
            start_state = np.array([0.0, 0.0, speed, 0.0, 0.0])
        transcription = self.transcription
        lbx, ubx = transcription.bounds_vector(
            free_indices, values, self.bounds.as_arrays(), start_state
        )
        guess = np.clip(guess, lbx, ubx)
        arguments = {
            "x0": guess,
            "lbx": lbx,
            "ubx": ubx,
            "lbg": transcription.lbg,
            "ubg": transcription.ubg,
        }
        warm = warm_start is not None and "lam_g" in warm_start.solution
        if warm:
            arguments["lam_g0"] = warm_start.solution["lam_g"]
            arguments["lam_x0"] = warm_start.solution["lam_x"]
        started = time.perf_counter()
        solver = self._warm_start_solver() if warm else self._solver
        solution = solver(**arguments)
        solve_time = time.perf_counter() - started
        free_keys = tuple(PARAMETER_KEYS[i] for i in free_indices)
        stats = solver.stats()
        return read_solution(
            transcription, solution, stats, solve_time, self.build_time_s, lbx, ubx, free_keys
        )

    def _warm_start_solver(self) -> ca.Function:
        """IPOPT started at the given primal-dual point with a small barrier parameter."""
        if self._warm_solver is None:
            options = dict(self._options)
            for key, value in WARM_START_OPTIONS.items():
                if key not in self.settings.ipopt_options:  # the user's options win
                    options[f"ipopt.{key}"] = value
            self._warm_solver = ca.nlpsol("ocp_warm", "ipopt", self.transcription.nlp, options)
        return self._warm_solver

    def study(
        self, cases: Iterable[Mapping[str, float]], free: Iterable[str] = (), initial_guess=None
    ) -> list[OcpResult]:
        """Solve a sequence of parameter cases, each warm-started from the previous one.

        Parameters
        ----------
        cases : iterable of mapping
            Fixed parameter values per case (keys of
            :data:`~fsae_mbs.ocp.settings.PARAMETER_KEYS`, SI).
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
        """Highest steady speed of the same model on a path of constant curvature (see
        :func:`fsae_mbs.ocp.steady_state.steady_state_limit`): ``speed_m_per_s``,
        ``success``, ``solver_status``, ``states`` and ``controls`` (SI)."""
        return steady_state_limit(
            self.transcription, self.aero_map, curvature_1_per_m, offset_m, parameters
        )

    # -- initial guess ----------------------------------------------------------------------
    def _initial_vector(self, initial_guess, warm_start, values) -> np.ndarray:
        """The scaled start point ``w``: the warm start's with ``values`` (SI) as its
        parameters, or the initial guess's states and controls."""
        transcription = self.transcription
        if warm_start is not None:
            x = warm_start.solution.get("x")
            if x is None or x.size != transcription.n_w:
                raise InputError("warm start comes from a different problem (grid or scheme)")
            w = np.array(x, dtype=float)
            w[-len(PARAMETER_NAMES) :] = values / PARAMETER_SCALE
            return w
        if isinstance(initial_guess, OcpResult):
            states, controls = interpolated_solution(initial_guess, self.grid.s_m, self.track)
        else:
            speed = guess_speed(self, initial_guess)
            states, controls = centreline_guess(
                self.car, self.track, self.grid.s_m, speed, self.aero_map
            )
        return transcription.pack(states, controls, values)


def ipopt_options(settings: OcpSettings) -> dict:
    """:func:`casadi.nlpsol` options of a solve from an initial guess: the settings',
    :data:`SOLVER_OPTIONS`, :data:`COLD_START_OPTIONS`, then the user's IPOPT options."""
    return {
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


def as_car_model(vehicle_or_car, **options) -> CarModel:
    """A :class:`CarModel` as it is, the one of an FSAE vehicle (``car_from_vehicle``
    with ``options``: ``metamodels``, ``aero_map``, ``geometry``) or of a double-track car
    given as data (``car_from_double_track``, options ``case``, ``road_friction``)."""
    if isinstance(vehicle_or_car, CarModel):
        if options:
            raise InputError(f"{', '.join(options)}: give them in the CarModel itself")
        return vehicle_or_car

    if isinstance(vehicle_or_car, DoubleTrackVehicle):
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


__all__ = ["MinimumLapTimeProblem", "as_car_model", "ipopt_options", "solve_min_lap_time"]
