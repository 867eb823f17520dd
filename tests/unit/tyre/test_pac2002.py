"""PAC2002 model behaviour: physics checks, limits, pressure, units and bad input."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fsae_mbs.errors import InputError
from fsae_mbs.tyre import Pac2002Tyre, metrics

DEG = math.pi / 180.0


def test_symmetric_tyre_mirrors_in_slip_angle_and_inclination(fsae):
    """A SYMMETRIC file: Fy(-alpha, -gamma) = -Fy(alpha, gamma), likewise Mz and Mx."""
    alpha = np.radians(np.linspace(-12, 12, 25))
    a = fsae.evaluate(800.0, 0.05, alpha, 2 * DEG)
    b = fsae.evaluate(800.0, 0.05, -alpha, -2 * DEG)
    np.testing.assert_allclose(a.fy, -b.fy, atol=1e-9)
    np.testing.assert_allclose(a.mz, -b.mz, atol=1e-9)
    np.testing.assert_allclose(a.mx, -b.mx, atol=1e-9)
    np.testing.assert_allclose(a.fx, b.fx, atol=1e-9)


def test_no_load_no_force_and_no_tension(fsae):
    for fz in (0.0, -50.0):
        out = fsae.evaluate(fz, 0.1, 5 * DEG, 1 * DEG)
        assert out.fz == 0.0
        assert out.fx == out.fy == out.mz == out.mx == out.my == 0.0


def test_below_fzmin_forces_scale_linearly_with_load(fsae):
    """Below FZMIN the tyre keeps FZMIN's friction coefficient (documented choice)."""
    fzmin = fsae.coefficients["FZMIN"]
    at_min = fsae.evaluate(fzmin, 0.08, 4 * DEG)
    half = fsae.evaluate(0.5 * fzmin, 0.08, 4 * DEG)
    assert half.fy == pytest.approx(0.5 * at_min.fy, rel=1e-12)
    assert half.fx == pytest.approx(0.5 * at_min.fx, rel=1e-12)


def test_load_above_fzmax_is_saturated(fsae):
    fzmax = fsae.coefficients["FZMAX"]
    assert fsae.evaluate(2 * fzmax, 0.0, 6 * DEG).fy == fsae.evaluate(fzmax, 0.0, 6 * DEG).fy


def test_camber_is_not_clamped_to_the_file_range(fsae):
    """Unlike Chrono's +-3 deg limit: 8 deg is outside CAMMAX (6 deg) and still acts."""
    cammax = fsae.ranges["gamma"][1]
    beyond = cammax + 2 * DEG
    assert (
        fsae.evaluate(1000.0, 0.0, 5 * DEG, beyond).fy
        != fsae.evaluate(1000.0, 0.0, 5 * DEG, cammax).fy
    )


def test_slips_are_clamped_to_the_file_ranges(fsae):
    kmax = fsae.ranges["kappa"][1]
    assert fsae.evaluate(900.0, 3.0).fx == fsae.evaluate(900.0, kmax).fx
    amax = fsae.ranges["alpha"][1]
    assert fsae.evaluate(900.0, 0.0, 1.55).fy == fsae.evaluate(900.0, 0.0, amax).fy


def test_curvature_factor_is_clamped_to_one(fsae):
    """E <= 1 (Pacejka 4.E14): a file with Ex > 1 behaves exactly as Ex = 1."""
    too_curved = fsae.with_coefficients(PEX1=3.0, PEX2=0.0, PEX3=0.0, PEX4=0.0)
    at_limit = fsae.with_coefficients(PEX1=1.0, PEX2=0.0, PEX3=0.0, PEX4=0.0)
    kappa = np.linspace(-0.3, 0.3, 31)
    np.testing.assert_array_equal(
        too_curved.evaluate(1000.0, kappa).fx, at_limit.evaluate(1000.0, kappa).fx
    )
    unclamped_would_differ = fsae.with_coefficients(PEX1=0.99, PEX2=0.0, PEX3=0.0, PEX4=0.0)
    assert not np.allclose(
        unclamped_would_differ.evaluate(1000.0, kappa).fx,
        at_limit.evaluate(1000.0, kappa).fx,
        atol=1e-3,
    )


