"""``fsae-mbs event NAME_OR_FILE VEHICLE_DIR`` and ``fsae-mbs events VEHICLE_DIR``.

The choices are the registered names (package metadata); the events' titles and run
order load when help is shown, the event code (and Exudyn) inside the handlers. The
handlers print and save what the events return (:meth:`~fsae_mbs.result.Outcome.save`
into ``OUT/NAME``).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from fsae_mbs.cli.exit_codes import exit_code
from fsae_mbs.errors import InputError
from fsae_mbs.events import registry
from fsae_mbs.events.overview import summary_lines, write_overview
from fsae_mbs.events.progress import Progress
from fsae_mbs.events.user_event import run_file
from fsae_mbs.result import json_text
from fsae_mbs.vehicle.folder import load_setup, load_vehicle

EVENT_FILE_HELP = """\
event files:
  NAME_OR_FILE ending in .toml is a user's event file (docs/event_files.md): mini-events
  with a control per channel and end conditions, start speed, road, path, aborts. Copy
  one of the shipped files in the repository's events/ folder (every test and manoeuvre
  above as a .toml) and edit it. Its 'analysis' key names what reads the run: "generic"
  (passed when the event completes; end reason, time, distance, peaks, a plot) or a test
  above (its own figures; keep the mini-event names of the shipped file)."""


class LazyDescription(argparse.RawDescriptionHelpFormatter):
    """Help whose description may be a function, called when the help is shown (so that
    the event modules load for ``--help`` only)."""

    def add_text(self, text) -> None:
        super().add_text(text() if callable(text) else text)


def event_listing() -> str:
    """The ``event`` help's description: every registered event by suite, in run order."""
    width = max((len(name) for name in registry.NAMES), default=0) + 2
    suites = {}
    for suite in ("fsae", "manoeuvre"):
        lines = [f"  {e.name:<{width}}{e.title}" for e in registry.in_run_order(suite)]
        suites[suite] = "\n".join(lines)
    return (
        "Run one FSAE test or manoeuvre (docs/procedures.md), or a user's event file "
        "(docs/event_files.md),\non the full-vehicle model; writes summary.json, channels "
        f"and plots under OUT/NAME.\n\ntests:\n{suites['fsae']}\n\n"
        f"manoeuvres:\n{suites['manoeuvre']}"
    )


def fsae_run_order() -> str:
    """The ``events`` help's description: the FSAE tests in run order."""
    names = ", ".join(registry.FSAE_NAMES)
    return f"Run the {names} tests,\nin this order, and print one table."


def register(subparsers) -> None:
    """Add the ``event`` and ``events`` subcommands."""
    one = subparsers.add_parser(
        "event", help="run one FSAE test, manoeuvre or event file on the full-vehicle model",
        formatter_class=LazyDescription, description=event_listing, epilog=EVENT_FILE_HELP,
    )  # fmt: skip
    one.add_argument("name", metavar="NAME_OR_FILE", type=event_name,
                     help=f"{', '.join(registry.NAMES)}, or FILE.toml")  # fmt: skip
    common_options(one)
    one.add_argument("--json", action="store_true", help="print the summary as JSON")
    one.set_defaults(handler=run_one)
    every = subparsers.add_parser(
        "events", help="run every FSAE test and print one summary table",
        formatter_class=LazyDescription, description=fsae_run_order,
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


def event_name(text: str) -> str:
    """A registered event's name or a path ending in ``.toml`` (argparse type)."""
    if text.lower().endswith(".toml"):
        return text
    try:
        registry.entry(text)
    except InputError as unknown:  # its message lists the registered events
        message = f"'{text}' is neither an event nor a .toml event file: {unknown.problem}"
        raise argparse.ArgumentTypeError(message) from None
    return text


def _vehicle(args):
    setup = load_setup(args.setup) if args.setup else None
    return load_vehicle(args.vehicle_dir, setup=setup).on_road(args.road_friction)


def _save(outcome, folder: Path) -> dict:
    """Write the outcome into ``folder``; its JSON summary as written (with the files)."""
    outcome.save(folder)
    return json.loads((folder / "summary.json").read_text())


def run_one(args) -> int:
    """Handler of ``fsae-mbs event``."""
    vehicle = _vehicle(args)
    progress = Progress()
    if args.name.lower().endswith(".toml"):
        outcome = run_file(args.name, vehicle, quick=args.quick, progress=progress,
                           road_friction=args.road_friction)  # fmt: skip
        folder_name = Path(args.name).stem
    else:
        outcome = registry.run_event(args.name, vehicle, quick=args.quick, progress=progress)
        folder_name = args.name
    progress.close()
    written = _save(outcome, Path(args.out) / folder_name)
    if args.json:
        print(json_text(written), end="")
    else:
        print("\n".join(summary_lines({outcome.name: outcome})))
        print(f"\nplots, channels (result.csv) and summary.json in {args.out}/{folder_name}/")
    return exit_code([outcome.status], args.strict)


def run_every(args) -> int:
    """Handler of ``fsae-mbs events``."""
    out = Path(args.out)
    vehicle = _vehicle(args)
    written: dict[str, dict] = {}

    def save(name, outcome) -> None:
        written[name] = _save(outcome, out / name)

    progress = Progress()
    outcomes = registry.run_all(vehicle, quick=args.quick, progress=progress, on_outcome=save)
    progress.close()
    lines = summary_lines(outcomes)
    overview = write_overview(written, out, lines)
    print("\n".join(lines))
    print(
        f"\nplots, channels (result.csv) and summary.json of each event in {args.out}/<event>/;"
        f" every summary in {overview}"
    )
    return exit_code((outcome.status for outcome in outcomes.values()), args.strict)
