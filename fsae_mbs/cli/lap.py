"""``fsae-mbs lap``: the quasi-static lap time from the command line.

The lap model loads inside the handler; the command never imports Exudyn.
:func:`add_common_arguments` is the argument set of every command that drives a car over
a track (``fsae-mbs ocp`` uses it too).
"""

from __future__ import annotations

import argparse
import json
import sys

from fsae_mbs.cli.exit_codes import exit_code


def register(subparsers) -> None:
    """Add the ``lap`` subcommand to the ``fsae-mbs`` parser."""
    _register_lap(subparsers)


def add_common_arguments(parser: argparse.ArgumentParser, step_m: float, step_help: str) -> None:
    """The arguments every track command shares: track, car, set-up, road, output."""
    parser.add_argument("track", metavar="TRACK", help="track CSV file")
    parser.add_argument("vehicle_dir", metavar="VEHICLE_DIR", help="vehicle folder")
    parser.add_argument("--setup", metavar="FILE", help="set-up TOML (default: the baseline)")
    parser.add_argument(
        "--road-friction",
        type=float,
        default=None,
        metavar="SCALE",
        help="road friction scale of the tyre (default: the vehicle's [road], 0.75 for FSAE)",
    )
    parser.add_argument(
        "--step", type=float, default=step_m, metavar="M", help=f"{step_help}, m (default {step_m})"
    )
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument(
        "--plot", metavar="DIR", help="write plots (PNG), channels (CSV) and summary into DIR"
    )


def common_arguments(args: argparse.Namespace) -> dict:
    """The values of :func:`add_common_arguments` as keywords of the run functions."""
    return {
        "track_path": args.track,
        "vehicle_dir": args.vehicle_dir,
        "setup_path": args.setup,
        "road_friction": args.road_friction,
        "step_m": args.step,
        "plot_dir": args.plot,
    }


# -- fsae-mbs lap -----------------------------------------------------------------------------
def _register_lap(subparsers) -> None:
    parser = subparsers.add_parser(
        "lap",
        help="quasi-static lap time of a car on a track",
        description=(
            "Quasi-static lap simulation (g-g-v envelope from the PAC2002 tyre, load transfer "
            "and camber from the suspension kinematics; forward and backward passes). "
            "TRACK is a centreline CSV (x_m,y_m,w_tr_right_m,w_tr_left_m) or a distance/"
            "curvature table (s_m,curvature_1_per_m)."
        ),
    )
    add_common_arguments(parser, step_m=0.5, step_help="track resolution")
    parser.add_argument(
        "--vary",
        metavar="KEY=LOW:HIGH:N",
        help="lap time over a range of one set-up parameter, e.g. "
        "front.spring_rate_n_per_m=40000:80000:5 (or KEY=a,b,c); a one-factor set-up "
        "study of the lap underneath",
    )
    parser.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="run the --vary cases on N local worker processes (default: in this process)",
    )
    parser.set_defaults(handler=_run_lap)


def _run_lap(args: argparse.Namespace) -> int:
    from fsae_mbs.cli.lap_command import format_report, run_lap_command, run_statuses  # lazy: scipy

    report = run_lap_command(**common_arguments(args), vary=args.vary, workers=args.workers)
    print(json.dumps(report, indent=2) if args.json else format_report(report))
    if report["status"] != "passed":
        print(f"fsae-mbs lap: {report['status']}: {report['reason']}", file=sys.stderr)
    return exit_code(run_statuses(report), args.strict)
