"""Loading the reference car, and refusing bad vehicle files with a message that names
the file, the key and the problem."""

from __future__ import annotations

import re

import numpy as np
import pytest
from support import REFERENCE_CAR

from fsae_mbs import InputError, load_setup, load_vehicle
from fsae_mbs.units import G


def test_fsae_reference_mass_and_geometry(reference_vehicle):
    v = reference_vehicle
    # docs/fsae_reference.md: 275 kg, wheelbase 1550 mm, tracks 1150 / 1100 mm, CoM 50/50.
    assert v.mass.total_mass_kg == 275.0
    assert v.wheelbase_m == pytest.approx(1.550, abs=1e-9)
    assert v.front.track_m == pytest.approx(1.150, abs=1e-9)
    assert v.rear.track_m == pytest.approx(1.100, abs=1e-9)
    loads = v.static_axle_loads_n(G)
    assert loads["front"] == pytest.approx(loads["rear"], rel=1e-9)
    # Adams frame (x rearward, y right) -> ISO 8855 (x forward, y left): x and y negated.
    np.testing.assert_allclose(v.mass.centre_of_mass_m, [-1.5475, 0.0, 0.2499646], atol=1e-12)
    right = v.front.points("right")["wheel_center"]
    np.testing.assert_allclose(right, [-0.7725, -0.575, 0.23245], atol=1e-12)
    np.testing.assert_allclose(v.front.points("left")["wheel_center"], right * [1, -1, 1])


def test_inertia_is_taken_about_the_centre_of_mass(reference_vehicle):
    # Removing the parallel-axis terms from the source's origin tensor gives about
    # Ixx 40.0, Iyy 185.0, Izz 195.0 kg m^2 about the centre of mass, products near zero.
    inertia = reference_vehicle.mass.inertia_kg_m2
    np.testing.assert_allclose(np.diag(inertia), [40.0, 185.0, 195.0], atol=0.01)
    assert np.max(np.abs(inertia - np.diag(np.diag(inertia)))) < 0.01


#: The source's tensor about the origin of the Adams frame (docs/fsae_reference.md), kg mm^2.
SOURCE_ORIGIN_INERTIA = (
    "[5.7183132261e7, 8.607411095e8, 8.5355796004e8, 7.56e-10, 0.0, 1.0636880734e8]"
)


def test_a_heavier_car_keeps_its_inertia_about_the_centre_of_mass(car_copy, reference_vehicle):
    """Guards against a mass change moving the inertia: with the tensor stored about the
    origin, 275 -> 290 kg gave Izz 195.0 -> 159.1, Iyy 185.0 -> 148.1 kg m^2 about the
    centre of mass; the reference car now stores it about the centre of mass."""
    _edit(car_copy / "vehicle.toml", "total_mass_kg = 275.0", "total_mass_kg = 290.0")
    heavier = load_vehicle(car_copy)
    assert heavier.mass.total_mass_kg == 290.0
    np.testing.assert_array_equal(heavier.mass.inertia_kg_m2, reference_vehicle.mass.inertia_kg_m2)


def test_an_origin_inertia_still_loads_and_warns_what_a_mass_change_does(
    car_copy, reference_vehicle
):
    """Guards the reading of ``inertia_reference = "origin"`` files (the source's form):
    the same car as the centre-of-mass numbers, and a warning that the mass
    and centre of mass then set the inertia, with the numbers to paste instead."""
    toml = car_copy / "vehicle.toml"
    _edit(toml, 'inertia_reference = "centre_of_mass"', 'inertia_reference = "origin"')
    text = toml.read_text()
    listed = re.search(r"^inertia_kg_mm2 = (\[[^]]*\])$", text, re.MULTILINE).group(1)
    _edit(toml, f"inertia_kg_mm2 = {listed}", f"inertia_kg_mm2 = {SOURCE_ORIGIN_INERTIA}")
    with pytest.warns(UserWarning, match="changing either changes") as caught:
        origin = load_vehicle(car_copy)
    assert "vehicle.toml" in str(caught[0].message)
    assert 'inertia_reference = "centre_of_mass"' in str(caught[0].message)
    # vehicle.toml's tensor is this conversion, to the last bit (every result unchanged)
    np.testing.assert_array_equal(origin.mass.inertia_kg_m2, reference_vehicle.mass.inertia_kg_m2)


