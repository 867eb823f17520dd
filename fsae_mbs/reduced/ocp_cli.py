"""``fsae-mbs ocp``: minimum-lap-time optimal control from the command line.

Only argparse is imported at module level (the ``fsae-mbs`` rule); CasADi and the models
load inside the handler. Frame and units: as :mod:`fsae_mbs.reduced.ocp`; the report's
keys carry their units.
"""

from __future__ import annotations

import argparse

FREE_CHOICES = ("ride_height", "spring_rate")


def register(subparsers) -> None:
    """Add the ``ocp`` subcommand to the ``fsae-mbs`` parser."""
    parser = subparsers.add_parser(
        "ocp",
        help="minimum-lap-time optimal control (racing line, controls, set-up offsets)",
        description=(
            "Minimum-lap-time optimal control of a curvilinear double-track model with "
            "PAC2002 tyres, a quadratic suspension meta-model and the vehicle's aero map, "
            "solved by CasADi/IPOPT. With --free, ride-height and/or spring-rate offsets "
            "are optimised together with the trajectory and the gain against the set-up's "
            "own values is reported."
        ),
    )
    from fsae_mbs.reduced.cli import add_common_arguments

    add_common_arguments(parser, step_m=1.0, step_help="grid step along the track")
    parser.add_argument(
        "--free",
        metavar="LIST",
        default="",
        help="comma-separated static parameters to optimise: ride_height, spring_rate",
    )
    parser.add_argument(
        "--scheme",
        choices=("trapezoidal", "radau"),
        default="trapezoidal",
        help="collocation scheme (default trapezoidal)",
    )
    parser.set_defaults(handler=_run)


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


def run_ocp_command(
    track_path,
    vehicle_dir,
    setup_path=None,
    free="",
    road_friction=None,
    step_m=1.0,
    scheme="trapezoidal",
    plot_dir=None,
) -> dict:
    """Solve and report (the ``fsae-mbs ocp`` command without the printing).

    Returns
    -------
    dict
        JSON-ready report: ``lap_time_s`` (None unless optimal), ``solve_time_s``,
        ``solver_status``, ``iterations``, ``parameters`` and, with free parameters, the
        ``baseline`` solve and ``lap_time_gain_s``; the quasi-static lap on the centreline
        and the margin to it; the meta-model fit errors; ``plots`` written.
    """
    from fsae_mbs.errors import require_extra
    from fsae_mbs.io.vehicle_toml import load_vehicle
    from fsae_mbs.reduced.lapsim import simulate_lap

    require_extra("casadi", "ocp")
    from fsae_mbs.reduced.ocp import MinimumLapTimeProblem, OcpSettings
    from fsae_mbs.reduced.track import load_track

    groups = parse_free(free)
    vehicle = load_vehicle(vehicle_dir, setup=setup_path).on_road(road_friction)
    track = load_track(track_path, step_m=step_m)
    settings = OcpSettings(step_m=step_m, scheme=scheme)
    problem = MinimumLapTimeProblem(vehicle, track, settings)
    quasi_static = simulate_lap(vehicle, problem.track)
    baseline = problem.solve(initial_guess=quasi_static)
    result = baseline
    report = {
        "track": track.name,
        "vehicle": vehicle.name,
        "setup": vehicle.setup.name,
        "road_friction": vehicle.road_friction,
        "build_time_s": problem.build_time_s,
    }
    if groups:
        result = problem.solve(
            free=groups,
            warm_start=baseline if baseline.success else None,
            initial_guess=quasi_static,
        )
        report["baseline"] = _summary(baseline)
        report["lap_time_gain_s"] = (
            baseline.lap_time_s - result.lap_time_s if baseline.success and result.success else None
        )
    report.update(_summary(result))
    report["quasi_static_lap_time_s"] = quasi_static.lap_time_s
    report["margin_to_quasi_static_s"] = (
        quasi_static.lap_time_s - result.lap_time_s if result.success else None
    )
    report["metamodel_fit"] = {axle: meta.fit_errors() for axle, meta in problem.metamodels.items()}
    if plot_dir is not None:
        from fsae_mbs.reduced.ocp_plots import write_plots

        report["plots"] = [
            str(p) for p in write_plots(result, problem.track, plot_dir, quasi_static)
        ]
    return report


def _summary(result) -> dict:
    summary = result.summary()
    return {
        key: summary[key]
        for key in (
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
    }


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
    lines.append(f"  quasi-static lap      {report['quasi_static_lap_time_s']:.3f} s (centreline)")
    for axle, errors in report["metamodel_fit"].items():
        lines.append(
            f"  meta-model {axle:<6s}     ride height RMS {errors['ride_height_rms_mm']:.2f} "
            f"mm (max {errors['ride_height_max_mm']:.2f}), roll RMS "
            f"{errors['roll_rms_deg']:.3f} deg (max {errors['roll_max_deg']:.3f})"
        )
    return "\n".join(lines)


def _run(args: argparse.Namespace) -> int:
    import json
    import sys

    from fsae_mbs.reduced.cli import common_arguments

    report = run_ocp_command(**common_arguments(args), free=args.free, scheme=args.scheme)
    print(json.dumps(report, indent=2) if args.json else format_report(report))
    if not report["success"]:
        print(f"fsae-mbs ocp: {report['message']}", file=sys.stderr)
        return 1
    return 0
