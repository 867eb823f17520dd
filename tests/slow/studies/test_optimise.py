"""The optimisation pipeline on the toy trade-off (toy_analysis.trade_off: two smooth
objectives in conflict and a monotone copy of one): the copy is dropped by Spearman, the
surrogates' cross-validated errors are small and fall with the sample, the surrogate's
Pareto set is the analytic one, and ``fsae-mbs study optimise`` runs end to end."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from support import REFERENCE_CAR, REPO

from fsae_mbs.studies.optimise import fit_and_search, run_optimisation, sample_sizes
from fsae_mbs.studies.store import StudyReader
from fsae_mbs.studies.study_file import load_study

pytest.importorskip("sklearn")
TOY = REPO / "tests" / "integration" / "studies" / "toy_analysis.py"


def trade_off_study(tmp_path, samples=64, confirm=4, surrogates='["mlp", "rbf", "quadratic"]'):
    path = tmp_path / "trade_off.toml"
    path.write_text(f"""schema_version = 1
name = "trade_off"
constraints = ["passed"]
[vehicle]
folder = "{REFERENCE_CAR}"
[analysis]
kind = "function"
function = "{TOY}:toy_trade_off"
[[objectives]]
metric = "grip"
[[objectives]]
metric = "wear"
[[objectives]]
metric = "grip_copy"
[[factors]]
key = "front.static_camber_deg"
levels = [-3.0, 0.0]
[[factors]]
key = "front.tyre_pressure_kpa"
levels = [50.0, 110.0]
[[factors]]
key = "front.arb_rocker_lever_m"
levels = [0.03, 0.08]
[[factors]]
key = "front.damper_clicks.bump_low"
levels = [0, 5]
[design]
type = "sobol"
samples = {samples}
[optimise]
surrogates = {surrogates}
folds = 4
pareto_samples = 65536
confirm = {confirm}
""")
    return load_study(path)


def toy_table(study):
    """A stored-like table of the study's Sobol cases with the toy's exact values."""
    import importlib.util

    import pandas as pd

    from fsae_mbs.studies.designs import make_cases

    spec = importlib.util.spec_from_file_location("toy_analysis", TOY)
    toy = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(toy)
    rows = []
    for index, case in enumerate(make_cases(study)):
        values = toy.trade_off(*case.values())
        rows.append({**case, **{f"min:{k}": v for k, v in values.items()}})
        rows[-1].update(case_index=index, case_id=str(index), feasible=True, wall_time_s=0.01)
    return pd.DataFrame(rows)


def test_surrogate_errors_are_small_and_fall_with_the_sample(tmp_path):
    study = trade_off_study(tmp_path, samples=128, confirm=0, surrogates='["rbf", "quadratic"]')
    outcome, designs = fit_and_search(study, toy_table(study), tmp_path)
    assert outcome.kept == ["min:grip", "min:wear"], "the monotone copy has Spearman 1"
    assert "min:grip_copy" in outcome.dropped
    for errors in outcome.cv_errors:
        # smooth quadratics in four factors: within 10 % of the spread on 128 cases
        assert errors["normalised_std"] < 0.10, errors
        assert errors["correlation"] > 0.99, errors
    for kind in ("rbf", "quadratic"):
        curve = [e for e in outcome.error_curve if e["surrogate"] == kind]
        for name in outcome.kept:
            errors = [e["normalised_std"] for e in curve if e["objective"] == name]
            assert errors[-1] < errors[0], (kind, name, errors)
    # the analytic front (of a continuum): lever at its short end 0.03 m, bump clicks 0,
    # camber and pressure on the segment from (-2 deg, 60 kPa) to (0 deg, 100 kPa); a
    # finite sample's front lies near it
    assert outcome.pareto_size > 20
    assert np.median(designs["front.arb_rocker_lever_m"]) < 0.035
    assert np.mean(designs["front.damper_clicks.bump_low"] == 0) > 0.5
    line = (designs["front.tyre_pressure_kpa"] - 60.0) / 20.0 - designs["front.static_camber_deg"]
    assert np.median(np.abs(line - 2.0)) < 0.2


def test_the_network_learns_the_trade_off_and_improves_with_the_sample(tmp_path):
    study = trade_off_study(tmp_path, samples=64, confirm=0, surrogates='["mlp"]')
    outcome, _ = fit_and_search(study, toy_table(study), tmp_path)
    for name in outcome.kept:
        curve = [e for e in outcome.error_curve if e["objective"] == name]
        assert [e["cases"] for e in curve] == [16, 32, 64]
        # measured 0.29 and 0.21 on 64 cases (0.31, 0.52 on 16): a network needs more
        # cases than the RBF or the quadratic for the same error
        assert curve[-1]["normalised_std"] < 0.35 and curve[-1]["correlation"] > 0.95
        assert curve[-1]["normalised_std"] < curve[0]["normalised_std"]
    assert outcome.pareto_share["true_front_found"] >= 0.5


def test_sample_sizes_double_up_to_the_sample():
    assert sample_sizes(100, 5) == [16, 32, 64, 100]
    assert sample_sizes(16, 5) == [16]


@pytest.mark.slow
def test_study_optimise_runs_end_to_end(tmp_path):
    study = trade_off_study(tmp_path, samples=32, confirm=3, surrogates='["rbf", "quadratic"]')
    out = tmp_path / "out"
    command = [sys.executable, "-m", "fsae_mbs.cli", "study", "optimise", str(study.source)]
    command += ["--out", str(out), "--workers", "2", "--no-progress"]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(REPO), *sys.path])}
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert len(StudyReader(out).table()) == 32
    confirmed = StudyReader(out / "confirm").table()
    assert len(confirmed) == 3 and confirmed["feasible"].all()
    assert "Pareto" in (out / "optimise.html").read_text()
    assert "non-dominated" in done.stdout


def test_a_confirmed_design_gets_its_clicks(tmp_path):
    study = trade_off_study(tmp_path, samples=16, confirm=2, surrogates='["quadratic"]')
    from fsae_mbs.studies.executors import LocalPool

    outcome = run_optimisation(study, tmp_path / "out", LocalPool(2), progress=False)
    for row in outcome.confirmed:
        assert row["front.damper_clicks.bump_low"] in (0, 1, 2, 3, 4, 5)
        assert row["min:wear"] == pytest.approx(row["predicted min:wear"], rel=0.05, abs=0.2)


def test_a_rerun_confirms_only_its_own_picks(tmp_path):
    """The confirmation store keeps earlier runs' designs (resume): a rerun whose
    surrogates pick other designs counts and compares only its own."""
    import dataclasses

    from fsae_mbs.studies.executors import LocalPool

    study = trade_off_study(tmp_path, samples=16, confirm=2, surrogates='["quadratic"]')
    run_optimisation(study, tmp_path / "out", LocalPool(2), progress=False)
    other = dataclasses.replace(study, optimise=dataclasses.replace(study.optimise, seed=7))
    outcome = run_optimisation(other, tmp_path / "out", LocalPool(2), progress=False)
    assert len(outcome.confirmed) <= 2
    for row in outcome.confirmed:
        assert row["min:wear"] == pytest.approx(row["predicted min:wear"], rel=0.05, abs=0.2)
