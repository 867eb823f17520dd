"""Run a study: make the cases, skip the stored ones, run the rest on an executor, store.

The runner is the only writer of the store: a worker returns a record, the runner
appends it as one Parquet file the moment it arrives, so an interrupted study (Ctrl-C, a
killed job) leaves every finished case stored and ``resume=True`` continues from there.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from fsae_mbs.errors import InputError
from fsae_mbs.studies.cases import CaseRecord, CaseTask, case_id, vehicle_files_hash
from fsae_mbs.studies.designs import make_cases, study_base
from fsae_mbs.studies.store import StudyStore
from fsae_mbs.studies.study_file import Study


@dataclass
class RunSummary:
    """What a run did."""

    cases: int
    skipped: int
    done: int = 0
    failed: int = 0
    interrupted: bool = False
    wall_time_s: float = 0.0
    records: list[CaseRecord] = field(default_factory=list)


def study_tasks(study: Study, channels_dir: Path | None = None) -> list[CaseTask]:
    """The study's cases as tasks, in design order, each id once."""
    files_hash = vehicle_files_hash(study.vehicle_dir)
    base = study_base(study)
    tasks, seen = [], set()
    for index, case in enumerate(make_cases(study)):
        setup = base.with_values(study.setup_values(case)).replace(name=f"{study.name}-{index}")
        values = setup.to_dict()
        identity = case_id(files_hash, values, study.road_friction, study.analysis)
        if identity in seen:
            continue
        seen.add(identity)
        tasks.append(
            CaseTask(
                identity,
                index,
                case,
                study.vehicle_dir,
                values,
                study.road_friction,
                study.analysis,
                channels_dir,
            )
        )
    return tasks


def run_study(
    study: Study,
    out,
    executor,
    resume: bool = False,
    progress: bool = True,
    keep_records: bool = False,
    limit: int | None = None,
) -> RunSummary:
    """Run ``study`` into the folder ``out`` on ``executor`` (LocalPool or DaskExecutor).

    Parameters
    ----------
    study : Study
    out : path-like
        The study folder (see :mod:`fsae_mbs.studies.store`).
    executor : LocalPool or DaskExecutor
    resume : bool
        Skip the cases already stored (by case id).
    progress : bool
        Show done, failed, rate and time left on the terminal (tqdm).
    keep_records : bool
        Keep the records in the returned summary.
    limit : int, optional
        Run only the first ``limit`` cases of the design (a trial run).

    Raises
    ------
    InputError
        When an objective names a metric that a passed case does not have (naming the
        study file and the objective), after stopping the run.
    """
    started = time.perf_counter()
    out = Path(out)
    store = StudyStore(out, study, resume=resume)
    tasks = study_tasks(study, out / "channels" if study.save_channels else None)
    tasks = tasks if limit is None else tasks[: max(0, limit)]
    stored = store.stored_ids() if resume else set()
    todo = [task for task in tasks if task.case_id not in stored]
    summary = RunSummary(cases=len(tasks), skipped=len(tasks) - len(todo))
    files_hash = vehicle_files_hash(study.vehicle_dir)
    bar = _bar(len(tasks), summary.skipped, executor, progress)
    records = executor.map(todo)
    try:
        for record in records:
            _check_metrics(study, record)
            store.write(record, files_hash)
            summary.done += 1
            summary.failed += record.status == "error"
            if keep_records:
                summary.records.append(record)
            if bar is not None:
                bar.set_postfix_str(f"failed={summary.failed}", refresh=False)
                bar.update()
    except KeyboardInterrupt:
        summary.interrupted = True
    finally:
        records.close()  # stops the workers of an interrupted or aborted run
        if bar is not None:
            bar.close()
        store.compact()
    summary.wall_time_s = time.perf_counter() - started
    return summary


def _bar(total: int, skipped: int, executor, show: bool):
    if not show:
        return None
    from tqdm import tqdm  # lazy: tqdm

    return tqdm(total=total, initial=skipped, unit="case", desc=executor.label, dynamic_ncols=True)


def _check_metrics(study: Study, record: CaseRecord) -> None:
    if record.status != "passed":
        return
    for index, objective in enumerate(study.objectives):
        if objective.metric not in record.metrics:
            known = ", ".join(sorted(record.metrics))
            raise InputError(
                f"the analysis gives no metric '{objective.metric}' (it gives: {known})",
                file=study.source,
                key=f"objectives[{index}].metric",
            )
