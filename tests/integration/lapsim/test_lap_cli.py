"""``fsae-mbs lap``: JSON and table output, set-up variation, errors, no Exudyn import."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from support import reference_data

from fsae_mbs.cli import main
from fsae_mbs.cli.lap_command import parse_variation

REPO = Path(__file__).resolve().parents[3]
VEHICLE = REPO / "vehicles" / "fsae_reference"
TRACKS = REPO / "tracks"
FSG = reference_data("tracks", "amz_fssim_FSG_centreline.csv")


def run_json(capsys, *args) -> dict:
    assert main(["lap", *map(str, args), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_json_report_of_the_acceleration_run(capsys):
    report = run_json(capsys, TRACKS / "fsae_acceleration.csv", VEHICLE, "--road-friction", "0.75")
    assert report["distance_m"] == pytest.approx(75.0)
    assert report["closed"] is False and report["road_friction"] == 0.75
    assert sum(report["sector_times_s"]) == pytest.approx(report["lap_time_s"], rel=1e-12)
    assert report["min_speed_kph"] == 0.0  # standing start
    # mean speed is the distance over the time, not an average of samples
    assert report["mean_speed_kph"] == pytest.approx(75.0 / report["lap_time_s"] * 3.6)
    for key in ("max_speed_kph", "max_lat_acc_g", "max_long_acc_g", "max_brake_g", "top_gear"):
        assert key in report


def test_fsg_lap_command(capsys):
    report = run_json(capsys, FSG, VEHICLE)
    assert report["closed"] is True
    assert report["distance_m"] == pytest.approx(307.9, abs=0.5)
    assert report["max_speed_kph"] > report["mean_speed_kph"] > report["min_speed_kph"] > 0


@pytest.mark.slow  # four plots
def test_readable_table(capsys, tmp_path):
    args = ["lap", str(TRACKS / "fsae_skidpad.csv"), str(VEHICLE), "--plot", str(tmp_path)]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "lap time" in text and "sector times" in text
    plots = sorted(path.name for path in tmp_path.glob("*.png"))
    assert plots == [f"fsae_skidpad_{name}.png" for name in ("gg", "map", "speed", "tyres")]


def test_vary_a_set_up_parameter(capsys):
    """Three front spring rates on the skidpad: one run each, values as asked; the softest
    spring rolls the car most in the circles (springs carry roll), which changes the time."""
    report = run_json(
        capsys, TRACKS / "fsae_skidpad.csv", VEHICLE, "--vary",
        "front.spring_rate_n_per_m=40000:80000:3",
    )  # fmt: skip
    variation = report["variation"]
    assert variation["parameter"] == "front.spring_rate_n_per_m"
    assert [run["value"] for run in variation["runs"]] == [40000.0, 60000.0, 80000.0]
    times = [run["lap_time_s"] for run in variation["runs"]]
    assert len(set(times)) == 3


@pytest.mark.slow  # a study, then a pool of processes
def test_vary_is_a_one_factor_study(capsys, tmp_path):
    """``--vary`` runs the one-factor study of the lap: a study file of the same factor,
    run by the study engine, gives the same lap time for every level, to the last digit
    (rear pressure moves the acceleration run's traction, so the levels differ)."""
    from fsae_mbs.studies import InProcess, StudyReader, load_study, run_study

    track = TRACKS / "fsae_acceleration.csv"
    levels = [70.0, 90.0]
    report = run_json(capsys, track, VEHICLE, "--vary", "rear.tyre_pressure_kpa=70,90")
    study_file = tmp_path / "rear_pressure.toml"
    study_file.write_text(
        "schema_version = 1\n"
        f"[vehicle]\nfolder = {str(VEHICLE)!r}\n"
        f"[analysis]\nkind = 'lap'\ntrack = {str(track)!r}\nstep_m = 0.5\n"
        "[[objectives]]\nmetric = 'lap_time_s'\n"
        f"[[factors]]\nkey = 'rear.tyre_pressure_kpa'\nlevels = {levels}\n"
    )
    run_study(load_study(study_file), tmp_path / "run", InProcess(), progress=False)
    table = StudyReader(tmp_path / "run").table().sort_values("rear.tyre_pressure_kpa")
    assert table["rear.tyre_pressure_kpa"].tolist() == levels
    vary_times = [run["lap_time_s"] for run in report["variation"]["runs"]]
    assert vary_times[0] != vary_times[1]
    assert table["min:lap_time_s"].tolist() == vary_times
    pooled = run_json(capsys, track, VEHICLE, "--vary", "rear.tyre_pressure_kpa=70,90",
                      "--workers", 2)  # fmt: skip
    assert pooled["variation"] == report["variation"]


def test_vary_a_parameter_the_model_does_not_see(capsys):
    report = run_json(capsys, TRACKS / "fsae_acceleration.csv", VEHICLE, "--vary",
                      "front.damper_clicks=C13 R13,C55 R55")  # fmt: skip
    runs = report["variation"]["runs"]
    assert runs[0]["lap_time_s"] == runs[1]["lap_time_s"]
    assert "no effect" in report["variation"]["note"]


def test_parse_variation():
    assert parse_variation("rear.spring_rate_n_per_m=1:3:3") == (
        "rear.spring_rate_n_per_m", [1.0, 2.0, 3.0])  # fmt: skip
    assert parse_variation("brake_balance_front=0.6,0.7") == ("brake_balance_front", [0.6, 0.7])


@pytest.mark.parametrize(
    "args, message",
    [
        (["--vary", "front.spring=1:2:3"], "unknown set-up parameter"),
        (["--vary", "front.spring_rate_n_per_m=1:2"], "is not LOW:HIGH:N"),
        (["--road-friction", "-1"], "road friction"),
    ],
)
def test_bad_options_are_refused(capsys, args, message):
    code = main(["lap", str(TRACKS / "fsae_acceleration.csv"), str(VEHICLE), *args])
    assert code == 2
    assert message in capsys.readouterr().err


def test_a_bad_vary_key_names_the_option_not_a_file(capsys):
    """Guards the --vary error: an unknown key was reported as the file '<cwd>/--vary',
    key 'factors[0].key'; now it names the option, with the nearest parameter."""
    args = ["lap", str(TRACKS / "fsae_acceleration.csv"), str(VEHICLE)]
    assert main([*args, "--vary", "front.spring_rate=40000:80000:3"]) == 2
    error = capsys.readouterr().err
    assert "error: '--vary': unknown set-up parameter 'front.spring_rate'" in error
    assert "did you mean 'front.spring_rate_n_per_m'?" in error
    assert "/--vary" not in error and "factors[0]" not in error
    assert main([*args, "--vary", "front.spring_rate_n_per_m=1000,60000"]) == 2
    assert "'--vary': {'front.spring_rate_n_per_m': 1000.0}" in capsys.readouterr().err


def test_the_vary_table_has_column_headers(capsys):
    """Guards the --vary table: its rows had no column headers."""
    args = ["lap", str(TRACKS / "fsae_skidpad.csv"), str(VEHICLE), "--step", "1.0"]
    assert main([*args, "--vary", "rear.tyre_pressure_kpa=70,90"]) == 0
    lines = capsys.readouterr().out.splitlines()
    title = next(i for i, line in enumerate(lines) if "varying rear.tyre_pressure_kpa" in line)
    assert lines[title + 1].split() == ["value", "lap", "time", "s", "change", "s", "max",
                                        "lateral", "g"]  # fmt: skip
    values = [line.split() for line in lines[title + 2 : title + 4]]
    assert [row[0] for row in values] == ["70", "90"]
    assert float(values[0][2]) == pytest.approx(0.0, abs=5e-4)  # 70 kPa is the baseline


def test_bad_track_file_names_the_row(capsys, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# x_m,y_m,w_tr_right_m,w_tr_left_m\n0,0,1,1\n1,nan,1,1\n2,0,1,1\n")
    assert main(["lap", str(bad), str(VEHICLE)]) == 2
    err = capsys.readouterr().err
    assert "bad.csv" in err and "row 3" in err


def test_lap_command_does_not_import_exudyn():
    """The quasi-static layer must never pay for the multibody engine."""
    code = (
        "import sys, io, contextlib\n"
        "from fsae_mbs.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    assert main(['lap', {str(TRACKS / 'fsae_skidpad.csv')!r}, {str(VEHICLE)!r}]) == 0\n"
        "import fsae_mbs.lapsim\n"
        "assert 'exudyn' not in sys.modules, 'exudyn was imported'\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=REPO)
    assert result.returncode == 0, result.stderr
