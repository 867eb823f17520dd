"""``fsae-mbs kinematics``: JSON, tables, CSV, plots, set-up files, and clear errors."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from support import REFERENCE_CAR

from fsae_mbs.cli import main
from fsae_mbs.kinematics import axle_metrics

CONTRACT_KEYS = (
    "camber_deg", "toe_deg", "caster_deg", "kpi_deg", "scrub_radius_mm",
    "mechanical_trail_mm", "spindle_length_mm", "roll_centre_height_mm",
    "spring_motion_ratio", "wheel_rate_n_per_m", "roll_stiffness_nm_per_deg",
)  # fmt: skip


def _run(capsys, *argv) -> tuple[int, str, str]:
    code = main(["kinematics", str(REFERENCE_CAR), *argv])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_json_design_metrics(capsys, reference_vehicle):
    code, out, _ = _run(capsys, "--json")
    assert code == 0
    data = json.loads(out)
    assert set(data) == {"front", "rear"}
    for axle in ("front", "rear"):
        for key in CONTRACT_KEYS:
            assert key in data[axle], key
    expected = axle_metrics(reference_vehicle, "rear")
    assert data["rear"]["kpi_deg"] == pytest.approx(expected["kpi_deg"], rel=1e-12)


def test_readable_report_has_units(capsys):
    code, out, _ = _run(capsys)
    assert code == 0
    for text in ("unit", "front", "rear", "N m/deg", "deg/mm", "roll centre height", "ISO 8855"):
        assert text in out, text


def test_setup_file_is_applied(capsys, tmp_path, reference_vehicle):
    setup = reference_vehicle.setup.with_values({"front.static_camber_deg": -2.0})
    lines = ["schema_version = 1", 'name = "test"',
             f"brake_balance_front = {setup.brake_balance_front}"]  # fmt: skip
    for axle, table in (("front", setup.to_dict()["front"]), ("rear", setup.to_dict()["rear"])):
        lines.append(f"[{axle}]")
        lines += [f"{k} = {v!r}" if not isinstance(v, str) else f'{k} = "{v}"'
                  for k, v in table.items()]  # fmt: skip
    path = tmp_path / "setup.toml"
    path.write_text("\n".join(lines) + "\n")
    code, out, _ = _run(capsys, "--setup", str(path), "--json", "--axle", "front")
    assert code == 0
    assert json.loads(out)["front"]["camber_deg"] == pytest.approx(-2.0, abs=0.01)


def test_bump_sweep_json_with_negative_range(capsys):
    code, out, _ = _run(capsys, "--sweep", "bump", "--travel-mm", "-30:30:61", "--axle",
                        "front", "--json")  # fmt: skip
    assert code == 0
    data = json.loads(out)
    assert list(data) == ["front"]
    assert len(data["front"]["camber_deg"]) == 61
    assert np.allclose(data["front"]["travel_mm"], np.linspace(-30.0, 30.0, 61))
    for key in CONTRACT_KEYS[:-1]:
        assert len(data["front"][key]) == 61, key


@pytest.mark.slow  # a sweep and its plots
def test_roll_sweep_csv_and_plot(capsys, tmp_path):
    table, figure = tmp_path / "roll.csv", tmp_path / "roll.png"
    code, _, _ = _run(capsys, "--sweep", "roll", "--roll-deg=-3:3:7", "--csv", str(table),
                      "--plot", str(figure))  # fmt: skip
    assert code == 0
    rows = list(csv.DictReader(table.open()))
    assert len(rows) == 14 and {row["axle"] for row in rows} == {"front", "rear"}
    assert "left_camber_deg" in rows[0] and "roll_centre_height_mm" in rows[0]
    assert figure.stat().st_size > 10_000


@pytest.mark.slow  # a sweep and its plots
def test_steer_sweep_table_and_plot(capsys, tmp_path):
    figure = tmp_path / "steer.png"
    code, out, _ = _run(capsys, "--sweep", "steer", "--rack-mm", "-25:25:5", "--plot",
                        str(figure))  # fmt: skip
    assert code == 0
    assert "ackermann [%]" in out and "rack [mm]" in out
    assert figure.stat().st_size > 10_000


def test_errors_name_the_option(capsys):
    code, _, err = _run(capsys, "--sweep", "steer", "--axle", "rear")
    assert code == 2 and "--axle" in err
    code, _, err = _run(capsys, "--sweep", "bump", "--travel-mm", "30:60")
    assert code == 2 and "--travel-mm" in err
    code, _, err = _run(capsys, "--plot", "x.png")
    assert code == 2 and "--sweep" in err
