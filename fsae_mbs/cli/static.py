"""``fsae-mbs static``: static equilibrium of a car (corner weights, ride heights, alignment).

The multibody model (and Exudyn) loads inside the handler.
"""

from __future__ import annotations

import argparse
import sys

from fsae_mbs.cli.exit_codes import exit_code
from fsae_mbs.result import json_text
from fsae_mbs.vehicle.folder import load_vehicle


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``static`` subcommand."""
    parser = subparsers.add_parser(
        "static",
        help="static equilibrium of the multibody model: corner weights, ride heights, "
        "camber and toe",
    )
    parser.add_argument("vehicle_dir", help="vehicle folder (holding vehicle.toml)")
    parser.add_argument("--setup", help="set-up file (default: the folder's setups/baseline.toml)")
    parser.add_argument(
        "--speed", type=float, default=0.0, help="airspeed whose downforce the car carries, m/s"
    )
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.set_defaults(handler=_run)


def _run(args: argparse.Namespace) -> int:
    from fsae_mbs.mbs.static import run_static  # lazy: exudyn

    vehicle = load_vehicle(args.vehicle_dir, setup=args.setup)
    outcome = run_static(vehicle, speed_m_per_s=args.speed)
    if args.json:
        print(json_text(outcome.to_json()), end="")
    elif outcome.passed:
        print(format_table(outcome.summary, vehicle.name, vehicle.setup.name))
    else:
        print(f"fsae-mbs static: {outcome.reason}", file=sys.stderr)
    return exit_code([outcome.status], args.strict)


def format_table(report: dict, vehicle_name: str = "", setup_name: str = "") -> str:
    """The static report as a readable table."""
    lines = [f"static equilibrium: {vehicle_name} / {setup_name}".rstrip(" /"), ""]
    lines.append(f"{'wheel':<6}{'Fz N':>10}{'camber deg':>12}{'toe deg':>10}{'preload N':>11}")
    for code, wheel in report["wheels"].items():
        preload = report.get("preloads_n", {}).get(code, float("nan"))
        lines.append(
            f"{code:<6}{wheel['fz_n']:>10.1f}{_clean(wheel['camber_deg']):>12.3f}"
            f"{_clean(wheel['toe_deg']):>10.3f}{preload:>11.1f}"
        )
    lines.append(f"{'total':<6}{report['total_fz_n']:>10.1f}")
    lines.append("")
    for axle, values in report["axles"].items():
        lines.append(f"ride height {axle:<6}{values['ride_height_mm']:>8.2f} mm")
    return "\n".join(lines)


def _clean(value: float, digits: int = 3) -> float:
    """Round for display without a '-0.000'."""
    return round(value, digits) + 0.0
