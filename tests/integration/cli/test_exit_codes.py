"""Exit codes of the ``fsae-mbs`` commands (README's table, ``fsae-mbs --help``): 0 when
every run completed, with a PASS or a FAIL verdict; 1 when a run ended in ERROR, and with
``--strict`` on a FAIL verdict too; 2 for bad input, with nothing written. The events run
on the tests' bicycle plant (tests/plant_backend.py), the lap on the quasi-static model."""

from __future__ import annotations

import json

import pytest
from plant_backend import DivergingPlant, NoTiltPlant, PlantBackend
from support import REFERENCE_CAR, REPO

from fsae_mbs.cli import main
from fsae_mbs.cli.exit_codes import exit_code
from fsae_mbs.events import registry


@pytest.fixture
def on_plant(monkeypatch):
    """Make the CLI's events run on ``backend`` (the plant) instead of the full model."""

    def use(backend) -> None:
        run_event, run_all = registry.run_event, registry.run_all
        monkeypatch.setattr(
            registry, "run_event", lambda name, car, **o: run_event(name, car, **o, backend=backend)
        )
        monkeypatch.setattr(registry, "run_all",
                            lambda car, **o: run_all(car, **o, backend=backend))  # fmt: skip

    return use


def test_exit_code_of_statuses():
    """The table: an ERROR anywhere is 1; a FAIL verdict is 0, or 1 with --strict."""
    assert exit_code([]) == 0
    assert exit_code(["passed", "failed"]) == 0
    assert exit_code(["passed", "failed"], strict=True) == 1
    assert exit_code(["passed", "error"]) == 1
    assert exit_code(["passed"], strict=True) == 0


@pytest.mark.parametrize(
    ("event", "backend", "status", "code", "strict_code"),
    [
        # (the long tier: a whole event on the plant, twice)
        pytest.param("ackermann", PlantBackend(), "passed", 0, 0, marks=pytest.mark.slow),
        # no grip: the car ran and lost the line at every speed, a FAIL verdict
        pytest.param("skidpad", PlantBackend(friction=0.2), "failed", 0, 1, marks=pytest.mark.slow),
        ("brake", DivergingPlant(), "error", 1, 1),
    ],
)
def test_event_exit_code_follows_its_status(
    on_plant, tmp_path, capsys, event, backend, status, code, strict_code
):
    """Guards the event exit codes: a run that ended in ERROR exited 0, as did a FAIL."""
    on_plant(backend)
    out = tmp_path / "out"
    args = ["event", event, str(REFERENCE_CAR), "--quick", "--out", str(out)]
    assert main(args) == code
    assert json.loads((out / event / "summary.json").read_text())["status"] == status
    assert main([*args, "--strict"]) == strict_code


@pytest.mark.slow  # every event on the plant
def test_events_exit_1_when_one_event_ends_in_error(on_plant, tmp_path, capsys):
    """Guards ``fsae-mbs events``: the plant's tilt test is an ERROR, the others complete."""
    on_plant(NoTiltPlant())
    out = tmp_path / "out"
    assert main(["events", str(REFERENCE_CAR), "--quick", "--out", str(out)]) == 1
    summaries = json.loads((out / "events_summary.json").read_text())
    assert summaries["tilt"]["status"] == "error"
    assert all(summaries[name]["status"] != "error" for name in summaries if name != "tilt")


def test_a_lap_that_cannot_run_exits_1_and_bad_input_exits_2(tmp_path, capsys):
    """Guards ``fsae-mbs lap``: a lap that ended in ERROR (on a road of friction 0.001 the
    car cannot pull away) exited 2, as bad input does; bad input still exits 2, and
    writes nothing."""
    track = REPO / "tracks" / "fsae_acceleration.csv"
    plots = tmp_path / "plots"
    lap = ["lap", str(track), str(REFERENCE_CAR), "--plot", str(plots)]
    assert main([*lap, "--road-friction", "0.001"]) == 1
    assert "cannot pull away" in capsys.readouterr().err
    assert main(["lap", str(tmp_path / "missing.csv"), str(REFERENCE_CAR)]) == 2
    assert main([*lap, "--setup", str(tmp_path / "missing.toml")]) == 2
    assert not plots.exists()


def test_help_states_the_exit_codes(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    text = capsys.readouterr().out
    assert "exit codes" in text and "--strict" in text
    for code in ("0 ", "1 ", "2 "):
        assert f"\n  {code}" in text


TOY_STUDY = """schema_version = 1
name = "toy"

[vehicle]
folder = "{car}"

[analysis]
kind = "function"
function = "{toy}:toy"

[analysis.options]
{options}

[[objectives]]
metric = "score"

[[factors]]
key = "front.static_camber_deg"
levels = [-2.0, -1.0]
"""


@pytest.mark.parametrize(("options", "code"), [("", 0), ("fail_at = -1.0", 1)])
def test_study_run_exits_1_when_a_case_ends_in_error(tmp_path, capsys, options, code):
    """Guards ``fsae-mbs study run``: a study whose case raised (the toy analysis of
    tests/integration/studies, failing at -1 deg) exited 0."""
    toy = REPO / "tests" / "integration" / "studies" / "toy_analysis.py"
    study = tmp_path / "toy.toml"
    study.write_text(TOY_STUDY.format(car=REFERENCE_CAR, toy=toy, options=options))
    out = tmp_path / "out"
    run = ["study", "run", str(study), "--out", str(out), "--workers", "1", "--no-progress"]
    assert main(run) == code
