"""The events CLI refuses bad set-up files with a message naming the parameter (checked
before any model is built, so these tests need no simulation)."""

import subprocess
import sys

import pytest
from support import REFERENCE_CAR, REPO

from fsae_mbs.cli import main

BASELINE = REFERENCE_CAR / "setups" / "baseline.toml"


@pytest.mark.parametrize(
    "old, new, named",
    [
        ("brake_balance_front = 0.62", "brake_balance_front = 0.62\nbrake_bias = 0.6",
         "brake_bias"),
        ("brake_balance_front = 0.62", "brake_balance_front = 0.95", "brake_balance_front"),
        ("spring_rate_n_per_m = 61294.4  # 350", "spring_rate_n_per_m = -5.0  # 350",
         "front.spring_rate_n_per_m"),
    ],
)  # fmt: skip
@pytest.mark.parametrize("command", [["event", "skidpad"], ["events"]])
def test_bad_setup_is_refused_naming_the_parameter(tmp_path, capsys, old, new, named, command):
    text = BASELINE.read_text()
    assert old in text
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace(old, new, 1))
    code = main([*command, str(REFERENCE_CAR), "--setup", str(bad), "--out", str(tmp_path / "out")])
    error = capsys.readouterr().err
    assert code == 2
    assert named in error and str(bad) in error
    assert not (tmp_path / "out").exists()  # refused before anything ran


def test_unknown_event_name_is_refused_by_the_parser():
    result = subprocess.run(
        [sys.executable, "-m", "fsae_mbs.cli", "event", "autocross", str(REFERENCE_CAR)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert result.returncode == 2 and "neither an event" in result.stderr  # nor a .toml file


@pytest.mark.slow  # starts every event script
def test_event_scripts_offer_quick_and_setup_options():
    for script in ("tilt", "brake", "acceleration", "skidpad", "ackermann", "step_steer"):
        result = subprocess.run(
            [sys.executable, str(REPO / "events" / f"{script}.py"), "--help"],
            capture_output=True, text=True, check=True,
        )  # fmt: skip
        assert "--quick" in result.stdout and "--setup" in result.stdout
