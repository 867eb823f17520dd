"""The full model runs on an MF 6.1 tyre file (MFeval's FSAE defaults, TYRESIDE Left).

References: the file's own vertical spring (``OperatingPoint.deflection`` at the set-up
pressure, which the static equilibrium must reproduce wheel by wheel), and symmetry: a
one-sided file mirrored on the right-hand wheels makes a mirror-symmetric car, which
drives straight with equal left and right loads and opposite side forces.
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from support import reference_data

from fsae_mbs import load_vehicle
from fsae_mbs.mbs import Simulation, SimulationSettings
from fsae_mbs.tyre import Pac2002Tyre

MF61_FILE = "MFeval_FSAE_Defaults_MF61.tir"
OWN_TYRE_LINE = 'file = "tyre/fsae_r25b_18x6-10.tir"'


@pytest.fixture
def mf61_car(car_copy):
    """The reference car with the MF 6.1 file as its tyre (a copy in tmp_path)."""
    source = reference_data("tyre", MF61_FILE)
    shutil.copy(source, car_copy / "tyre" / MF61_FILE)
    toml = car_copy / "vehicle.toml"
    text = toml.read_text()
    assert text.count(OWN_TYRE_LINE) == 1  # the [tyre] entry this test replaces
    toml.write_text(text.replace(OWN_TYRE_LINE, f'file = "tyre/{MF61_FILE}"'))
    return load_vehicle(car_copy)


def test_full_model_runs_straight_on_an_mf61_tyre(mf61_car, speed_hold):
    tyre = Pac2002Tyre.from_tir(mf61_car.tyre_file)
    assert tyre.fittyp == 61 and tyre.tyre_side == "LEFT"
    settings = SimulationSettings(
        end_time_s=0.5, initial_speed_m_per_s=15.0, initial_gear=2, output_interval_s=0.01
    )
    simulation = Simulation(mf61_car, speed_hold(15.0, gear=2), settings)
    result = simulation.run()
    assert result.final("time_s") == pytest.approx(0.5, abs=0.011)
    # the static start sits on the MF 6.1 file's spring (its Cz, PFZ1 at the set-up pressure)
    for code, wheel in simulation.static.wheels.items():
        axle = "front" if code[0] == "f" else "rear"
        point = tyre.operating_point(mf61_car.setup.axle(axle).tyre_pressure_pa)
        expected_mm = point.deflection(wheel["fz_n"]) * 1e3
        assert wheel["tyre_deflection_mm"] == pytest.approx(expected_mm, rel=1e-6), code
    # mirrored right-hand tyres: the file's side force at zero slip (ply-steer,
    # conicity) changes side with them, so the car stays symmetric and straight
    assert abs(result.final("fy_fl_n")) > 1.0
    np.testing.assert_allclose(result["fy_fl_n"], -result["fy_fr_n"], rtol=1e-6, atol=1e-6)
    for name in ("fz_fl_n", "fz_fr_n", "fz_rl_n", "fz_rr_n", "speed_m_per_s"):
        assert np.all(np.isfinite(result[name])), name
    np.testing.assert_allclose(result["fz_fl_n"], result["fz_fr_n"], rtol=1e-6)
    np.testing.assert_allclose(result["fz_rl_n"], result["fz_rr_n"], rtol=1e-6)
    assert np.max(np.abs(result["chassis_y_m"])) < 1e-3
    assert np.max(np.abs(result["speed_m_per_s"] - 15.0)) < 0.3
