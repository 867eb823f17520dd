""":func:`run_ocp`: the minimum-lap-time lap as an :class:`~fsae_mbs.result.Outcome`.

Its summary holds the solve's figures with units in the keys (``lap_time_s``,
``solve_time_s``); its status is passed when IPOPT reached its optimal status, error
otherwise, with the solver's message as reason. The command line around it:
:mod:`fsae_mbs.cli.ocp_command`.
"""

from __future__ import annotations

import functools

from fsae_mbs.errors import require_extra
from fsae_mbs.ocp.line import write_racing_line
from fsae_mbs.ocp.plots import write_outcome_plots
from fsae_mbs.result import Outcome, Status, vehicle_hashes

#: Parameter groups ``--free`` may name (:data:`fsae_mbs.ocp.settings.FREE_GROUPS`).
FREE_CHOICES = ("ride_height", "spring_rate")
#: The figures of one solve in a report (keys of :meth:`OcpResult.summary`).
SOLVE_KEYS = (
    "success",
    "solver_status",
    "message",
    "lap_time_s",
    "best_iterate_lap_time_s",
    "solve_time_s",
    "iterations",
    "constraint_violation",
    "regularisation_s",
    "scheme",
    "points",
    "parameters",
    "free_parameters",
)


def run_ocp(
    vehicle_or_car, track, free=(), settings=None, initial_guess=None, line_out=None, **car_options
):
    """Solve the minimum-lap-time problem and return an :class:`~fsae_mbs.result.Outcome`.

    Parameters
    ----------
    vehicle_or_car : Vehicle or CarModel
        A vehicle becomes ``car_from_vehicle(vehicle, **car_options)``.
    track : Track
    free : iterable of str
        Parameter groups to optimise (``"ride_height"``, ``"spring_rate"``); with any, the
        set-up's own solve is reported as ``baseline`` and the gain against it.
    settings : OcpSettings, optional
    initial_guess : LapResult or OcpResult, optional
        Default the quasi-static lap on the centreline (a car model without a vehicle: a
        point-mass lap, :func:`fsae_mbs.ocp.guess.point_mass_lap`).
    line_out : path-like, optional
        Write the optimal racing line there as a track CSV; with a vehicle, the
        quasi-static lap on that line is reported (``quasi_static_on_line_lap_time_s``).

    Returns
    -------
    Outcome
        ``"ocp"``: passed when IPOPT reached its optimal status, error otherwise, the
        solver's message as reason; summary: track, vehicle, set-up, road, build time, the
        solve's figures (:data:`SOLVE_KEYS`), the quasi-static lap and the margin to it,
        the meta-models' fit errors; plots :func:`fsae_mbs.ocp.plots.write_outcome_plots`.
    """
    require_extra("casadi", "ocp")
    from fsae_mbs.lapsim.lap import simulate_lap  # lazy: scipy
    from fsae_mbs.ocp.problem import MinimumLapTimeProblem, as_car_model  # lazy: casadi, scipy

    problem = MinimumLapTimeProblem(as_car_model(vehicle_or_car, **car_options), track, settings)
    car = problem.car_model
    quasi_static = None
    if car.vehicle is not None:
        quasi_static = simulate_lap(car.vehicle, problem.track)
    guess = initial_guess if initial_guess is not None else quasi_static
    groups = tuple(free)
    baseline = problem.solve(initial_guess=guess)
    result = baseline
    summary = {
        "track": track.name,
        "vehicle": car.name,
        "setup": car.setup_name,
        "road_friction": car.road_friction,
        "build_time_s": problem.build_time_s,
    }
    if groups:
        result = problem.solve(
            free=groups, warm_start=baseline if baseline.success else None, initial_guess=guess
        )
        summary["baseline"] = _solve_summary(baseline)
        summary["lap_time_gain_s"] = (
            baseline.lap_time_s - result.lap_time_s if baseline.success and result.success else None
        )
    summary.update(_solve_summary(result))
    if quasi_static is not None:
        summary["quasi_static_lap_time_s"] = quasi_static.lap_time_s
        summary["margin_to_quasi_static_s"] = (
            quasi_static.lap_time_s - result.lap_time_s if result.success else None
        )
    if line_out is not None and result.success:
        summary.update(_line_summary(result, problem, car, line_out))
    summary["metamodel_fit"] = {
        axle: meta.fit_errors() for axle, meta in problem.metamodels.items()
    }
    hashes = vehicle_hashes(car.vehicle) if car.vehicle is not None else {}
    return Outcome(
        "ocp",
        Status.PASSED if result.success else Status.ERROR,
        result.message,
        summary=summary,
        plots=functools.partial(write_outcome_plots, result, problem.track, quasi_static),
        **hashes,
    )


def _line_summary(result, problem, car, line_out) -> dict:
    """Write the racing line; the quasi-static lap on it and its gap to the OCP lap."""
    from fsae_mbs.track import load_track  # lazy: scipy

    path = write_racing_line(result, problem.track, line_out)
    out = {"line_out": str(path)}
    if car.vehicle is not None:
        from fsae_mbs.lapsim.lap import simulate_lap  # lazy: scipy

        on_line = simulate_lap(car.vehicle, load_track(path)).lap_time_s
        out["quasi_static_on_line_lap_time_s"] = on_line
        out["margin_to_quasi_static_on_line_s"] = on_line - result.lap_time_s
    return out


def _solve_summary(result) -> dict:
    summary = result.summary()
    return {key: summary[key] for key in SOLVE_KEYS}
