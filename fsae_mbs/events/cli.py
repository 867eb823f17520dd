"""``fsae-mbs event NAME VEHICLE_DIR`` and ``fsae-mbs events VEHICLE_DIR``.

Only argparse at module level: the event code (and Exudyn) load inside the handlers.
"""

from __future__ import annotations

import argparse

EVENT_NAMES = ("tilt", "brake", "acceleration", "skidpad", "ackermann", "step-steer")


def register(subparsers) -> None:
    """Add the ``event`` and ``events`` subcommands."""
    one = subparsers.add_parser(
        "event", help="run one FSAE test on the full-vehicle model",
        description="Run one FSAE test (methods.md section 2) on the full-vehicle model; "
        "writes summary.json, channels and plots under OUT/NAME.",
    )  # fmt: skip
    one.add_argument("name", metavar="NAME", choices=EVENT_NAMES, help=", ".join(EVENT_NAMES))
    common_options(one)
    one.add_argument("--json", action="store_true", help="print the summary as JSON")
    one.set_defaults(handler=run_one)
    every = subparsers.add_parser(
        "events", help="run every FSAE test and print one summary table",
        description="Run tilt, brake, acceleration, Ackermann, skidpad and step-steer tests.",
    )  # fmt: skip
    common_options(every)
    every.set_defaults(handler=run_every)


def common_options(parser: argparse.ArgumentParser, default_vehicle=None) -> None:
    """VEHICLE_DIR (optional when ``default_vehicle`` is given), --setup, --out, --quick."""
    if default_vehicle is None:
        parser.add_argument("vehicle_dir", metavar="VEHICLE_DIR", help="vehicle folder")
    else:
        parser.add_argument(
            "vehicle_dir", metavar="VEHICLE_DIR", nargs="?", default=str(default_vehicle),
            help=f"vehicle folder (default: {default_vehicle})",
        )  # fmt: skip
    parser.add_argument("--setup", metavar="FILE", help="set-up file (default: the baseline)")
    parser.add_argument("--out", metavar="DIR", default="event_results", help="output folder")
    parser.add_argument("--quick", action="store_true", help="shorter variants (for checks)")
    parser.add_argument(
        "--road-friction", type=float, default=None, metavar="SCALE",
        help="road friction scale of the tyre (default: the vehicle's [road], 0.75 for FSAE)",
    )  # fmt: skip


def _vehicle(args):
    from fsae_mbs.io.vehicle_toml import load_setup, load_vehicle

    setup = load_setup(args.setup) if args.setup else None
    return load_vehicle(args.vehicle_dir, setup=setup).on_road(args.road_friction)


def run_one(args) -> int:
    """Handler of ``fsae-mbs event``."""
    from fsae_mbs.events.progress import Progress
    from fsae_mbs.events.report import json_text, summary_lines
    from fsae_mbs.events.runners import run_event

    vehicle = _vehicle(args)
    progress = Progress()
    report = run_event(args.name, vehicle, quick=args.quick, out_dir=args.out, progress=progress)
    progress.close()
    if args.json:
        print(json_text(report.summary), end="")
    else:
        print("\n".join(summary_lines({args.name: report})))
        print(f"\nplots, channels (result.csv) and summary.json in {args.out}/{args.name}/")
    return 0


def run_every(args) -> int:
    """Handler of ``fsae-mbs events``."""
    from pathlib import Path

    from fsae_mbs.events.progress import Progress
    from fsae_mbs.events.report import summary_lines, write_overview
    from fsae_mbs.events.runners import run_all

    vehicle = _vehicle(args)
    progress = Progress()
    reports = run_all(vehicle, quick=args.quick, out_dir=args.out, progress=progress)
    progress.close()
    lines = summary_lines(reports)
    overview = write_overview(reports, Path(args.out), lines)
    print("\n".join(lines))
    print(
        f"\nplots, channels (result.csv) and summary.json of each event in {args.out}/<event>/;"
        f" every summary in {overview}"
    )
    return 0
