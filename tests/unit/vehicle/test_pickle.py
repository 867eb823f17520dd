"""The vehicle and its set-up pickle (process-pool and Dask workers receive them by
pickle) and come back equal, with the same hashes, the same tyre data and the same
kinematics; they stay frozen."""

from __future__ import annotations

import dataclasses
import multiprocessing
import pickle
from concurrent.futures import ProcessPoolExecutor

import pytest

from fsae_mbs._frozen import FrozenMap
from fsae_mbs.kinematics import axle_metrics
from fsae_mbs.result import data_hash, vehicle_hashes


def _round_trip(value):
    return pickle.loads(pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL))


def test_vehicle_round_trip_is_equal_with_the_same_hashes(reference_vehicle):
    copy = _round_trip(reference_vehicle)
    assert copy == reference_vehicle
    assert data_hash(copy) == data_hash(reference_vehicle)
    assert vehicle_hashes(copy) == vehicle_hashes(reference_vehicle)
    assert copy.tyre.coefficients == reference_vehicle.tyre.coefficients
    assert (
        copy.front.hardpoints["wheel_center"] == reference_vehicle.front.hardpoints["wheel_center"]
    )


def test_setup_round_trip_is_equal(reference_vehicle):
    setup = reference_vehicle.setup
    assert _round_trip(setup) == setup
    assert data_hash(_round_trip(setup)) == data_hash(setup)


def test_a_used_tyre_still_pickles_and_gives_the_same_forces(reference_vehicle):
    tyre = reference_vehicle.tyre
    pressure = reference_vehicle.setup.front.tyre_pressure_pa
    # Fz 800 N, slip ratio 0.05, slip angle 0.05 rad, no camber, 15 m/s.
    forces = tyre.forces_scalar(800.0, 0.05, 0.05, 0.0, 15.0, pressure)  # builds its fast path
    assert _round_trip(tyre).forces_scalar(800.0, 0.05, 0.05, 0.0, 15.0, pressure) == forces


def test_with_setup_keeps_the_same_tyre_object(reference_vehicle):
    setup = reference_vehicle.setup.with_values({"front.tyre_pressure_kpa": 80.0})
    changed = reference_vehicle.with_setup(setup)
    assert changed.tyre is reference_vehicle.tyre
    assert changed.setup == setup and changed != reference_vehicle


def test_vehicle_stays_frozen(reference_vehicle):
    with pytest.raises(dataclasses.FrozenInstanceError):
        reference_vehicle.name = "other"
    with pytest.raises(TypeError):
        reference_vehicle.front.hardpoints["wheel_center"] = None
    with pytest.raises(ValueError):
        reference_vehicle.mass.centre_of_mass_m[0] = 0.0
    assert isinstance(reference_vehicle.front.hardpoints, FrozenMap)


def test_a_process_pool_worker_computes_the_same_axle_metrics(reference_vehicle):
    # "spawn": the worker starts fresh and gets the car only through its pickle.
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=1, mp_context=context) as pool:
        remote = pool.submit(axle_metrics, reference_vehicle, "front").result(timeout=300)
    assert remote == axle_metrics(reference_vehicle, "front")


def test_frozen_map_is_read_only_and_equal_to_its_dict():
    mapping = FrozenMap({"a": 1.0, "b": 2.0})
    assert mapping == {"a": 1.0, "b": 2.0} and list(mapping) == ["a", "b"]
    assert _round_trip(mapping) == mapping
    with pytest.raises(AttributeError):
        mapping._items = {}
    with pytest.raises(TypeError):
        hash(mapping)
