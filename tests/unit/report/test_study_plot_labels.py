"""The study plots' labels read as words with units, and say each objective's goal."""

from __future__ import annotations

import pandas as pd
import pytest
from support import REFERENCE_CAR, REPO

from fsae_mbs.report import study_report
from fsae_mbs.report.labels import objective_label, quantity_label
from fsae_mbs.studies.study_file import Objective, study_from_dict


@pytest.mark.parametrize(
    ("name", "label"),
    [
        ("circle_time_s", "circle time [s]"),
        ("front.static_camber_deg", "front static camber [deg]"),
        ("rear.spring_rate_n_per_m", "rear spring rate [N/m]"),
        ("lock_delay_s.rl", "lock delay rl [s]"),
        ("max_lat_acc_g", "max lateral acceleration [g]"),
        ("j-turn.yaw_rate_response_time_s", "j-turn yaw rate response time [s]"),
        ("k_us_rad_per_g", "K_us [rad/g]"),
        ("tau_s", "tau_s"),  # the steering ratio: its _s is no unit
        ("brake_balance_front", "brake balance front"),
    ],
)
def test_names_become_words_with_units(name, label):
    assert quantity_label(name) == label


def test_objective_labels_say_the_goal():
    assert objective_label(Objective("circle_time_s")) == "circle time [s] (minimise)"
    assert objective_label(Objective("lat_acc_g", "maximise")) == (
        "lateral acceleration [g] (maximise)"
    )
    target = Objective("circle_time_s", "target", 5.1)
    assert objective_label(target) == "|circle time - 5.1| [s] (target)"


def test_the_main_effects_plot_is_labelled_as_a_user_reads_it(monkeypatch, tmp_path):
    """Guards the study plots' labels: they were the raw column names
    (``min:circle_time_s``, ``front.static_camber_deg``)."""
    study = study_from_dict(
        {
            "schema_version": 1,
            "name": "labels",
            "vehicle": {"folder": str(REFERENCE_CAR)},
            "analysis": {"kind": "lap", "track": str(REPO / "tracks" / "fsae_skidpad.csv")},
            "objectives": [{"metric": "lap_time_s"}],
            "factors": [{"key": "front.static_camber_deg", "levels": [-2.0, 0.0]}],
        },
        tmp_path / "labels.toml",
    )
    table = pd.DataFrame(
        {
            "front.static_camber_deg": [-2.0, 0.0],
            "min:lap_time_s": [24.9, 25.2],
            "status": ["passed", "passed"],
            "feasible": [True, True],
        }
    )
    figures = []
    monkeypatch.setattr(study_report, "save", lambda figure, path: figures.append(figure))
    study_report.main_effects_plot(study, table, study.objectives[0], tmp_path / "e.png")
    (axes,) = figures[0].axes
    assert axes.get_ylabel() == "lap time [s] (minimise)"
    assert axes.get_xlabel() == "front static camber [deg]"
    assert "min:" not in figures[0].texts[0].get_text()
