"""What ``fsae-mbs ocp`` does, and :func:`run_ocp`: the minimum-lap-time lap as an Outcome.

The report is the :class:`~fsae_mbs.result.Outcome`'s JSON: the solve's figures with units
in the keys (``lap_time_s``, ``solve_time_s``), ``status`` (passed when IPOPT reached its
optimal status, error otherwise), ``reason`` (the solver's message) and the hashes.
"""

from __future__ import annotations

import functools

from fsae_mbs.errors import require_extra
from fsae_mbs.result import Outcome, Status, vehicle_hashes

#: Parameter groups ``--free`` may name (:data:`fsae_mbs.ocp.problem.FREE_GROUPS`).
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
    from fsae_mbs.lapsim.lap import simulate_lap
    from fsae_mbs.ocp.plots import write_outcome_plots
    from fsae_mbs.ocp.problem import MinimumLapTimeProblem, as_car_model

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


def run_ocp_command(
    track_path,
    vehicle_dir,
    setup_path=None,
    free="",
    road_friction=None,
    step_m=1.0,
    scheme="trapezoidal",
    plot_dir=None,
    centreline=False,
    line_out=None,
) -> dict:
    """Solve and report (the ``fsae-mbs ocp`` command without the printing).

    Parameters
    ----------
    centreline : bool
        Hold the car on the centreline (``OcpSettings.centreline``).
    line_out : path-like, optional
        Write the optimal racing line there as a track CSV (:mod:`fsae_mbs.ocp.line`); for
        an FSAE car the report then has the quasi-static lap on that line too.

    Returns
    -------
    dict
        The outcome's JSON (:func:`run_ocp`) with ``plots`` written when ``plot_dir``:
        the PNG files; the folder also gets the outcome's ``summary.json``.
    """
    from fsae_mbs.io.double_track import DoubleTrackVehicle
    from fsae_mbs.io.vehicle_toml import load_vehicle
    from fsae_mbs.ocp.problem import OcpSettings
    from fsae_mbs.track import load_track

    groups = parse_free(free)
    require_extra("casadi", "ocp")
    track = load_track(track_path, step_m=step_m)
    vehicle = load_vehicle(vehicle_dir, setup=setup_path)
    if isinstance(vehicle, DoubleTrackVehicle):
        from fsae_mbs.ocp.double_track import car_from_double_track

        car = car_from_double_track(vehicle, road_friction=road_friction or 1.0)
    else:
        car = vehicle.on_road(road_friction)
    settings = OcpSettings(step_m=step_m, scheme=scheme, centreline=centreline)
    outcome = run_ocp(car, track, groups, settings, line_out=line_out)
    report = outcome.to_json()
    if plot_dir is not None:
        files = outcome.save(plot_dir)
        report["plots"] = [str(path) for path in files if path.suffix == ".png"]
    return report


def _line_summary(result, problem, car, line_out) -> dict:
    """Write the racing line; the quasi-static lap on it and its gap to the OCP lap."""
    from fsae_mbs.ocp.line import write_racing_line
    from fsae_mbs.track import load_track

    path = write_racing_line(result, problem.track, line_out)
    out = {"line_out": str(path)}
    if car.vehicle is not None:
        from fsae_mbs.lapsim.lap import simulate_lap

        on_line = simulate_lap(car.vehicle, load_track(path)).lap_time_s
        out["quasi_static_on_line_lap_time_s"] = on_line
        out["margin_to_quasi_static_on_line_s"] = on_line - result.lap_time_s
    return out


def parse_free(text: str) -> tuple[str, ...]:
    """The ``--free`` list as a tuple of group names (InputError for an unknown one)."""
    from fsae_mbs.errors import InputError

    names = tuple(name.strip() for name in text.split(",") if name.strip())
    for name in names:
        if name not in FREE_CHOICES:
            raise InputError(
                f"unknown free parameter {name!r} (choose from {', '.join(FREE_CHOICES)})",
                key="--free",
            )
    return names


def _solve_summary(result) -> dict:
    summary = result.summary()
    return {key: summary[key] for key in SOLVE_KEYS}


def format_report(report: dict) -> str:
    """Human-readable lines of a report."""
    lines = [f"{report['track']} / {report['vehicle']} ({report['setup']}): {report['message']}"]
    if report["success"]:
        lines.append(f"  lap time              {report['lap_time_s']:.3f} s")
    lines.append(
        f"  solver                {report['solver_status']}, {report['iterations']} "
        f"iterations, {report['solve_time_s']:.2f} s (+ {report['build_time_s']:.2f} s "
        "set-up)"
    )
    if "baseline" in report:
        base = report["baseline"]
        text = f"{base['lap_time_s']:.3f} s" if base["success"] else base["solver_status"]
        lines.append(f"  baseline set-up       {text}")
        if report.get("lap_time_gain_s") is not None:
            lines.append(f"  gain                  {report['lap_time_gain_s'] * 1e3:.1f} ms")
    for key, value in report["parameters"].items():
        lines.append(f"  {key:<34s} {value:.6g}")
    if "quasi_static_lap_time_s" in report:
        quasi_static = report["quasi_static_lap_time_s"]
        lines.append(f"  quasi-static lap      {quasi_static:.3f} s (centreline)")
    if "quasi_static_on_line_lap_time_s" in report:
        on_line = report["quasi_static_on_line_lap_time_s"]
        lines.append(f"  quasi-static lap      {on_line:.3f} s (on the racing line)")
    if "line_out" in report:
        lines.append(f"  racing line written   {report['line_out']}")
    for axle, errors in report["metamodel_fit"].items():
        lines.append(
            f"  meta-model {axle:<6s}     ride height RMS {errors['ride_height_rms_mm']:.2f} "
            f"mm (max {errors['ride_height_max_mm']:.2f}), roll RMS "
            f"{errors['roll_rms_deg']:.3f} deg (max {errors['roll_max_deg']:.3f})"
        )
    return "\n".join(lines)
