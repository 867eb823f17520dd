"""The local pool on the toy analysis: faults are stored and the study goes on; resume
runs nothing twice; Ctrl-C leaves a store that resumes. The toy's metric is analytic
(toy_analysis.score), so the stored values also check that each case got its set-up."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from support import REPO

from fsae_mbs.studies.executors import LocalPool
from fsae_mbs.studies.runner import run_study
from fsae_mbs.studies.store import StudyReader
from fsae_mbs.studies.study_file import load_study


@pytest.mark.parametrize("per_process", [1, 3])
def test_failing_and_killed_cases_are_stored_while_the_others_finish(
    toy_study, toy_score, tmp_path, per_process
):
    """One case a process, and three (the lap's batches): a killed process takes only
    its running case, which is rerun; its other cases go back to the queue."""
    marker = tmp_path / "killed_once"
    options = f'fail_at = -2.0\nkill_at = -1.0\nkill_once_file = "{marker}"'
    study = load_study(toy_study(options=options))
    out = tmp_path / "out"
    pool = LocalPool(2, time_limit_s=20.0, cases_per_process=per_process)
    summary = run_study(study, out, pool, progress=False)
    table = StudyReader(out).table()
    assert summary.done == len(table) == 6
    failed = table[table["front.static_camber_deg"] == -2.0]
    assert set(failed["status"]) == {"error"} and not failed["feasible"].any()
    assert all("toy solver diverged" in text for text in failed["error"])
    rerun = table[table["front.static_camber_deg"] == -1.0]
    assert marker.exists() and set(rerun["status"]) == {"passed"}
    assert sorted(rerun["attempts"]) == [1, 2], "the killed case was run a second time"
    passed = table[table["status"] == "passed"]
    assert len(passed) == 4
    for _, row in passed.iterrows():
        expected = toy_score(row["front.static_camber_deg"], row["front.tyre_pressure_kpa"])
        assert row["min:score"] == pytest.approx(expected)


@pytest.mark.slow  # cases that sleep past their time limit on a pool
@pytest.mark.parametrize("per_process", [1, 3])
def test_a_case_over_its_time_limit_is_killed_and_stored(toy_study, tmp_path, per_process):
    study = load_study(toy_study(options="hang_at = 0.0"))
    started = time.perf_counter()
    pool = LocalPool(2, time_limit_s=3.0, cases_per_process=per_process)
    run_study(study, tmp_path / "out", pool, progress=False)
    assert time.perf_counter() - started < 60.0, "the hanging cases were not stopped"
    table = StudyReader(tmp_path / "out").table()
    hung = table[table["front.static_camber_deg"] == 0.0]
    assert len(hung) == 2 and all(r.startswith("time limit") for r in hung["error"])
    assert (table["status"] == "passed").sum() == 4


def test_a_resumed_study_runs_nothing_again(toy_study, tmp_path):
    study = load_study(toy_study())
    first = run_study(study, tmp_path / "out", LocalPool(2), progress=False)
    again = run_study(study, tmp_path / "out", LocalPool(2), resume=True, progress=False)
    assert (first.done, again.done, again.skipped) == (6, 0, 6)
    assert len(StudyReader(tmp_path / "out").raw()) == 6
    import pandas as pd

    assert len(pd.read_parquet(tmp_path / "out" / "cases")) == 6, "the folder is one dataset"


@pytest.mark.slow  # a study on processes
def test_the_best_setup_file_loads_and_holds_the_best_case(toy_study, tmp_path):
    from fsae_mbs import load_setup
    from fsae_mbs.report.study_report import write_report

    study = load_study(
        toy_study(body='\n[[objectives]]\nmetric = "camber_deg"\ngoal = "maximise"\n')
    )
    run_study(study, tmp_path / "out", LocalPool(2), progress=False)
    files = write_report(tmp_path / "out")
    best = load_setup(tmp_path / "out" / "best_min_score.toml")
    # toy_analysis.score is least at camber -1.2 deg, 83 kPa: of the levels, -1 and 90
    assert best.front.static_camber_rad == pytest.approx(-1.0 * 3.141592653589793 / 180)
    assert best.front.tyre_pressure_pa == pytest.approx(90.0e3)
    assert best.rear == load_setup(REPO / "vehicles/fsae_reference/setups/baseline.toml").rear
    names = {f.name for f in files}
    assert {"summary.html", "pareto.png", "effects_min_score.png"} <= names
    from fsae_mbs.cli.study import show_lines

    text = "\n".join(show_lines(tmp_path / "out"))
    best_id = StudyReader(tmp_path / "out").table().sort_values("min:score")["case_id"].iloc[0]
    assert "6 passed" in text and f"min:score = 0.53 (case {best_id}" in text
    html = (tmp_path / "out" / "summary.html").read_text()
    assert html.count("data:image/png;base64,") == len([f for f in files if f.suffix == ".png"])


def test_a_changed_vehicle_file_makes_new_case_ids(toy_study, car_copy, tmp_path):
    from fsae_mbs.studies.runner import study_tasks

    path = toy_study()
    path.write_text(
        path.read_text().replace(str(REPO / "vehicles" / "fsae_reference"), str(car_copy))
    )
    before = {t.case_id for t in study_tasks(load_study(path))}
    vehicle = car_copy / "vehicle.toml"
    vehicle.write_text(vehicle.read_text() + "\n# an edited comment is an edited file\n")
    after = {t.case_id for t in study_tasks(load_study(path))}
    assert len(before) == 6 and not before & after


def _like_a_terminal() -> None:
    """In the command's process before it starts: SIGINT delivered and handled as from a
    terminal. A child inherits an ignored or blocked SIGINT from the test process, which
    earlier tests of the suite may leave so (seen in CI: the command never got it)."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


@pytest.mark.slow  # a study of 1 s cases interrupted part way: a minute on a busy machine
def test_ctrl_c_leaves_a_store_that_resumes(toy_study, tmp_path):
    # 1 s a case: the study is still running when the signal comes, even on a loaded
    # machine (a margin; the CI failure this once seemed to explain was _like_a_terminal's)
    path = toy_study(options="sleep_s = 1.0")
    out = tmp_path / "out"
    command = [
        sys.executable,
        "-m",
        "fsae_mbs.cli",
        "study",
        "run",
        str(path),
        "--out",
        str(out),
        "--workers",
        "1",
        "--no-progress",
    ]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), *sys.path])}
    process = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               preexec_fn=_like_a_terminal)  # fmt: skip
    deadline = time.monotonic() + 60.0
    while not list((out / "cases").glob("case-*.parquet")) and time.monotonic() < deadline:
        time.sleep(0.1)
    process.send_signal(signal.SIGINT)
    _, error = process.communicate(timeout=60)
    assert process.returncode == 130, error.decode()
    stored = len(StudyReader(out).raw())
    assert 1 <= stored < 6
    done = subprocess.run([*command, "--resume"], env=env, capture_output=True, timeout=120)
    assert done.returncode == 0, done.stderr.decode()
    assert len(StudyReader(out).raw()) == 6
    assert json.loads((out / "study.json").read_text())["name"] == "toy"


