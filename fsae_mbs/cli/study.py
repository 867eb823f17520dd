"""``fsae-mbs study``: run a set-up study, show its table, write its plots and summary.

The study engine's heavy parts (pandas, pyarrow, Dask) load inside the handlers.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys

from fsae_mbs.cli.exit_codes import INTERRUPTED, exit_code
from fsae_mbs.errors import require_extra
from fsae_mbs.report.optimise_report import write_optimise_report
from fsae_mbs.report.study_report import write_report
from fsae_mbs.studies.answers import best_cases
from fsae_mbs.studies.executors import DaskExecutor, LocalPool
from fsae_mbs.studies.optimise import run_optimisation
from fsae_mbs.studies.runner import run_study, study_tasks
from fsae_mbs.studies.store import StudyReader, case_columns
from fsae_mbs.studies.study_file import load_study


def register(subparsers) -> None:
    """Add ``fsae-mbs study run | show | plot | optimise | check``."""
    parser = subparsers.add_parser(
        "study",
        help="set-up studies: many cases of one analysis over set-up factors",
        description="Set-up studies (see docs/studies.md): a study file names the car, the "
        "analysis, the objectives, the factors and the design; the cases run in parallel "
        "and are stored as Parquet, one row per case.",
    )
    commands = parser.add_subparsers(dest="study_command", required=True, metavar="ACTION")

    run = commands.add_parser("run", help="run a study file into a folder")
    run.add_argument("study", metavar="STUDY.toml")
    run.add_argument("--out", required=True, metavar="DIR", help="the study folder (store)")
    run.add_argument(
        "--workers",
        type=int,
        default=None,
        metavar="N",
        help="cases at once (default: the number of cores)",
    )
    run.add_argument(
        "--dask", action="store_true", help="run on a Dask LocalCluster of --workers processes"
    )
    run.add_argument(
        "--scheduler", metavar="tcp://HOST:8786", help="run on the Dask cluster at this scheduler"
    )
    run.add_argument("--resume", action="store_true", help="skip the cases already stored")
    run.add_argument(
        "--time-limit",
        type=float,
        default=None,
        metavar="S",
        help="per-case wall-time limit, s (default: the study file's [run])",
    )
    run.add_argument(
        "--quick", action="store_true", help="run the events' quick variants (new case ids)"
    )
    run.add_argument(
        "--limit",
        type=int,
        default=None,
        metavar="N",
        help="run only the first N cases of the design",
    )
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    run.set_defaults(handler=_run)

    show = commands.add_parser("show", help="table, best cases and failures of a study folder")
    show.add_argument("folder", metavar="DIR")
    show.add_argument("--rows", type=int, default=30, metavar="N", help="rows of the table")
    show.set_defaults(handler=_show)

    plot = commands.add_parser("plot", help="plots, best set-ups and summary.html of a folder")
    plot.add_argument("folder", metavar="DIR")
    plot.set_defaults(handler=_plot)

    optimise = commands.add_parser(
        "optimise",
        help="run a sampled study, fit surrogates, find and confirm the Pareto set",
        description="Optimisation with a global approximation (docs/optimisation.md): run the "
        "study's sample (resuming a stored one), drop redundant objectives (Spearman), "
        "cross-validate the surrogates, filter the Pareto set of many surrogate evaluations "
        "and confirm a few of its designs on the full model; writes DIR/optimise.html.",
    )
    optimise.add_argument("study", metavar="STUDY.toml")
    optimise.add_argument("--out", required=True, metavar="DIR", help="the study folder (store)")
    optimise.add_argument("--workers", type=int, default=None, metavar="N", help="cases at once")
    optimise.add_argument("--dask", action="store_true", help="run on a Dask LocalCluster")
    optimise.add_argument("--scheduler", metavar="tcp://HOST:8786", help="a running Dask cluster")
    optimise.add_argument("--time-limit", type=float, default=None, metavar="S")
    optimise.add_argument("--quick", action="store_true", help="the events' quick variants")
    optimise.add_argument("--no-confirm", action="store_true", help="skip the confirmation runs")
    optimise.add_argument("--no-progress", action="store_true", help="no progress bar")
    optimise.set_defaults(handler=_optimise)

    check = commands.add_parser("check", help="check a study file and count its cases")
    check.add_argument("study", metavar="STUDY.toml")
    check.set_defaults(handler=_check)


def _executor(args, study):
    limit = args.time_limit if args.time_limit is not None else study.time_limit_s
    if args.dask or args.scheduler:
        return DaskExecutor(args.scheduler, args.workers, limit, study.retries)
    return LocalPool(args.workers, limit, study.retries)


def _run(args: argparse.Namespace) -> int:
    study = load_study(args.study)
    if args.quick:
        study = dataclasses.replace(study, analysis=dataclasses.replace(study.analysis, quick=True))
    summary = run_study(
        study,
        args.out,
        _executor(args, study),
        resume=args.resume,
        progress=not args.no_progress,
        limit=args.limit,
    )
    print(
        f"{study.name}: {summary.done} cases run ({summary.failed} errors), "
        f"{summary.skipped} already stored, {summary.wall_time_s:.1f} s; store {args.out}"
    )
    if summary.interrupted:
        print(
            "interrupted: every finished case is stored; run again with --resume to go on",
            file=sys.stderr,
        )
        return INTERRUPTED
    for path in write_report(args.out):
        print(f"  wrote {path}")
    return exit_code(stored_statuses(args.out), args.strict)


def stored_statuses(folder) -> list[str]:
    """The status of every case stored in a study folder (this run's and earlier ones)."""
    table = StudyReader(folder).table()
    return table["status"].tolist() if len(table) else []


def _optimise(args: argparse.Namespace) -> int:
    study = load_study(args.study)
    if "mlp" in study.optimise.surrogates:
        require_extra("sklearn", "optimise")
    if args.quick:
        study = dataclasses.replace(study, analysis=dataclasses.replace(study.analysis, quick=True))
    outcome = run_optimisation(
        study,
        args.out,
        _executor(args, study),
        progress=not args.no_progress,
        confirm_designs=not args.no_confirm,
    )
    for line in optimise_lines(outcome):
        print(line)
    write_report(args.out)
    print(f"  wrote {write_optimise_report(args.out)}")
    return exit_code(stored_statuses(args.out), args.strict)


def optimise_lines(outcome) -> list[str]:
    """The text ``fsae-mbs study optimise`` prints: objectives, errors, Pareto, confirmed."""
    lines = [f"{outcome.cases} cases; objectives kept: {', '.join(outcome.kept)}"]
    lines += [f"  dropped {name}: {why}" for name, why in outcome.dropped.items()]
    lines.append("cross-validated errors (mean relative, normalised std, correlation):")
    lines += [
        f"  {e['surrogate']:>9} {e['objective']}: {e['mean_relative_error']:.4f} "
        f"{e['normalised_std']:.3f} {e['correlation']:.3f}"
        for e in outcome.cv_errors
    ]
    lines.append(
        f"Pareto set: {outcome.pareto_size} of {outcome.pareto_samples} surrogate evaluations "
        f"({outcome.evaluation_s:.2f} s + {outcome.filter_s:.2f} s filter)"
    )
    if outcome.confirmed:
        lines.append(
            f"confirmed on the full model: {len(outcome.confirmed)} designs, "
            f"{outcome.confirmed_nondominated} non-dominated among them"
        )
    return lines


def _show(args: argparse.Namespace) -> int:
    for line in show_lines(args.folder, rows=args.rows):
        print(line)
    return 0


def show_lines(folder, rows: int = 30) -> list[str]:
    """The text of ``fsae-mbs study show``: counts, the table, best cases, failures."""
    import pandas as pd  # lazy: pandas

    reader = StudyReader(folder)
    study, table = reader.study, reader.table()
    columns = case_columns(study, constraints=False)
    counts = table["status"].value_counts().to_dict() if len(table) else {}
    lines = [
        f"study {study.name}: {study.analysis.label} on {study.vehicle_dir.name}, "
        f"design {study.design.kind}",
        f"cases stored: {len(table)} ("
        + ", ".join(f"{n} {s}" for s, n in sorted(counts.items()))
        + ")",
    ]
    if table.empty:
        return lines
    with pd.option_context("display.width", 200, "display.max_columns", 50):
        lines += ["", table[columns].head(rows).to_string(index=False, float_format="%.5g")]
        if len(table) > rows:
            lines.append(f"... {len(table) - rows} more rows")
        best = best_cases(study, table)
        lines += ["", "best feasible case per objective:"]
        for objective in study.objectives:
            if objective.name not in best:
                lines.append(f"  {objective.name}: no feasible case")
                continue
            case = best[objective.name]
            factors = ", ".join(f"{f.name}={_text(case[f.name])}" for f in study.factors)
            lines.append(
                f"  {objective.name} = {float(case[objective.name]):.6g} "
                f"(case {case['case_id']}: {factors})"
            )
        errors = table[~table["status"].isin(["passed", "failed"])]
        if len(errors):
            lines += ["", f"errors ({len(errors)}):"]
            lines += [
                f"  {row.case_id}: {row.reason.splitlines()[0] if row.reason else ''}"
                for row in errors.itertuples()
            ]
    return lines


def _text(value) -> str:
    return f"{value:.5g}" if isinstance(value, float) else str(value)


def _plot(args: argparse.Namespace) -> int:
    for path in write_report(args.folder):
        print(f"wrote {path}")
    return 0


def _check(args: argparse.Namespace) -> int:
    study = load_study(args.study)
    tasks = study_tasks(study)
    print(
        f"{args.study}: study '{study.name}', {study.analysis.label}, "
        f"{len(study.factors)} factors, design {study.design.kind}: {len(tasks)} cases"
    )
    return 0
