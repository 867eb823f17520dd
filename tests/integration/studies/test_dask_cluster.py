"""The same engine on a real Dask LocalCluster of two worker processes, with the lap."""

from __future__ import annotations

import pytest
from support import REFERENCE_CAR, REPO

pytest.importorskip("distributed")

from fsae_mbs.studies.executors import DaskExecutor, LocalPool  # noqa: E402
from fsae_mbs.studies.runner import run_study  # noqa: E402
from fsae_mbs.studies.store import StudyReader  # noqa: E402
from fsae_mbs.studies.study_file import load_study  # noqa: E402

#: The long tier: a Dask cluster of two worker processes.
pytestmark = pytest.mark.slow

TRACK = REPO / "tracks" / "fsae_skidpad.csv"
STUDY = f"""schema_version = 1
name = "lap_on_dask"
constraints = ["passed"]

[vehicle]
folder = "{REFERENCE_CAR}"

[analysis]
kind = "lap"
track = "{TRACK}"
step_m = 2.0

[[objectives]]
metric = "lap_time_s"

[[factors]]
key = "front.arb_rocker_lever_m"
levels = [0.03, 0.07]
"""


def test_a_dask_local_cluster_runs_the_study_and_a_resume_runs_nothing(tmp_path):
    from fsae_mbs import load_vehicle
    from fsae_mbs.lapsim import simulate_lap
    from fsae_mbs.track import load_track

    path = tmp_path / "study.toml"
    path.write_text(STUDY)
    study = load_study(path)
    out = tmp_path / "out"
    summary = run_study(study, out, DaskExecutor(workers=2), progress=False)
    table = StudyReader(out).table()
    assert summary.done == 2 and set(table["status"]) == {"passed"}
    assert len(set(table["worker"])) >= 1
    # each worker built its own car from the files: the stored lap time is the one the
    # lap simulation gives this process for the same set-up
    car = load_vehicle(REFERENCE_CAR)
    row = table[table["front.arb_rocker_lever_m"] == 0.07].iloc[0]
    setup = car.setup.with_values({"front.arb_rocker_lever_m": 0.07})
    direct = simulate_lap(car.with_setup(setup), load_track(TRACK, step_m=2.0)).lap_time_s
    assert row["min:lap_time_s"] == pytest.approx(direct, rel=1e-9)
    assert table["min:lap_time_s"].nunique() == 2, "the two levers gave the same lap"
    again = run_study(study, out, LocalPool(1), resume=True, progress=False)
    assert (again.done, again.skipped) == (0, 2)
