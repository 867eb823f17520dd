"""The aero map of the minimum-lap-time problem (vehicles/fsae_reference/aero_map.toml)."""

from __future__ import annotations

from pathlib import Path

import pytest

from fsae_mbs.errors import InputError
from fsae_mbs.ocp.aero import AERO_MAP_FILE, load_aero_map
from fsae_mbs.vehicle.folder import load_vehicle

REPO = Path(__file__).resolve().parents[3]
VEHICLE_DIR = REPO / "vehicles" / "fsae_reference"


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(VEHICLE_DIR)


def test_map_reproduces_vehicle_aero_at_design(vehicle):
    """At design ride heights the map is vehicle.toml's ClA, front share and CdA."""
    front, rear, drag = load_aero_map(vehicle).coefficients(0.0, 0.0)
    aero = vehicle.aero
    assert front + rear == pytest.approx(aero.downforce_area_m2, rel=1e-9)
    assert front / (front + rear) == pytest.approx(aero.centre_of_pressure_front, rel=1e-9)
    assert drag == pytest.approx(aero.drag_area_m2, rel=1e-9)


def test_lowering_adds_downforce_and_attitude_costs_it(vehicle):
    """Ground effect (the documented assumption): 10 mm lower -> more downforce at both
    axles; side-slip, steer and roll only ever take downforce away."""
    aero_map = load_aero_map(vehicle)
    design = aero_map.coefficients(0.0, 0.0)
    lower = aero_map.coefficients(-0.010, -0.010)
    assert lower[0] > design[0] and lower[1] > design[1]
    yawed = aero_map.coefficients(0.0, 0.0, side_slip=0.1, steer=0.2, roll=0.04)
    assert yawed[0] < design[0] and yawed[1] < design[1]
    assert aero_map.minimum_drop_front_m > 0.0 and aero_map.minimum_drop_rear_m > 0.0


def _write(tmp_path, text):
    path = tmp_path / AERO_MAP_FILE
    path.write_text(text)
    return path


def test_unknown_key_names_file_and_key(vehicle, tmp_path):
    text = (VEHICLE_DIR / AERO_MAP_FILE).read_text().replace("nominal_m2 = 1.2", "nominal_m3 = 1.2")
    path = _write(tmp_path, text)
    with pytest.raises(InputError) as error:
        load_aero_map(vehicle, path)
    assert error.value.key == "drag.nominal_m3" and error.value.file == path


def test_map_contradicting_vehicle_toml_is_refused(vehicle, tmp_path):
    text = (
        (VEHICLE_DIR / AERO_MAP_FILE).read_text().replace("nominal_m2 = 1.35", "nominal_m2 = 1.6")
    )
    with pytest.raises(InputError, match="contradicts vehicle.toml") as error:
        load_aero_map(vehicle, _write(tmp_path, text))
    assert error.value.key == "downforce_front.nominal_m2"


def test_minimum_clearance_above_design_is_refused(vehicle, tmp_path):
    text = (
        (VEHICLE_DIR / AERO_MAP_FILE)
        .read_text()
        .replace("minimum_rear_mm = 30.0", "minimum_rear_mm = 90.0")
    )
    with pytest.raises(InputError, match="minimum clearance") as error:
        load_aero_map(vehicle, _write(tmp_path, text))
    assert error.value.key == "ride_height.minimum_rear_mm"
