"""``fsae-mbs report understeer VEHICLE_DIR [--setup A.toml --setup B.toml ...]``.

The runs (and Exudyn) load inside the handler. The report
(docs/understeer_report.md) runs the Ackermann test, the step-steer series and the
constant-radius test (twice: once on a camber-free tyre) per set-up on the full model and
writes report.html, report.pdf, understeer.csv and understeer.json into OUT.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fsae_mbs.cli.exit_codes import exit_code
from fsae_mbs.errors import InputError
from fsae_mbs.report import understeer_report
from fsae_mbs.report.runs import run_setup
from fsae_mbs.studies.answers import best_cases, case_setup
from fsae_mbs.studies.store import StudyReader
from fsae_mbs.vehicle import Setup
from fsae_mbs.vehicle.folder import load_setup, load_vehicle


def register(subparsers) -> None:
    """Add the ``report`` subcommand and its ``understeer`` report."""
    report = subparsers.add_parser("report", help="engineering reports (understeer gradient)")
    kinds = report.add_subparsers(dest="report", required=True, metavar="REPORT")
    understeer = kinds.add_parser(
        "understeer",
        help="understeer-gradient report of one or more set-ups",
        description="Run the Ackermann test, the step-steer series (50 km/h) and the "
        "constant-radius test (R = 15 m, ISO 4138) per set-up on the full model; write "
        "report.html, report.pdf, understeer.csv and understeer.json into OUT.",
    )
    understeer.add_argument("vehicle_dir", metavar="VEHICLE_DIR", help="vehicle folder")
    understeer.add_argument(
        "--setup",
        metavar="FILE",
        action="append",
        default=[],
        help="set-up file; repeat to compare (default: the baseline); the first is the reference",
    )
    understeer.add_argument(
        "--study", metavar="DIR",
        help="a set-up study's store: report its base set-up against the best set-up of "
        "each objective (after any --setup files)",
    )  # fmt: skip
    understeer.add_argument(
        "--out", metavar="DIR", default="understeer_report", help="output folder"
    )
    understeer.add_argument("--quick", action="store_true", help="shorter event variants (checks)")
    understeer.add_argument(
        "--road-friction",
        type=float,
        default=None,
        metavar="SCALE",
        help="road friction scale of the tyre (default: the vehicle's [road])",
    )
    understeer.add_argument("--figures", metavar="DIR", help="also write each figure as PNG here")
    understeer.set_defaults(handler=run_understeer)


def run_understeer(args: argparse.Namespace) -> int:
    setups = [load_setup(path) for path in args.setup]
    if args.study:
        setups += study_setups(args.study)
    setups = setups or [None]
    runs = []
    for setup in setups:
        vehicle = load_vehicle(args.vehicle_dir, setup=setup).on_road(args.road_friction)
        runs.append(run_setup(vehicle, quick=args.quick, progress=_progress))
    _unique_labels(runs)
    files = understeer_report.write(runs, args.out, quick=args.quick, figures_folder=args.figures)
    for run in runs:
        circle, step = run.numbers["constant_radius"], run.numbers["step_steer"]
        print(
            f"{run.label}: K_us constant radius {_fmt(circle['k_us_rad_per_g'])} rad/g, "
            f"step-steer {_fmt(step['k_us_rad_per_g'])} rad/g ({run.wall_time_s:.0f} s)"
        )
    for kind in ("html", "pdf", "csv", "json"):
        print(f"wrote {files[kind]}")
    print(f"wrote {len(files['points'])} point tables (points_*.csv) in {args.out}")
    statuses = [outcome.status for run in runs for outcome in run.outcomes.values()]
    return exit_code(statuses, args.strict)


def study_setups(folder) -> list:
    """The base set-up of the study in ``folder`` and the best set-up of each objective.

    Raises
    ------
    InputError
        Naming the folder when it holds no study or no feasible case.
    """
    reader = StudyReader(folder)
    study, table = reader.study, reader.table()
    best = best_cases(study, table)
    if not best:
        raise InputError("the study has no feasible case to report", file=folder, key="--study")
    setups = [Setup.from_dict(study.base_setup, source=Path(folder))]
    for objective, case in best.items():
        setup = case_setup(study, case)
        setup["name"] = f"best {objective}"
        setups.append(Setup.from_dict(setup, source=Path(folder)))
    return setups


def _unique_labels(runs) -> None:
    """Set-ups of the same name are told apart by their position."""
    seen: dict[str, int] = {}
    for run in runs:
        seen[run.label] = seen.get(run.label, 0) + 1
        if seen[run.label] > 1:
            run.label = f"{run.label} ({seen[run.label]})"


def _fmt(value) -> str:
    return "-" if value is None else f"{value:.4f}"


def _progress(message) -> None:
    print(str(message), file=sys.stderr, flush=True)