def test_rolling_backwards_is_the_tyre_turned_about_z(fsae):
    """Slips are defined with |vx| (kappa = -V_sx/|V_cx|, tan alpha = V_cy/|V_cx|): the
    forces oppose the slip velocities whichever way the wheel rolls, so a symmetric tyre
    gives the same Fx and Fy, and the trail, now ahead of the contact, flips Mz."""
    forward = fsae.evaluate(900.0, -0.05, 3 * DEG, 0.0, vx=10.0)
    backward = fsae.evaluate(900.0, -0.05, 3 * DEG, 0.0, vx=-10.0)
    assert forward.fx < 0.0 and forward.fy < 0.0  # V_sx > 0 and V_cy > 0: both pushed back
    assert backward.fx == pytest.approx(forward.fx)
    assert backward.fy == pytest.approx(forward.fy)
    assert backward.mz == pytest.approx(-forward.mz)
    assert forward.my < 0.0 < backward.my  # rolling resistance opposes the rotation
    scalar = fsae.forces_scalar(900.0, -0.05, 3 * DEG, 0.0, -10.0)
    np.testing.assert_allclose(
        scalar, [backward.fx, backward.fy, backward.mz, backward.mx, backward.my], rtol=1e-12
    )


def test_rolling_resistance_vanishes_at_standstill(fsae):
    assert fsae.evaluate(700.0, 0.0, 0.0, 0.0, vx=0.0).my == 0.0
    rolling = fsae.evaluate(700.0, 0.0, 0.0, 0.0, vx=10.0).my
    r0, qsy1 = fsae.unloaded_radius, fsae.rolling_resistance.coefficient
    assert rolling == pytest.approx(-qsy1 * r0 * 700.0)  # QSY2-4 are 0 in this file


def test_nan_inputs_raise(fsae):
    with pytest.raises(InputError, match="alpha is NaN"):
        fsae.evaluate(900.0, 0.0, np.array([0.0, np.nan]))
    with pytest.raises(InputError, match="fz is NaN"):
        fsae.forces_scalar(math.nan, 0.0, 0.0, 0.0, 10.0)


def test_road_friction_scales_peak_grip_and_leaves_the_tyre_unchanged(fsae):
    road = fsae.with_road_friction(0.75)
    for fz in (700.0, 1500.0):
        assert metrics.lateral_peak(road, fz).mu == pytest.approx(
            0.75 * metrics.lateral_peak(fsae, fz).mu, rel=1e-6
        )
        assert metrics.longitudinal_peak(road, fz).mu == pytest.approx(
            0.75 * metrics.longitudinal_peak(fsae, fz).mu, rel=1e-6
        )
    assert road.coefficients["LMUY"] == 0.75 * fsae.coefficients["LMUY"]
    assert fsae.coefficients["LMUY"] == 1.0
    assert road.evaluate(1000.0).kya == fsae.evaluate(1000.0).kya  # stiffness is not friction
    with pytest.raises(InputError):
        fsae.with_road_friction(0.0)


def test_pressure_none_means_inflpres(fsae):
    inflpres = fsae.inflation_pressure
    assert (
        fsae.evaluate(900.0, 0.0, 5 * DEG).fy
        == fsae.evaluate(900.0, 0.0, 5 * DEG, pressure=inflpres).fy
    )


def test_pressure_outside_the_range_is_rejected(fsae):
    low, high = fsae.ranges["pressure"]
    with pytest.raises(InputError, match="outside the file's range"):
        fsae.evaluate(900.0, pressure=high + 1.0)
    with pytest.raises(InputError):
        fsae.operating_point(low - 1.0)


def test_mf61_pressure_terms_act_with_the_right_signs(mf61):
    """MFeval's MF 6.1 FSAE file: PFZ1 0.8 (stiffer), QSY8 -0.4 (less rolling resistance),
    PCFX3/PCFY3 > 0 (stiffer carcass, shorter relaxation); PPX*/PPY* are 0 there."""
    low, high = 60e3, 110e3
    assert mf61.vertical_stiffness(high) > mf61.vertical_stiffness() > mf61.vertical_stiffness(low)
    soft, hard = (
        mf61.evaluate(1000.0, 0.0, 0.0, vx=15.0, pressure=low),
        mf61.evaluate(1000.0, 0.0, 0.0, vx=15.0, pressure=high),
    )
    assert abs(hard.my) < abs(soft.my)
    assert hard.sigma_kappa < soft.sigma_kappa and hard.sigma_alpha < soft.sigma_alpha
    assert hard.fy == soft.fy and hard.kya == soft.kya


def test_mf61_camber_stiffness_from_pky6(mf61):
    """MF 6.1: Kyg0 = Fz PKY6 (PKY7 = 0): a small inclination pushes ISO -y for PKY6 < 0."""
    fz, gamma = 1000.0, 0.5 * DEG
    fy = mf61.for_side("left").evaluate(fz, 0.0, 0.0, gamma).fy
    assert fy == pytest.approx(mf61.coefficients["PKY6"] * fz * math.sin(gamma), rel=0.02)


