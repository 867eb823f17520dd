"""Fixtures of the study-engine tests: study files of the toy analysis (toy_analysis.py)."""

from __future__ import annotations

from pathlib import Path

import pytest
from support import REFERENCE_CAR

TOY = Path(__file__).with_name("toy_analysis.py")


@pytest.fixture
def toy_study(tmp_path: Path):
    """``make(options="", body="", name="toy")``: a study file of the toy analysis over
    front camber (-2, -1, 0 deg) and front pressure (70, 90 kPa), 6 cases; ``options``
    go into [analysis.options], ``body`` is appended."""

    def make(options: str = "", body: str = "", name: str = "toy") -> Path:
        text = f"""schema_version = 1
name = "{name}"
constraints = ["passed"]

[vehicle]
folder = "{REFERENCE_CAR}"

[analysis]
kind = "function"
function = "{TOY}:toy"

[analysis.options]
{options}

[[objectives]]
metric = "score"

[[factors]]
key = "front.static_camber_deg"
levels = [-2.0, -1.0, 0.0]

[[factors]]
key = "front.tyre_pressure_kpa"
levels = [70.0, 90.0]
{body}
"""
        path = tmp_path / f"{name}.toml"
        path.write_text(text)
        return path

    return make


@pytest.fixture(scope="session")
def toy_score():
    """The toy analysis's metric as a function of front camber (deg) and pressure (kPa)."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("toy_analysis", TOY)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.score
