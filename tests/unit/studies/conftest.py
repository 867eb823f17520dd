"""Fixtures of the study-file tests: a valid lap study to break one key at a time."""

from __future__ import annotations

from pathlib import Path

import pytest
from support import REFERENCE_CAR, REPO

LAP_STUDY = f"""schema_version = 1
name = "lap_study"
constraints = ["passed", "max_lat_acc_g >= 1.0"]

[vehicle]
folder = "{REFERENCE_CAR}"

[analysis]
kind = "lap"
track = "{REPO / "tracks" / "fsae_skidpad.csv"}"
step_m = 1.0

[[objectives]]
metric = "lap_time_s"

[[objectives]]
metric = "max_lat_acc_g"
goal = "maximise"

[[factors]]
name = "static_camber_deg"
keys = ["front.static_camber_deg", "rear.static_camber_deg"]
levels = [-2.0, -1.0, 0.0]

[[factors]]
key = "front.arb_rocker_lever_m"
range = "0.03:0.07:3"

[[factors]]
key = "front.damper_clicks"
levels = ["C13 R13", "C22 R22"]
"""


@pytest.fixture
def write_study(tmp_path: Path):
    """``write(text=LAP_STUDY, replace=(old, new)...)``: the study file path."""

    def write(*replacements: tuple[str, str], text: str = LAP_STUDY) -> Path:
        for old, new in replacements:
            assert old in text, f"fixture text has no {old!r}"
            text = text.replace(old, new)
        path = tmp_path / "study.toml"
        path.write_text(text)
        return path

    return write