def test_fsae_pressure_raises_stiffness_and_lowers_grip(fsae):
    """70 -> 100 kPa lowers peak grip, raises cornering and vertical stiffness (tyre targets)."""
    assert (
        metrics.lateral_peak(fsae, 1000.0, pressure=100e3).mu
        < metrics.lateral_peak(fsae, 1000.0, pressure=70e3).mu
    )
    assert (
        metrics.longitudinal_peak(fsae, 1000.0, pressure=100e3).mu
        < metrics.longitudinal_peak(fsae, 1000.0, pressure=70e3).mu
    )
    assert metrics.cornering_stiffness(fsae, 1000.0, pressure=100e3) > metrics.cornering_stiffness(
        fsae, 1000.0, pressure=70e3
    )
    assert fsae.vertical_stiffness(100e3) > fsae.vertical_stiffness(70e3)
    assert fsae.loaded_radius(674.4, 100e3) > fsae.loaded_radius(674.4, 70e3)


def test_vertical_force_spring_damper_without_tension(fsae):
    cz, cd = fsae.vertical_stiffness(), fsae.coefficients["VERTICAL_DAMPING"]
    assert fsae.vertical_force(0.01, 0.0) == pytest.approx(cz * 0.01)
    assert fsae.vertical_force(0.01, 0.2) == pytest.approx(cz * 0.01 + cd * 0.2)
    assert fsae.vertical_force(0.001, -5.0) == 0.0  # fast rebound: no pull
    assert fsae.vertical_force(-0.002, 1.0) == 0.0  # off the road
    np.testing.assert_allclose(fsae.vertical_force(np.array([0.0, 0.005]), 0.0), [0.0, cz * 0.005])


def test_loaded_radius_inverts_the_vertical_spring(fsae):
    for fz in (200.0, 674.4, 1500.0):
        rho = fsae.unloaded_radius - fsae.loaded_radius(fz)
        assert fsae.vertical_force(rho) == pytest.approx(fz)


def test_effective_rolling_radius_between_loaded_and_free(fsae):
    loads = np.array([50.0, 300.0, 674.4, 1500.0, 3000.0])
    re = fsae.effective_rolling_radius(loads, vx=15.0)
    assert np.all(fsae.loaded_radius(loads) < re) and np.all(re < fsae.unloaded_radius)
    assert np.all(np.diff(re) < 0)
    assert fsae.effective_rolling_radius(0.0) == pytest.approx(fsae.unloaded_radius)


def test_missing_coefficient_names_it_and_the_file(tmp_path, fsae):
    text = fsae.source.read_text().replace("PDY1 ", "XDY1 ")
    path = tmp_path / "broken.tir"
    path.write_text(text)
    with pytest.raises(InputError, match="PDY1") as error:
        Pac2002Tyre.from_tir(path)
    assert error.value.file == path


def test_unknown_fittyp_names_the_line(tmp_path, fsae):
    lines = fsae.source.read_text().splitlines()
    number = next(i for i, line in enumerate(lines, 1) if line.startswith("FITTYP"))
    lines[number - 1] = "FITTYP = 7"
    path = tmp_path / "fittyp.tir"
    path.write_text("\n".join(lines))
    with pytest.raises(InputError, match="unknown FITTYP") as error:
        Pac2002Tyre.from_tir(path)
    assert error.value.key == f"line {number}"


def test_contradicting_camber_scaling_aliases_are_rejected(tmp_path, fsae):
    text = fsae.source.read_text().replace(
        "[SCALING_COEFFICIENTS]", "[SCALING_COEFFICIENTS]\nLKYC = 0.5"
    )
    path = tmp_path / "alias.tir"
    path.write_text(text)
    with pytest.raises(InputError, match="LKYC"):
        Pac2002Tyre.from_tir(path)


def test_mf61_alias_lkyc_reads_as_lgay(mf61):
    assert mf61.coefficients["LGAY"] == 1.0 and "LKYC" not in mf61.coefficients


