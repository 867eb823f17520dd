"""The quadratic suspension meta-model (docs/procedures.md, Suspension meta-model)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from fsae_mbs.errors import InputError
from fsae_mbs.ocp.metamodel import TERM_NAMES, fit_axle_metamodel, fit_quadratic
from fsae_mbs.vehicle.folder import load_vehicle

REPO = Path(__file__).resolve().parents[3]

#: Front ride height of the published F1 heave-spring case (docs/procedures.md): h_f in
#: mm against Fl, Fr in kN and Kh in kN/m, terms in TERM_NAMES order. Used as a known
#: quadratic that the fit must recover.
PUBLISHED_H_F_MM = [
    -2.53e1,
    -3.70e0,
    -3.70e0,
    -1.19e-3,
    -1.07e-1,
    1.22e-1,
    9.77e-4,
    -1.07e-1,
    9.77e-4,
    3.13e-6,
]


def test_fit_recovers_a_known_quadratic():
    rng = np.random.default_rng(7)
    fl, fr = rng.uniform(1e3, 10e3, 60), rng.uniform(1e3, 10e3, 60)  # N
    k = rng.uniform(100e3, 1100e3, 60)  # N/m
    terms = [
        np.ones(60),
        fl / 1e3,
        fr / 1e3,
        k / 1e3,
        (fl / 1e3) ** 2,
        fl * fr / 1e6,
        fl * k / 1e6,
        (fr / 1e3) ** 2,
        fr * k / 1e6,
        (k / 1e3) ** 2,
    ]
    height_m = 1e-3 * np.dot(PUBLISHED_H_F_MM, terms)
    fit = fit_quadratic(fl, fr, k, height_m)
    assert len(fit.coefficients) == len(TERM_NAMES)
    np.testing.assert_allclose(1e3 * fit.coefficients, PUBLISHED_H_F_MM, rtol=1e-7, atol=1e-12)
    assert fit.max_error < 1e-12
    assert fit(fl[3], fr[3], k[3]) == pytest.approx(height_m[3], rel=1e-12)


def test_too_few_stiffness_levels_is_refused():
    fl, fr = np.meshgrid(np.linspace(100, 900, 4), np.linspace(100, 900, 4))
    with pytest.raises(InputError, match="determine only"):
        fit_quadratic(fl.ravel(), fr.ravel(), np.full(16, 5e4), fl.ravel() * 1e-5)


@pytest.fixture(scope="module")
def front_model():
    vehicle = load_vehicle(REPO / "vehicles" / "fsae_reference")
    return vehicle, fit_axle_metamodel(vehicle, "front")


def test_reference_front_axle_fit_is_symmetric_and_centred(front_model):
    """A symmetric axle: swapping the loads mirrors the roll and keeps the ride height; at
    the static loads the fit is near the design position (zero roll, design height)."""
    vehicle, meta = front_model
    k0 = meta.baseline_stiffness_n_per_m
    assert meta.roll(500.0, 1200.0, k0) == pytest.approx(-meta.roll(1200.0, 500.0, k0), abs=1e-9)
    assert meta.ride_height(500.0, 1200.0, k0) == pytest.approx(meta.ride_height(1200.0, 500.0, k0))
    static = 0.5 * vehicle.static_axle_loads_n()["front"]
    design = float(vehicle.front.hardpoints["ride_height"].position[2])
    assert abs(meta.roll(static, static, k0)) < 1e-9
    assert abs(meta.ride_height(static, static, k0) - design) < 3.0 * meta.ride_height.rms_error
    # more load on the right wheel rolls the car right side down (ISO 8855: positive)
    assert meta.roll(static - 300.0, static + 300.0, k0) > 0.0


def test_stiffer_springs_hold_the_car_up(front_model):
    """Under 400 N more per wheel the axle drops less with springs 30 % stiffer."""
    vehicle, meta = front_model
    k0 = meta.baseline_stiffness_n_per_m
    static = 0.5 * vehicle.static_axle_loads_n()["front"]
    drop_soft = meta.ride_height(static, static, k0) - meta.ride_height(
        static + 400, static + 400, k0
    )
    drop_stiff = meta.ride_height(static, static, 1.3 * k0) - meta.ride_height(
        static + 400, static + 400, 1.3 * k0
    )
    assert 0.0 < drop_stiff < drop_soft


def test_fit_error_is_small_against_the_sampled_response(front_model):
    """The quadratic cannot follow the bump stops exactly; its RMS error stays below a
    tenth of the ride-height and roll spans it fits (the errors are reported)."""
    _, meta = front_model
    errors = meta.fit_errors()
    assert set(errors) == {
        "ride_height_rms_mm",
        "ride_height_max_mm",
        "roll_rms_deg",
        "roll_max_deg",
    }
    loads = np.linspace(*meta.load_range_n, 5)
    fl, fr = np.meshgrid(loads, loads)
    k0 = meta.baseline_stiffness_n_per_m
    height_span = np.ptp(meta.ride_height(fl, fr, k0))
    roll_span = np.ptp(meta.roll(fl, fr, k0))
    assert meta.ride_height.rms_error < 0.1 * height_span
    assert meta.roll.rms_error < 0.1 * roll_span
    assert meta.samples >= 3 * len(TERM_NAMES)
