"""``fsae-mbs ocp``: minimum-lap-time optimal control from the command line.

CasADi and the models load inside the handler (:mod:`fsae_mbs.ocp.run`). Frame and units: as
:mod:`fsae_mbs.ocp.problem`; the report's keys carry their units.
"""

from __future__ import annotations

import argparse
import json
import sys

from fsae_mbs.cli.exit_codes import exit_code
from fsae_mbs.cli.lap import add_common_arguments, common_arguments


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
    parser.add_argument(
        "--centreline",
        action="store_true",
        help="hold the car on the centreline (the quasi-static lap's path)",
    )
    parser.add_argument(
        "--line-out",
        metavar="LINE.csv",
        help="write the optimal racing line as a track CSV (and lap the quasi-static car on it)",
    )
    parser.set_defaults(handler=_run)


def _run(args: argparse.Namespace) -> int:
    from fsae_mbs.cli.ocp_command import format_report, run_ocp_command  # lazy: scipy

    report = run_ocp_command(
        **common_arguments(args),
        free=args.free,
        scheme=args.scheme,
        centreline=args.centreline,
        line_out=args.line_out,
    )
    print(json.dumps(report, indent=2) if args.json else format_report(report))
    if report["status"] != "passed":
        print(f"fsae-mbs ocp: {report['status']}: {report['reason']}", file=sys.stderr)
    return exit_code([report["status"]], args.strict)
