"""``fsae-mbs ocp``: JSON report, plots and a clear error for a bad option."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("casadi")

from fsae_mbs.cli import main  # noqa: E402
from fsae_mbs.ocp.plots import PLOT_FILES  # noqa: E402

REPO = Path(__file__).resolve().parents[3]
VEHICLE_DIR = REPO / "vehicles" / "fsae_reference"


@pytest.fixture(scope="module")
def oval(tmp_path_factory) -> Path:
    """A closed oval (two 20 m straights, two 12 m-radius half circles) as a curvature table."""
    half = np.pi * 12.0
    s = [0.0, 20.0, 20.0 + half, 40.0 + half, 40.0 + 2 * half]
    curvature = [0.0, 0.0, 1 / 12.0, 0.0, 0.0]
    rows = ["# closed = true", "# name = oval", "s_m,curvature_1_per_m,w_tr_right_m,w_tr_left_m"]
    rows += [f"{a:.6f},{b:.6f},1.5,1.5" for a, b in zip(s, curvature, strict=True)]
    path = tmp_path_factory.mktemp("tracks") / "oval.csv"
    path.write_text("\n".join(rows) + "\n")
    return path


def test_json_report_with_free_ride_height_and_plots(oval, tmp_path, capsys):
    code = main(
        [
            "ocp",
            str(oval),
            str(VEHICLE_DIR),
            "--free",
            "ride_height",
            "--step",
            "2",
            "--json",
            "--plot",
            str(tmp_path),
        ]
    )
    report = json.loads(capsys.readouterr().out)
    assert code == 0, report["message"]
    for key in (
        "lap_time_s",
        "solve_time_s",
        "solver_status",
        "iterations",
        "parameters",
        "baseline",
        "lap_time_gain_s",
        "quasi_static_lap_time_s",
        "metamodel_fit",
    ):
        assert key in report
    assert report["solver_status"] == "Solve_Succeeded"
    assert report["lap_time_gain_s"] >= -1e-6  # freeing a parameter never loses time
    assert report["lap_time_s"] <= report["quasi_static_lap_time_s"]
    assert report["free_parameters"] == ["ride_height_offset_front_m", "ride_height_offset_rear_m"]
    assert report["parameters"]["spring_rate_offset_front_n_per_m"] == 0.0  # not freed
    for name in PLOT_FILES:
        assert (tmp_path / name).stat().st_size > 0


def test_unknown_free_parameter_is_a_clear_error(oval, capsys):
    code = main(["ocp", str(oval), str(VEHICLE_DIR), "--free", "camber"])
    assert code == 2
    assert "unknown free parameter 'camber'" in capsys.readouterr().err
