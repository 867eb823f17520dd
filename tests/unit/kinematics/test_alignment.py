"""Static alignment: camber by upper-ball-joint shims, toe by tie-rod length.

Requirement: the set-up's static camber and toe hold at design position to
0.01 deg; chassis points stay where the table puts them; the spin axis points to +y.
"""

from __future__ import annotations

import numpy as np
import pytest

from fsae_mbs.kinematics import CornerKinematics, camber_and_toe, design_geometry
from fsae_mbs.kinematics.geometry import UPRIGHT_POINTS

CHASSIS_POINTS = ("lca_front", "lca_rear", "uca_front", "uca_rear", "tierod_inner",
                  "BC_axis", "BC_center", "damper_inboard", "arb_bend", "arb_center",
                  "prod_inboard", "damper_outboard", "ride_height")  # fmt: skip


def _with_alignment(vehicle, axle, camber_deg, toe_deg, lever_m=0.05):
    setup = vehicle.setup.with_values(
        {
            f"{axle}.static_camber_deg": camber_deg,
            f"{axle}.static_toe_deg": toe_deg,
            f"{axle}.arb_rocker_lever_m": lever_m,
        }
    )
    return vehicle.with_setup(setup)


@pytest.mark.parametrize("axle", ["front", "rear"])
@pytest.mark.parametrize("side", ["left", "right"])
@pytest.mark.parametrize(("camber_deg", "toe_deg"), [(-3.0, 0.5), (-1.2, -0.3), (1.0, 0.0)])
def test_setup_camber_and_toe_hold_at_design(reference_vehicle, axle, side, camber_deg, toe_deg):
    vehicle = _with_alignment(reference_vehicle, axle, camber_deg, toe_deg)
    design = CornerKinematics(vehicle, axle, side).solve(0.0)
    assert abs(float(design["camber_deg"]) - camber_deg) < 0.01
    assert abs(float(design["toe_deg"]) - toe_deg) < 0.01
    geometry = design_geometry(vehicle, axle, side)
    camber, toe = np.degrees(camber_and_toe(geometry.spin_axis, geometry.side_sign))
    assert abs(camber - camber_deg) < 1e-6 and abs(toe - toe_deg) < 1e-6


def test_negative_camber_needs_an_outboard_shim_and_toe_in_a_shorter_front_tie_rod(
    reference_vehicle,
):
    """Front tie rods sit ahead of the wheel centre (front table: tierod_outer x 689.3 <
    wheel_center x 772.5 in the Adams frame), so pulling them in (shorter) toes in."""
    vehicle = _with_alignment(reference_vehicle, "front", -2.0, 0.3)
    for side in ("left", "right"):
        geometry = design_geometry(vehicle, "front", side)
        assert geometry.camber_shim_m > 0.0
        assert geometry.tierod_length_change_m < 0.0
        # Small-angle check: shim ~ camber x ball-joint spacing (about 150 mm).
        spacing = np.linalg.norm(geometry.points["uca_outer"] - geometry.points["lca_outer"])
        assert geometry.camber_shim_m == pytest.approx(np.radians(2.0) * spacing, rel=0.15)


def test_chassis_points_unchanged_and_upright_points_moved(reference_vehicle):
    vehicle = _with_alignment(reference_vehicle, "rear", -2.0, 0.2)
    geometry = design_geometry(vehicle, "rear", "left")
    table = reference_vehicle.rear.points("left")
    for name in CHASSIS_POINTS:
        assert np.array_equal(geometry.points[name], table[name]), name
    for name in ("lca_outer", "uca_outer", "tierod_outer", "prod_outboard"):
        assert np.linalg.norm(geometry.points[name] - table[name]) > 1e-4, name
    # The wheel centre stays at the design height (the loaded radius, docs/fsae_reference.md).
    assert geometry.points["wheel_center"][2] == pytest.approx(0.23245, abs=1e-12)
    assert set(table) <= set(geometry.points)


def test_spin_axis_points_left_on_both_sides(reference_vehicle):
    vehicle = _with_alignment(reference_vehicle, "front", -2.5, 0.4)
    for side in ("left", "right"):
        axis = design_geometry(vehicle, "front", side).spin_axis
        assert axis[1] > 0.99 and abs(np.linalg.norm(axis) - 1.0) < 1e-12


def test_link_lengths_reported(reference_vehicle):
    geometry = design_geometry(reference_vehicle, "front", "left")
    assert set(geometry.link_lengths) == {
        "lca_front", "lca_rear", "uca_front", "uca_rear", "tierod", "pushrod", "droplink",
    }  # fmt: skip
    p = reference_vehicle.front.points("left")
    # front hardpoint table: lca_front (641.5, 245, 151) -> lca_outer (763.5, 529, 161) mm.
    assert geometry.link_lengths["lca_front"] == pytest.approx(
        np.sqrt(122.0**2 + 284.0**2 + 10.0**2) * 1e-3, rel=1e-12
    )
    assert geometry.link_lengths["pushrod"] == pytest.approx(
        np.linalg.norm(p["prod_outboard"] - p["prod_inboard"]), rel=1e-12
    )


def test_arb_lever_length_is_the_rocker_height_and_the_pickup_stays(reference_vehicle):
    """The source model: the anti-roll rocker height h is the length of the bar's lever arm; the
    droplink pick-up on the rocker stays at its tabulated point."""
    table = reference_vehicle.front.points("right")
    axis_point = table["arb_bend"]
    direction = table["arb_center"] - axis_point
    direction = direction / np.linalg.norm(direction)

    def radius(point):
        r = point - axis_point
        return np.linalg.norm(r - (r @ direction) * direction)

    for lever in (0.03, 0.05, 0.08):
        vehicle = _with_alignment(reference_vehicle, "front", 0.0, 0.0, lever)
        points = design_geometry(vehicle, "front", "right").points
        assert radius(points["arb_lever_end"]) == pytest.approx(lever, rel=1e-12)
        np.testing.assert_array_equal(points["arb_droplink"], table["arb_droplink"])


def test_upright_points_after_alignment_are_a_rigid_motion(reference_vehicle):
    vehicle = _with_alignment(reference_vehicle, "front", -3.0, 0.5)
    aligned = design_geometry(vehicle, "front", "left").points
    table = reference_vehicle.front.points("left")
    names = [n for n in UPRIGHT_POINTS if n != "uca_outer"]  # the shim moves uca_outer
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            assert np.linalg.norm(aligned[a] - aligned[b]) == pytest.approx(
                np.linalg.norm(table[a] - table[b]), abs=1e-12
            )


def test_unknown_axle_or_side_is_an_input_error(reference_vehicle):
    from fsae_mbs.errors import InputError

    with pytest.raises(InputError, match="axle"):
        design_geometry(reference_vehicle, "middle", "left")
    with pytest.raises(InputError, match="side"):
        design_geometry(reference_vehicle, "front", "centre")