def test_sprung_and_unsprung_parts_add_up(reference_vehicle):
    v = reference_vehicle
    mass, centre, inertia = v.sprung_mass_properties()
    m_u = v.mass.unsprung_mass_per_corner_kg
    wheels = [
        v.axle(a).hardpoints["wheel_center"].at(s)
        for a, s in (("front", "left"), ("front", "right"), ("rear", "left"), ("rear", "right"))
    ]
    assert mass + 4 * m_u == pytest.approx(v.mass.total_mass_kg)
    total_moment = mass * centre + m_u * np.sum(wheels, axis=0)
    np.testing.assert_allclose(total_moment / v.mass.total_mass_kg, v.mass.centre_of_mass_m)
    assert np.all(np.linalg.eigvalsh(inertia) > 0)


def test_baseline_setup_in_si(reference_vehicle):
    s = reference_vehicle.setup
    # docs/fsae_reference.md baseline: 70 kPa, 350 lb/in = 61294.4 N/m, lever 0.050 m, balance 62 %.
    assert s.front.tyre_pressure_pa == 70_000.0
    assert s.rear.spring_rate_n_per_m == pytest.approx(350 * 175.126835, rel=1e-6)
    assert s.front.arb_rocker_lever_m == 0.050
    assert s.brake_balance_front == 0.62
    assert str(s.front.damper_clicks) == "C13 R13"


def test_every_shipped_vehicle_and_setup_loads():
    folders = [p.parent for p in (REFERENCE_CAR.parent).glob("*/vehicle.toml")]
    assert folders, "no vehicle folders shipped"
    for folder in folders:
        for setup_file in sorted((folder / "setups").glob("*.toml")):
            vehicle = load_vehicle(folder, setup=setup_file)
            assert vehicle.setup == load_setup(setup_file)