def test_the_understeer_report_takes_a_studys_base_and_best_setups(toy_study, tmp_path):
    """``report understeer --study DIR``: the study's base set-up, then the best set-up of
    each objective (toy_analysis.score is least at -1 deg camber and 90 kPa of the levels)."""
    from fsae_mbs.cli.report import study_setups

    study = load_study(toy_study())
    run_study(study, tmp_path / "out", LocalPool(2), progress=False)
    base, best = study_setups(tmp_path / "out")
    assert base.front.static_camber_rad == 0.0 and best.name == "best min:score"
    assert best.front.static_camber_rad == pytest.approx(-1.0 * 3.141592653589793 / 180)
    assert best.front.tyre_pressure_pa == pytest.approx(90.0e3)


def test_a_study_without_feasible_cases_still_plots_its_effects(toy_study, tmp_path):
    """The brake study of the reference car finds no set-up that locks all four wheels:
    the user still needs the trends, marked as infeasible, and no best set-up file."""
    from fsae_mbs.report.study_report import write_report

    path = toy_study()
    path.write_text(path.read_text().replace('["passed"]', '["score <= 0.0"]'))
    study = load_study(path)  # toy scores are >= 0.53: nothing is feasible
    run_study(study, tmp_path / "out", LocalPool(2), progress=False)
    names = {f.name for f in write_report(tmp_path / "out")}
    assert "effects_min_score.png" in names
    assert not any(name.startswith("best_") for name in names)


def test_a_study_resumed_with_other_objectives_reads_as_one_table(toy_study, tmp_path):
    """Objectives may change between runs of one store: the files then hold other
    objective columns, and the table recomputes them all from the stored metrics."""
    path = toy_study()
    run_study(load_study(path), tmp_path / "out", LocalPool(2), progress=False)
    text = path.read_text().replace('metric = "score"', 'metric = "camber_deg"\ngoal = "maximise"')
    path.write_text(text.replace("levels = [70.0, 90.0]", "levels = [70.0, 90.0, 80.0]"))
    again = run_study(load_study(path), tmp_path / "out", LocalPool(2), resume=True,
                      progress=False)  # fmt: skip
    assert (again.done, again.skipped) == (3, 6)
    table = StudyReader(tmp_path / "out").table()
    assert len(table) == 9
    np.testing.assert_allclose(table["max:camber_deg"], table["front.static_camber_deg"])
