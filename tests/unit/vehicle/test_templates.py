"""Vehicle templates and tyre models chosen by registered name (fsae_mbs.vehicle.templates).

The shipped folders load through the registry to the same cars as before: the numbers
checked are the ones their files give (vehicles/*/vehicle.toml and the reference .tir).
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from support import REFERENCE_CAR, REPO

from fsae_mbs.errors import InputError
from fsae_mbs.io.schema import Table
from fsae_mbs.plugins import TEMPLATES, TYRE_MODELS
from fsae_mbs.tyre import Pac2002Tyre
from fsae_mbs.tyre.simple_pacejka import SimplePacejkaTyre
from fsae_mbs.vehicle import Vehicle
from fsae_mbs.vehicle.double_track import DoubleTrackVehicle, load_double_track
from fsae_mbs.vehicle.folder import load_multibody, load_vehicle

F1 = REPO / "vehicles" / "f1_limebeer2014"


@pytest.fixture
def f1_copy(tmp_path):
    target = tmp_path / "f1"
    shutil.copytree(F1, target)
    return target


def _edit(path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, f"test set-up: {old!r} not in {path.name}"
    path.write_text(text.replace(old, new, 1))


def test_the_package_registers_its_templates_and_tyre_models():
    assert {"multibody", "double_track"} <= set(TEMPLATES.names())
    assert {"PAC2002", "simple_pacejka"} <= set(TYRE_MODELS.names())
    assert TEMPLATES.load("multibody") is load_multibody
    assert TEMPLATES.load("double_track") is load_double_track
    assert TYRE_MODELS.load("PAC2002") is Pac2002Tyre
    assert TYRE_MODELS.load("simple_pacejka") is SimplePacejkaTyre


def test_the_reference_car_loads_as_before():
    # No template key: the multibody car; no [tyre] model: PAC2002 from the .tir's
    # PROPERTY_FILE_FORMAT = 'PAC2002'. Values from vehicle.toml and the .tir.
    car = load_vehicle(REFERENCE_CAR)
    assert type(car) is Vehicle and type(car.tyre) is Pac2002Tyre
    assert car.name == "fsae_reference" and car.mass.total_mass_kg == 275.0
    assert car.tyre.unloaded_radius == 0.239192 and car.tyre.fittyp == 6
    assert car.tyre.coefficients == Pac2002Tyre.from_tir(car.tyre_file).coefficients
    direct = load_multibody(REFERENCE_CAR, Table.read(REFERENCE_CAR / "vehicle.toml"))
    assert direct == car


def test_the_f1_car_loads_as_before():
    car = load_vehicle(F1)
    assert type(car) is DoubleTrackVehicle and type(car.tyre) is SimplePacejkaTyre
    assert car == load_double_track(F1)
    # vehicle.toml: 660 kg, a 0.33 m tyre whose lateral peak is 1.80 at 2000 N
    assert car.mass_kg == 660.0 and car.tyre.radius_m == 0.33 and car.tyre.mu_y1 == 1.80


def test_naming_the_default_tyre_model_changes_nothing(car_copy, f1_copy):
    reference = load_vehicle(REFERENCE_CAR).tyre
    _edit(car_copy / "vehicle.toml", 'file = "tyre/', 'model = "PAC2002"\nfile = "tyre/')
    named = load_vehicle(car_copy).tyre
    assert named.coefficients == reference.coefficients
    fz = np.linspace(200.0, 1500.0, 5)
    assert np.array_equal(named.evaluate(fz, 0.05, 0.08).fy, reference.evaluate(fz, 0.05, 0.08).fy)
    _edit(f1_copy / "vehicle.toml", 'model = "simple_pacejka"', "")
    assert load_vehicle(f1_copy).tyre == load_vehicle(F1).tyre


def test_unknown_template_names_file_key_and_registered_templates(f1_copy):
    _edit(f1_copy / "vehicle.toml", 'template = "double_track"', 'template = "double_trak"')
    with pytest.raises(InputError) as caught:
        load_vehicle(f1_copy)
    assert caught.value.file == f1_copy / "vehicle.toml" and caught.value.key == "template"
    message = str(caught.value)
    assert "multibody" in message and "double_track" in message
    assert "did you mean 'double_track'" in message


@pytest.mark.parametrize("folder", ["reference", "f1"])
def test_unknown_tyre_model_names_file_key_and_registered_models(folder, car_copy, f1_copy):
    if folder == "reference":
        root = car_copy
        _edit(root / "vehicle.toml", 'file = "tyre/', 'model = "MF99"\nfile = "tyre/')
    else:
        root = f1_copy
        _edit(root / "vehicle.toml", 'model = "simple_pacejka"', 'model = "MF99"')
    with pytest.raises(InputError) as caught:
        load_vehicle(root)
    assert caught.value.file == root / "vehicle.toml" and caught.value.key == "tyre.model"
    assert "PAC2002" in str(caught.value) and "simple_pacejka" in str(caught.value)


def test_a_tyre_model_given_by_the_wrong_route_is_refused(car_copy, f1_copy):
    # simple_pacejka has no property file; PAC2002 is not given as numbers.
    _edit(car_copy / "vehicle.toml", 'file = "tyre/', 'model = "simple_pacejka"\nfile = "tyre/')
    with pytest.raises(InputError, match="not read from a property file") as caught:
        load_vehicle(car_copy)
    assert caught.value.key == "tyre.model"
    _edit(f1_copy / "vehicle.toml", 'model = "simple_pacejka"', 'model = "PAC2002"')
    with pytest.raises(InputError, match="not given as numbers") as caught:
        load_vehicle(f1_copy)
    assert caught.value.key == "tyre.model"


def test_the_double_track_car_refuses_a_setup():
    setup = REFERENCE_CAR / "setups" / "baseline.toml"
    with pytest.raises(InputError, match="takes no set-up") as caught:
        load_vehicle(F1, setup=setup)
    assert caught.value.file == F1 / "vehicle.toml" and caught.value.key == "template"
