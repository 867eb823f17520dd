"""``fsae-mbs kinematics``: design-position suspension metrics and kinematic sweeps.

Examples::

    fsae-mbs kinematics vehicles/fsae_reference              # readable report, both axles
    fsae-mbs kinematics vehicles/fsae_reference --json
    fsae-mbs kinematics CAR --sweep bump --travel-mm -30:30:61 --axle front --plot bump.png
    fsae-mbs kinematics CAR --sweep roll --roll-deg -3:3:31 --csv roll.csv
    fsae-mbs kinematics CAR --sweep steer --rack-mm -25:25:51 --json

Ranges are ``start:stop:count`` (inclusive, evenly spaced); a leading minus sign is
accepted after the option (``--travel-mm -30:30:61``) as well as ``--travel-mm=-30:30:61``.
"""

from __future__ import annotations

import argparse
import re

SWEEPS = ("bump", "roll", "steer")
DEFAULT_RANGES = {"travel_mm": "-30:30:61", "roll_deg": "-3:3:31", "rack_mm": "-25:25:51"}
#: Lets ``-30:30:61`` pass as a value rather than an option (argparse's negative numbers).
_NEGATIVE_VALUE = re.compile(r"^-\d*\.?\d+(:-?\d*\.?\d+)*$")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``kinematics`` subcommand."""
    parser = subparsers.add_parser(
        "kinematics",
        help="suspension kinematics: design metrics, bump / roll / steer sweeps",
        description="Quasi-static suspension kinematics of a vehicle folder: design-position "
        "metrics of both axles, or a bump, roll or steer sweep (ISO 8855 signs; see "
        "fsae_mbs.kinematics.metrics).",
    )
    parser._negative_number_matcher = _NEGATIVE_VALUE  # accept "-30:30:61" as a value
    parser.add_argument("vehicle_dir", help="vehicle folder (holding vehicle.toml)")
    parser.add_argument("--setup", metavar="FILE", help="set-up file (default: baseline)")
    parser.add_argument("--sweep", choices=SWEEPS, help="sweep instead of the design report")
    parser.add_argument("--axle", choices=("front", "rear"), help="one axle (default both)")
    parser.add_argument(
        "--travel-mm",
        default=DEFAULT_RANGES["travel_mm"],
        help="bump sweep wheel travel start:stop:count, mm (default %(default)s)",
    )
    parser.add_argument(
        "--roll-deg",
        default=DEFAULT_RANGES["roll_deg"],
        help="roll sweep chassis roll start:stop:count, deg (default %(default)s)",
    )
    parser.add_argument(
        "--rack-mm",
        default=DEFAULT_RANGES["rack_mm"],
        help="steer sweep rack travel start:stop:count, mm (default %(default)s)",
    )
    out = parser.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print JSON instead of a table")
    out.add_argument("--csv", metavar="FILE", help="write the sweep as CSV to FILE")
    parser.add_argument("--plot", metavar="FILE.png", help="draw the sweep's curves to FILE")
    parser.set_defaults(handler=run)  # fmt: skip


def run(args: argparse.Namespace) -> int:
    """Handle ``fsae-mbs kinematics``; returns the exit code."""
    from fsae_mbs.cli.kinematics_command import run_kinematics_command  # lazy: numpy, scipy

    return run_kinematics_command(args)