_UNIT_SWAPS = {  # key: (factor, unit to write) for a mm / kN / deg / kPa copy of a file
    "UNLOADED_RADIUS": 1e3,
    "WIDTH": 1e3,
    "RIM_RADIUS": 1e3,
    "RIM_WIDTH": 1e3,
    "FNOMIN": 1e-3,
    "FZMIN": 1e-3,
    "FZMAX": 1e-3,
    "VERTICAL_STIFFNESS": 1e-6,
    "VERTICAL_DAMPING": 1e-6,
    "LONGVL": 1e3,
    "VXLOW": 1e3,
    "ALPMIN": 180 / math.pi,
    "ALPMAX": 180 / math.pi,
    "CAMMIN": 180 / math.pi,
    "CAMMAX": 180 / math.pi,
    "INFLPRES": 1e-3,
    "NOMPRES": 1e-3,
    "PRESMIN": 1e-3,
    "PRESMAX": 1e-3,
}


def test_units_block_is_converted_to_si(tmp_path, fsae):
    """The same tyre written in mm, kN, degrees and kPa gives the same forces."""
    out = []
    for line in fsae.source.read_text().splitlines():
        key = line.split("=")[0].strip()
        if key in _UNIT_SWAPS:
            value = float(line.split("=")[1].split("$")[0])
            line = f"{key} = {value * _UNIT_SWAPS[key]!r}"
        out.append(line)
    text = "\n".join(out)
    for old, new in (("'meter'", "'mm'"), ("'newton'", "'kN'"), ("'radians'", "'degrees'")):
        text = text.replace(old, new, 1)
    text = text.replace("[UNITS]", "[UNITS]\nPRESSURE = 'kPa'\nTIME = 'second'", 1)
    path = tmp_path / "mm_kn.tir"
    path.write_text(text)
    converted = Pac2002Tyre.from_tir(path)
    for key, value in fsae.coefficients.items():
        if key not in ("MASS", "IXX", "IYY"):  # inertias were not rewritten in kg mm^2
            assert converted.coefficients[key] == pytest.approx(value, rel=1e-12), key
    a = converted.evaluate(900.0, 0.05, 4 * DEG, 1 * DEG, 12.0, 80e3)
    b = fsae.evaluate(900.0, 0.05, 4 * DEG, 1 * DEG, 12.0, 80e3)
    assert a.fy == pytest.approx(b.fy, rel=1e-12) and a.mz == pytest.approx(b.mz, rel=1e-12)


def test_tyre_exposes_the_interface_other_modules_use(fsae):
    out = fsae.evaluate(fz=900.0, kappa=0.02, alpha=0.03, gamma=0.01, vx=15.0, pressure=None)
    for name in ("fx", "fy", "mz", "mx", "my", "kxk", "kya", "sigma_kappa", "sigma_alpha", "trail"):
        assert math.isfinite(getattr(out, name))
    assert fsae.unloaded_radius > 0 and fsae.nominal_load == 1000.0
    assert fsae.source.name == "fsae_r25b_18x6-10.tir"
    assert all(key == key.upper() for key in fsae.coefficients)
    assert fsae.transient  # USE_MODE 14: relaxation on
    assert fsae.rolling_resistance.coefficient == pytest.approx(0.015)


def test_file_without_fittyp_reads_as_mf52(tmp_path, mf52_path):
    """Many PAC2002 files carry no FITTYP: read as MF 5.2, same forces."""
    text = "\n".join(l for l in mf52_path.read_text().splitlines() if not l.startswith("FITTYP"))
    path = tmp_path / "no_fittyp.tir"
    path.write_text(text)
    tyre = Pac2002Tyre.from_tir(path)
    assert tyre.fittyp == 6
    reference = Pac2002Tyre.from_tir(mf52_path)
    assert tyre.evaluate(9000.0, 0.05, 0.05).fy == reference.evaluate(9000.0, 0.05, 0.05).fy


def test_other_property_file_formats_are_rejected(tmp_path, fsae):
    text = fsae.source.read_text().replace("'PAC2002'", "'FIALA'")
    path = tmp_path / "fiala.tir"
    path.write_text(text)
    with pytest.raises(InputError, match="FIALA") as error:
        Pac2002Tyre.from_tir(path)
    assert error.value.key.startswith("line ")


def test_pressure_broadcasts_with_the_other_inputs(fsae):
    pressures = np.array([60e3, 70e3, 100e3])
    out = fsae.evaluate(900.0, 0.02, 4 * DEG, 0.0, 12.0, pressures)
    for i, p in enumerate(pressures):
        assert out.fy[i] == fsae.evaluate(900.0, 0.02, 4 * DEG, 0.0, 12.0, p).fy
    with pytest.raises(InputError, match="outside"):
        fsae.evaluate(900.0, pressure=np.array([70e3, 200e3]))
