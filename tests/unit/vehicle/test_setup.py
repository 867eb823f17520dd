"""The set-up: validation, round trip through the file form, dotted-name changes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from support import REFERENCE_CAR

from fsae_mbs import InputError, Setup, load_setup
from fsae_mbs.vehicle import DamperClicks

BASELINE = REFERENCE_CAR / "setups" / "baseline.toml"


def test_round_trip_through_file_form():
    setup = load_setup(BASELINE)
    assert Setup.from_dict(setup.to_dict()) == setup


def test_with_values_changes_one_parameter_in_file_units():
    setup = load_setup(BASELINE)
    changed = setup.with_values({"front.static_camber_deg": -1.5, "brake_balance_front": 0.6})
    assert changed.front.static_camber_rad == pytest.approx(math.radians(-1.5))
    assert changed.brake_balance_front == 0.6
    assert changed.rear == setup.rear


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"front.spring_rate_n_per_mm": 60.0}, "front.spring_rate_n_per_mm"),
        ({"front.tyre_pressure_kpa": 900.0}, "outside the allowed range"),
        ({"rear.damper_clicks": "C19 R13"}, "rear.damper_clicks"),
        ({"brake_balance_front": float("nan")}, "not a finite number"),
    ],
)
def test_bad_values_are_refused_by_name(values, message):
    with pytest.raises(InputError, match=message.replace(".", r"\.")):
        load_setup(BASELINE).with_values(values)


def test_unknown_key_in_setup_file_names_file_and_key(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(BASELINE.read_text().replace("[rear]", "[rear]\nheave_spring = 1.0"))
    with pytest.raises(InputError) as caught:
        load_setup(bad)
    assert "bad.toml" in str(caught.value) and "rear.heave_spring" in str(caught.value)


def test_spring_perch_offset_is_optional_and_in_file_units(tmp_path):
    """Guards the set-up key for ride height: absent (older set-up files) it is 0, the
    perch that holds the design position; it reads in mm, within +-20 mm."""
    without = tmp_path / "old.toml"
    without.write_text(BASELINE.read_text().replace("spring_perch_offset_mm = 0.0", "# none"))
    assert "spring_perch_offset_mm =" not in without.read_text()
    assert load_setup(without) == load_setup(BASELINE)
    assert load_setup(without).rear.spring_perch_offset_m == 0.0
    raised = load_setup(BASELINE).with_values({"front.spring_perch_offset_mm": 2.5})
    assert raised.front.spring_perch_offset_m == pytest.approx(2.5e-3)
    assert raised.to_dict()["front"]["spring_perch_offset_mm"] == pytest.approx(2.5)
    with pytest.raises(InputError, match="front.spring_perch_offset_mm"):
        load_setup(BASELINE).with_values({"front.spring_perch_offset_mm": 25.0})


def test_damper_clicks_parse_and_print():
    clicks = DamperClicks.parse("C05 R42")
    assert (clicks.bump_low, clicks.bump_high, clicks.rebound_low, clicks.rebound_high) == (
        0,
        5,
        4,
        2,
    )
    assert str(clicks) == "C05 R42"


def test_four_slope_damper_is_continuous_and_piecewise_linear(reference_vehicle):
    damper = reference_vehicle.damper("front")
    # docs/procedures.md, Four-slope damper: continuous at the knees, slopes r_bl, r_bh, r_rl, r_rh.
    for knee, low in (
        (damper.knee_rebound_m_per_s, damper.rebound_low),
        (-damper.knee_bump_m_per_s, damper.bump_low),
    ):
        assert damper.force(knee + 1e-9) == pytest.approx(damper.force(knee - 1e-9), abs=1e-4)
        assert damper.force(knee) == pytest.approx(low * knee)
    v = np.array([-0.3, -0.2, 0.2, 0.3])
    slopes = np.diff(damper.force(v))[[0, 2]] / 0.1
    np.testing.assert_allclose(slopes, [damper.bump_high, damper.rebound_high])
    assert damper.force(0.0) == 0.0