def _edit(path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, f"test set-up: {old!r} not in {path.name}"
    path.write_text(text.replace(old, new, 1))


@pytest.mark.parametrize(
    ("file", "old", "new", "key", "problem"),
    [
        ("vehicle.toml", "total_mass_kg = 275.0\n", "", "mass.total_mass_kg", "missing key"),
        (
            "vehicle.toml",
            "total_mass_kg = 275.0",
            "total_mass_lb = 606.0",
            "mass.total_mass_lb",
            "unknown key",
        ),
        (
            "vehicle.toml",
            "bump_stop_rate_n_per_m = 300000.0",
            "bump_stop_rate_n_per_m = -1.0",
            "front.bump_stop_rate_n_per_m",
            "must not be negative",
        ),
        (
            "vehicle.toml",
            "primary_ratio = 1.60",
            'primary_ratio = "1.6"',
            "powertrain.primary_ratio",
            "is not a number",
        ),
        (
            "front_suspension.csv",
            "uca_outer,left/right,778.5,513,310\n",
            "",
            None,
            "missing hardpoint(s): uca_outer",
        ),
        (
            "rear_suspension.csv",
            "lca_outer,left/right,2313.5,504,155",
            "lca_outer,left/right,2313.5,five,155",
            "row",
            "'five' is not a number",
        ),
        ("engine_torque.csv", "7500,42.1", "7500,nan", "row", "not a finite number"),
        (
            "vehicle.toml",
            "torsional_stiffness_nm_per_rad = 800.0",
            "torsional_stiffness_nm_per_rad = 0.0",
            "steering.torsional_stiffness_nm_per_rad",
            "must be positive",
        ),
    ],
)
def test_bad_vehicle_file_names_file_key_and_problem(car_copy, file, old, new, key, problem):
    _edit(car_copy / file, old, new)
    with pytest.raises(InputError) as caught:
        load_vehicle(car_copy)
    message = str(caught.value)
    assert file in message
    assert problem in message
    if key is not None:
        assert key in message


def test_a_misspelled_hardpoint_row_is_named_with_the_nearest_known_name(car_copy):
    """Guards against a misspelled row being ignored: ``uca_outter`` was dropped and then
    reported as 'missing hardpoint(s): uca_outer'; now the row itself is refused."""
    _edit(car_copy / "front_suspension.csv", "uca_outer,left/right", "uca_outter,left/right")
    with pytest.raises(InputError) as caught:
        load_vehicle(car_copy)
    message = str(caught.value)
    assert "front_suspension.csv" in message
    assert "row 9 (uca_outter)" in message  # the ninth line of the file
    assert "unknown hardpoint 'uca_outter': did you mean 'uca_outer'?" in message


@pytest.mark.parametrize(
    ("old", "new", "key", "problem"),
    [
        # The right-side table of an adams frame has y > 0: -539 is the left point.
        (
            "lca_outer,left/right,763.5,529,161",
            "lca_outer,left/right,763.5,-539,161",
            "row 6 (lca_outer), y_mm",
            "y_mm = -539 is not on the right side",
        ),
        (
            "arb_bend,single,763.5,0,580",
            "arb_bend,single,763.5,12,580",
            "row 19 (arb_bend), y_mm",
            "y_mm = 12 is off the centre plane",
        ),
    ],
)
def test_a_hardpoint_on_the_wrong_side_is_refused_at_load(car_copy, old, new, key, problem):
    """Guards against a point on the wrong side being accepted: lca_outer at y = -539 in
    the right-side table loaded (acceleration 5.861 s instead of 5.310 s) and showed only
    as a tie-rod length error of the kinematics."""
    _edit(car_copy / "front_suspension.csv", old, new)
    with pytest.raises(InputError) as caught:
        load_vehicle(car_copy)
    message = str(caught.value)
    assert "front_suspension.csv" in message and key in message and problem in message


def test_every_hardpoint_the_model_reads_is_required_at_load(car_copy):
    """Guards against a hardpoint the model builder reads (``ride_height``: the ride-height
    channels and the static solver) being missing only when the model is built."""
    _edit(car_copy / "rear_suspension.csv", "ride_height,left/right,2392.5,260.01,131\n", "")
    with pytest.raises(InputError) as caught:
        load_vehicle(car_copy)
    message = str(caught.value)
    assert "rear_suspension.csv" in message
    assert "'ride_height': missing hardpoint(s): ride_height" in message


def test_steering_stiffness_is_read_and_its_absence_is_a_rigid_steering(car_copy):
    # vehicle.toml [steering]: ASSUMED 800 N m/rad at the steering wheel
    steering = load_vehicle(car_copy).steering
    assert steering.torsional_stiffness_nm_per_rad == 800.0 and not steering.rigid
    _edit(car_copy / "vehicle.toml", "torsional_stiffness_nm_per_rad = 800.0\n", "")
    steering = load_vehicle(car_copy).steering
    assert steering.torsional_stiffness_nm_per_rad is None and steering.rigid


def test_missing_tyre_file_is_named(car_copy):
    (car_copy / "vehicle.toml").write_text(
        (car_copy / "vehicle.toml").read_text().replace("fsae_r25b_18x6-10.tir", "missing.tir")
    )
    with pytest.raises(InputError, match=re.escape("tyre.file")):
        load_vehicle(car_copy)


def test_iso_frame_tables_load_to_the_same_car(car_copy):
    # The same car written in the ISO frame (x forward, y left: x and y negated, and the
    # right side of each pair at y < 0); the centre of mass and the inertia tensor follow
    # the frame the [hardpoints] table declares.
    for table in ("front_suspension.csv", "rear_suspension.csv"):
        path = car_copy / table
        lines = []
        for line in path.read_text().splitlines():
            fields = line.split(",")
            if line.startswith("#") or fields[0] == "name":
                lines.append(line)
                continue
            x, y, z = (float(value) for value in fields[2:5])
            lines.append(",".join([*fields[:2], repr(-x), repr(-y), repr(z)]))
        path.write_text("\n".join(lines) + "\n")
    _edit(car_copy / "vehicle.toml", 'frame = "adams"', 'frame = "iso"')
    _edit(car_copy / "vehicle.toml", "[1547.5, 0.0, 249.9646]", "[-1547.5, -0.0, 249.9646]")
    _edit(
        car_copy / "vehicle.toml", "0.0,\n    -6752.747500001988,", "-0.0,\n    6752.747500001988,"
    )
    iso, adams = load_vehicle(car_copy), load_vehicle(REFERENCE_CAR)
    np.testing.assert_allclose(iso.mass.centre_of_mass_m, adams.mass.centre_of_mass_m)
    np.testing.assert_allclose(iso.mass.inertia_kg_m2, adams.mass.inertia_kg_m2, atol=1e-9)
    for axle in ("front", "rear"):
        for side in ("left", "right"):
            got, want = iso.axle(axle).points(side), adams.axle(axle).points(side)
            for name in want:
                np.testing.assert_allclose(got[name], want[name], atol=1e-12, err_msg=name)
