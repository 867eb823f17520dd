"""The calibration script (calibration/calibrate.py): candidate values reach the vehicle through
its files, and the calibrated brake capacity sits inside the analytic lock window."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).resolve().parents[3] / "calibration" / "calibrate.py"


@pytest.fixture(scope="module")
def calibrate():
    spec = importlib.util.spec_from_file_location("calibrate", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_set_toml_value_keeps_comments_and_other_sections(calibrate):
    text = "[front]\nx_mm = 25.0  # ASSUMED\n\n[rear]\nx_mm = 25.0  # ASSUMED\n"
    out = calibrate.set_toml_value(text, "rear.x_mm", 15.0)
    assert out == "[front]\nx_mm = 25.0  # ASSUMED\n\n[rear]\nx_mm = 15.0  # ASSUMED\n"
    added = calibrate.set_toml_value(text, "front.y_nm", 2.0)
    assert "[front]\nx_mm = 25.0  # ASSUMED\ny_nm = 2.0\n" in added
    with pytest.raises(KeyError, match=r"\[steering\]"):
        calibrate.set_toml_value(text, "steering.k", 1.0)


def test_candidate_values_reach_the_loaded_vehicle(calibrate, tmp_path):
    car = calibrate.vehicle_with(
        {"brakes.max_total_torque_nm": 1111.0, calibrate.TORQUE_SCALE: 0.5}, tmp_path
    )
    shipped = calibrate.vehicle_with({}, tmp_path)
    assert car.brakes.max_total_torque_nm == 1111.0
    assert car.powertrain.torque_curve_nm == pytest.approx(
        [0.5 * t for t in shipped.powertrain.torque_curve_nm], abs=0.01
    )


def test_calibrated_brakes_lock_the_rears_not_the_fronts(calibrate):
    """Source: the baseline brake test fails with the rears locked and the fronts not. The
    quasi-static window (rear lock at full downforce < capacity < front lock with the rears
    sliding and no downforce) must hold the vehicle.toml value."""
    window = calibrate.brake_window()
    shipped = calibrate.vehicle_with({}, Path(calibrate.tempfile.mkdtemp()))
    capacity = shipped.brakes.max_total_torque_nm
    assert window["rear_lock_at_rest_nm"] < window["rear_lock_at_start_nm"]
    assert window["rear_lock_at_start_nm"] < capacity < window["front_lock_at_rest_nm"]
    # the rears sliding lower the front lock torque, so the downforce-free one binds
    assert window["front_lock_at_rest_nm"] < window["front_lock_at_start_nm"]
