"""The rear differential's law (fsae_mbs.vehicle.differential): the closed-form split of each
kind, and one set of equations evaluated on floats, arrays and CasADi alike.

Values: the reference car's unit (vehicles/fsae_reference/vehicle.toml: limited slip,
preload 20 N m, bias ratio 2.5), the F1 car's viscous coupling (vehicles/f1_limebeer2014/
vehicle.toml: 10.47 N m s/rad). Signs: ``dw = w_right - w_left``; the locking torque goes
to the left wheel, ``T_left = T_in / 2 + T_lock``.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from support import REPO

from fsae_mbs.errors import InputError
from fsae_mbs.tyre.backend import FLOAT, NUMPY
from fsae_mbs.vehicle.differential import SLIP_ZONE_RAD_PER_S, Differential
from fsae_mbs.vehicle.double_track import load_double_track

#: The reference car's unit by hand: C(T) = 20 + |T| / 2 (1.5 / 3.5).
PACK = Differential("limited_slip", preload_nm=20.0, drive_bias_ratio=2.5, coast_bias_ratio=2.5)


def _pack_capacity(torque_nm: float, bias: float = 2.5, preload: float = 20.0) -> float:
    return preload + 0.5 * abs(torque_nm) * (bias - 1.0) / (bias + 1.0)


def test_the_vehicles_differentials(reference_vehicle):
    # the file's one bias ratio on both ramps
    assert Differential.from_powertrain(reference_vehicle.powertrain) == PACK
    f1 = Differential.from_double_track(load_double_track(REPO / "vehicles" / "f1_limebeer2014"))
    assert f1 == Differential("viscous", viscous_nm_s_per_rad=10.47)


def test_open_differential_splits_equally():
    open_ = Differential("open")
    for dw in (-30.0, 0.0, 12.0):
        assert open_.locking_torque_nm(400.0, dw) == 0.0
    assert open_.held_locking_torque_nm(400.0, 150.0) == 0.0  # whatever the tyres ask
    assert open_.wheel_torques_nm(400.0, 0.0) == (200.0, 200.0)
    # the weaker tyre limits both: 2 min(l, r)
    assert open_.largest_input_torque_nm(300.0, 120.0) == 240.0


def test_spool_gives_the_split_the_tyres_demand():
    spool = Differential("spool")
    # the tyres of a locked axle ask for 300 and 100 N m: T_lock = (300 - 100) / 2
    lock = spool.held_locking_torque_nm(400.0, 100.0)
    assert spool.wheel_torques_nm(400.0, lock) == (300.0, 100.0)
    assert spool.capacity_nm(400.0) == np.inf
    assert spool.largest_input_torque_nm(300.0, 120.0) == 420.0  # both tyres at their limit
    with pytest.raises(ValueError, match="constraint"):  # the wheels turn together: dw = 0
        spool.locking_torque_nm(400.0, 1.0)


def test_viscous_coupling_of_the_f1_car():
    f1 = Differential("viscous", viscous_nm_s_per_rad=10.47)
    # right wheel 10 rad/s faster: 10.47 x 10 = 104.7 N m to the slower left wheel
    lock = f1.locking_torque_nm(1000.0, 10.0)
    assert lock == pytest.approx(104.7, rel=1e-15)
    left, right = f1.wheel_torques_nm(1000.0, lock)
    assert (left, right) == pytest.approx((604.7, 395.3), rel=1e-15)
    assert f1.locking_torque_nm(1000.0, -10.0) == pytest.approx(-104.7, rel=1e-15)
    # the left wheel gets 104.7 more: the right one limits, 2 (r + L); overrun flips L
    assert f1.largest_input_torque_nm(900.0, 400.0, 10.0) == pytest.approx(2.0 * 504.7)
    assert f1.largest_input_torque_nm(900.0, 400.0, 10.0, coast=True) == pytest.approx(2.0 * 295.3)
    with pytest.raises(ValueError, match="speeds"):
        f1.held_locking_torque_nm(1000.0, 50.0)


def test_clutch_pack_holds_within_its_capacity_and_slips_beyond():
    torque = 300.0
    capacity = _pack_capacity(torque)  # 20 + 150 x 1.5 / 3.5 = 84.29 N m
    assert PACK.capacity_nm(torque) == pytest.approx(capacity, rel=1e-15)
    assert PACK.capacity_nm(0.0) == 20.0  # the preload alone
    # locked while |T_l - T_r| = 2 |demand| <= 2 C: the tyres' split
    for demand in (-capacity, -50.0, 0.0, 50.0, capacity):
        assert PACK.held_locking_torque_nm(torque, demand) == pytest.approx(demand, abs=1e-13)
    # beyond it slips: the wheel that asks for more (the slower) gets T / 2 + C
    for demand, sign in ((200.0, 1.0), (-200.0, -1.0)):
        lock = PACK.held_locking_torque_nm(torque, demand)
        assert lock == pytest.approx(sign * capacity, rel=1e-15)
    left, right = PACK.wheel_torques_nm(torque, PACK.held_locking_torque_nm(torque, 200.0))
    assert (left, right) == pytest.approx((150.0 + capacity, 150.0 - capacity), rel=1e-15)
    assert left - right == pytest.approx(2.0 * capacity, rel=1e-15)


def test_clutch_pack_speed_form_is_the_regularised_friction():
    torque, capacity = 300.0, _pack_capacity(300.0)
    zone = SLIP_ZONE_RAD_PER_S
    # slipping (|dw| beyond the zone): C towards the slower wheel
    assert PACK.locking_torque_nm(torque, 5.0) == pytest.approx(capacity, rel=1e-15)
    assert PACK.locking_torque_nm(torque, -5.0) == pytest.approx(-capacity, rel=1e-15)
    # within the zone the torque builds linearly: C dw / zone
    assert PACK.locking_torque_nm(torque, 0.25 * zone) == pytest.approx(0.25 * capacity)


def test_bias_ratio_without_preload():
    # the bias ratio's definition: slipping, T_slow / T_fast = B
    pack = Differential("limited_slip", drive_bias_ratio=2.5, coast_bias_ratio=2.5)
    slow, fast = pack.wheel_torques_nm(300.0, pack.locking_torque_nm(300.0, 5.0))
    assert slow / fast == pytest.approx(2.5, rel=1e-14)


def test_drive_and_coast_ramps():
    pack = Differential("limited_slip", preload_nm=20.0, drive_bias_ratio=2.5, coast_bias_ratio=1.5)
    assert pack.capacity_nm(300.0) == pytest.approx(_pack_capacity(300.0, 2.5), rel=1e-15)
    # overrun loads the coast ramp: 20 + 150 x 0.5 / 2.5 = 50 N m
    assert pack.capacity_nm(-300.0) == pytest.approx(50.0, rel=1e-15)
    # engine braking, right wheel faster: the slower left one brakes less, T / 2 + C
    left, right = pack.wheel_torques_nm(-300.0, pack.locking_torque_nm(-300.0, 5.0))
    assert (left, right) == pytest.approx((-100.0, -200.0), rel=1e-15)
    no_preload = Differential("limited_slip", drive_bias_ratio=2.5, coast_bias_ratio=1.5)
    slow, fast = no_preload.wheel_torques_nm(-300.0, no_preload.locking_torque_nm(-300.0, 5.0))
    assert fast / slow == pytest.approx(1.5, rel=1e-14)  # the coast ramp's bias ratio


def test_clutch_pack_traction_limit():
    # tyre limits 500 and 100 N m: slipping, the weaker wheel at its limit,
    # T / 2 - C(T) = 100 -> T = (B + 1)(100 + P) = 3.5 x 120 = 420 N m
    largest = PACK.largest_input_torque_nm(500.0, 100.0)
    assert largest == pytest.approx(420.0, rel=1e-15)
    assert 0.5 * largest - PACK.capacity_nm(largest) == pytest.approx(100.0, rel=1e-14)
    assert PACK.largest_input_torque_nm(100.0, 500.0) == largest  # mirrored
    # close limits: the pack holds the split, both tyres at their limit
    assert PACK.largest_input_torque_nm(150.0, 100.0) == 250.0
    coast = Differential("limited_slip", 20.0, 2.5, 1.5)
    assert coast.largest_input_torque_nm(500.0, 100.0, coast=True) == pytest.approx(300.0)


def test_smooth_forms_stay_within_their_width():
    width = 2.0
    demand = np.linspace(-300.0, 300.0, 601)
    exact = PACK.held_locking_torque_nm(300.0, demand)
    smooth = PACK.held_locking_torque_nm(300.0, demand, width_nm=width)
    assert np.max(np.abs(smooth - exact)) <= width  # capacity up by < w r / 2, clamp down by w / 2
    assert np.all(np.diff(smooth) > 0.0)  # no kink flat: the slope never vanishes
    torque = np.linspace(-300.0, 300.0, 601)
    assert np.all(PACK.capacity_nm(torque, width_nm=width) >= PACK.capacity_nm(torque))
    assert np.max(PACK.capacity_nm(torque, width_nm=width) - PACK.capacity_nm(torque)) <= width


def test_invalid_differentials_are_refused():
    with pytest.raises(InputError, match="unknown differential"):
        Differential("torsen")
    with pytest.raises(InputError, match="bias"):
        Differential("limited_slip", drive_bias_ratio=0.8)
    with pytest.raises(InputError, match=">= 0"):
        Differential("viscous", viscous_nm_s_per_rad=-1.0)


# -- one set of equations, three backends ----------------------------------------------------

KINDS = {
    "open": Differential("open"),
    "viscous": Differential("viscous", viscous_nm_s_per_rad=10.47),
    "limited_slip": Differential("limited_slip", 20.0, 2.5, 1.5),
}
TORQUES = np.linspace(-400.0, 400.0, 9)
SPEEDS = np.array([-3.0, -0.15, -0.02, 0.0, 0.05, 0.2, 4.0])
DEMANDS = np.array([-300.0, -60.0, 0.0, 30.0, 250.0])


def _laws(differential, ops, width):
    """Every law of ``differential`` as a function of (T_in, dw or demand, limit l, limit r)."""
    laws = {
        "capacity": lambda t, x, l, r: differential.capacity_nm(t, ops, width),
        "speed form": lambda t, x, l, r: differential.locking_torque_nm(t, x, ops, width_nm=width),
        "largest drive": lambda t, x, l, r: differential.largest_input_torque_nm(l, r, x, ops=ops),
        "largest coast": lambda t, x, l, r: differential.largest_input_torque_nm(
            l, r, x, coast=True, ops=ops
        ),
    }
    if differential.kind != "viscous":  # x read as the demand in units of 100 N m
        laws["held form"] = lambda t, x, l, r: differential.held_locking_torque_nm(
            t, 100.0 * x, ops, width
        )
    return laws


def _grid():
    points = itertools.product(TORQUES, np.concatenate([SPEEDS, DEMANDS / 100.0]), (80.0, 450.0))
    t, x, l = (np.array(v) for v in zip(*points, strict=True))
    return t, x, l, 520.0 - l


@pytest.mark.parametrize("width", [0.0, 2.0])
@pytest.mark.parametrize("kind", sorted(KINDS))
def test_floats_equal_arrays(kind, width):
    t, x, l, r = _grid()
    numeric = _laws(KINDS[kind], NUMPY, width)
    scalar = _laws(KINDS[kind], FLOAT, width)
    for name, law in numeric.items():
        on_floats = [scalar[name](*map(float, point)) for point in zip(t, x, l, r, strict=True)]
        np.testing.assert_array_equal(np.broadcast_to(law(t, x, l, r), t.shape), on_floats, name)


@pytest.mark.parametrize("width", [0.0, 2.0])
@pytest.mark.parametrize("kind", sorted(KINDS))
def test_casadi_equals_numpy(kind, width):
    ca = pytest.importorskip("casadi", reason="casadi is not installed (pip install '.[ocp]')")
    from fsae_mbs.tyre.casadi_pac2002 import CASADI

    symbols = [ca.SX.sym(name) for name in ("t", "x", "l", "r")]
    t, x, l, r = _grid()
    numeric = _laws(KINDS[kind], NUMPY, width)
    for name, law in _laws(KINDS[kind], CASADI, width).items():
        function = ca.Function("law", symbols, [law(*symbols)])
        symbolic = np.array(function(t, x, l, r)).ravel()
        expected = np.broadcast_to(numeric[name](t, x, l, r), t.shape)
        np.testing.assert_allclose(symbolic, expected, rtol=1e-12, atol=1e-12, err_msg=name)
