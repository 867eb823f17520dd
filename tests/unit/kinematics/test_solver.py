"""Corner solver: link lengths held, rigid upright, convergence, errors that name the link.

Physics: every link of the mechanism is rigid (docs/procedures.md: inextensible links
with spherical ends), so all its lengths and the upright's shape must hold over every
sweep; a mechanism that cannot reach must say which link, never return NaN.
"""

from __future__ import annotations

import dataclasses
import re
from types import MappingProxyType

import numpy as np
import pytest

from fsae_mbs.errors import AssemblyError, InputError
from fsae_mbs.kinematics import CornerKinematics, sweep_roll
from fsae_mbs.kinematics.geometry import UPRIGHT_POINTS
from fsae_mbs.vehicle import Hardpoint

LINK_ENDS = {
    "lca_front": ("lca_outer", "lca_front"),
    "lca_rear": ("lca_outer", "lca_rear"),
    "uca_front": ("uca_outer", "uca_front"),
    "uca_rear": ("uca_outer", "uca_rear"),
    "tierod": ("tierod_outer", "tierod_inner"),
    "pushrod": ("prod_outboard", "prod_inboard"),
    "droplink": ("arb_droplink", "arb_lever_end"),
}
CORNERS = [(axle, side) for axle in ("front", "rear") for side in ("left", "right")]


def _point(result: dict, corner: CornerKinematics, name: str) -> np.ndarray:
    """A point of the result (moving) or of the design geometry (fixed to the chassis)."""
    key = f"{name}_m"
    if key in result:
        return result[key]
    return np.broadcast_to(corner.geometry.points[name], result["wheel_center_m"].shape)


def _assert_links_held(result: dict, corner: CornerKinematics, rack_m=0.0) -> None:
    for link, (outer, inner) in LINK_ENDS.items():
        inner_point = _point(result, corner, inner).copy()
        if link == "tierod":
            inner_point[..., 1] += rack_m
        length = np.linalg.norm(_point(result, corner, outer) - inner_point, axis=-1)
        error = np.max(np.abs(length - corner.geometry.link_lengths[link]))
        assert error < 1e-9, f"{link} length changed by {error:.2e} m"


def _assert_upright_rigid(result: dict, corner: CornerKinematics) -> None:
    design = corner.geometry.points
    names = UPRIGHT_POINTS
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            d0 = np.linalg.norm(design[a] - design[b])
            d = np.linalg.norm(result[f"{a}_m"] - result[f"{b}_m"], axis=-1)
            assert np.max(np.abs(d - d0)) < 1e-9, f"upright distance {a}-{b} changed"
    assert np.max(np.abs(np.linalg.norm(result["spin_axis"], axis=-1) - 1.0)) < 1e-12


@pytest.mark.parametrize(("axle", "side"), CORNERS)
def test_link_lengths_held_in_bump(reference_vehicle, axle, side):
    corner = CornerKinematics(reference_vehicle, axle, side)
    result = corner.sweep_bump(np.linspace(-0.045, 0.045, 91))
    _assert_links_held(result, corner)
    _assert_upright_rigid(result, corner)
    assert np.allclose(result["travel_mm"], np.linspace(-45.0, 45.0, 91), atol=1e-9)


@pytest.mark.parametrize("side", ["left", "right"])
def test_link_lengths_held_in_steer_and_combined(reference_vehicle, side):
    corner = CornerKinematics(reference_vehicle, "front", side)
    rack = np.linspace(-0.025, 0.025, 11)[:, None]
    travel = np.linspace(-0.03, 0.03, 7)[None, :]
    result = corner.solve(travel, rack)
    assert result["camber_deg"].shape == (11, 7)
    _assert_links_held(result, corner, rack_m=np.broadcast_to(rack, (11, 7)))
    _assert_upright_rigid(result, corner)
    for key, value in result.items():
        assert np.all(np.isfinite(value)), key


@pytest.mark.parametrize("axle", ["front", "rear"])
def test_link_lengths_held_in_roll(reference_vehicle, axle):
    roll = sweep_roll(reference_vehicle, axle, np.radians(np.linspace(-3.0, 3.0, 31)))
    for side in ("left", "right"):
        corner = CornerKinematics(reference_vehicle, axle, side)
        _assert_links_held(roll[side], corner)
        _assert_upright_rigid(roll[side], corner)


def test_wheels_stand_on_the_road_in_roll(reference_vehicle):
    """Contact patches on the rolled road plane (through y = z = 0 of the chassis)."""
    angles = np.radians(np.linspace(-3.0, 3.0, 13))
    roll = sweep_roll(reference_vehicle, "front", angles)
    normal = np.stack([np.zeros_like(angles), np.sin(angles), np.cos(angles)], axis=1)
    for side in ("left", "right"):
        height = np.einsum("ni,ni->n", roll[side]["contact_patch_m"], normal)
        assert np.max(np.abs(height)) < 1e-9


def test_wheel_on_ground_design_is_design(reference_vehicle):
    corner = CornerKinematics(reference_vehicle, "rear", "left")
    at_zero = corner.solve_on_ground(0.0)
    assert abs(float(at_zero["travel_mm"])) < 1e-9


def _with_front_points(vehicle, **moved_mm):
    """The vehicle with right-side front hardpoints replaced (ISO frame, mm)."""
    points = dict(vehicle.front.hardpoints)
    for name, xyz in moved_mm.items():
        points[name] = Hardpoint(np.array(xyz, dtype=float) * 1e-3, paired=True)
    front = dataclasses.replace(vehicle.front, hardpoints=MappingProxyType(points))
    return dataclasses.replace(vehicle, front=front)


def test_pushrod_that_cannot_reach_names_the_push_rod(reference_vehicle):
    """A rocker arm of 10 mm cannot absorb the push rod's ~36 mm change over 40 mm bump."""
    right = reference_vehicle.front.points("right")
    axis_point = right["BC_axis"] * 1e3
    direction = right["BC_center"] - right["BC_axis"]
    direction /= np.linalg.norm(direction)
    arm = right["prod_inboard"] * 1e3 - axis_point
    arm -= (arm @ direction) * direction
    short = right["BC_center"] * 1e3 + 10.0 * arm / np.linalg.norm(arm)
    vehicle = _with_front_points(reference_vehicle, prod_inboard=short)
    corner = CornerKinematics(vehicle, "front", "right")
    corner.sweep_bump(np.array([-0.002, 0.0, 0.002]))  # it does assemble near design
    with pytest.raises(AssemblyError, match="push rod") as caught:
        corner.sweep_bump(np.linspace(0.0, 0.04, 9))
    assert "set by the hardpoints prod_inboard and prod_outboard" in str(caught.value)


def test_travel_beyond_reach_names_a_link_and_never_returns_nan(reference_vehicle):
    corner = CornerKinematics(reference_vehicle, "front", "left")
    with pytest.raises(
        AssemblyError, match=r"cannot assemble at wheel travel 500\.0 mm.*\((lca|uca|tierod)"
    ):
        corner.sweep_bump(np.array([0.0, 0.01, 0.5]))


def test_a_link_that_cannot_close_names_the_points_that_set_its_length(reference_vehicle):
    """Guards the assembly message: it named the link that misses its length but not the
    hardpoints to check; now it names the two points and the length they set."""
    corner = CornerKinematics(reference_vehicle, "front", "left")
    with pytest.raises(AssemblyError) as caught:
        corner.sweep_bump(np.array([0.0, 0.5]))
    message = str(caught.value)
    link = re.search(r"\((lca_front|lca_rear|uca_front|uca_rear|tierod)\) cannot close", message)
    assert link, message
    outer, inner = LINK_ENDS[link.group(1)]
    length_mm = corner.geometry.link_lengths[link.group(1)] * 1e3
    assert (
        f"its length, {length_mm:.2f} mm, is set by the hardpoints {inner} and {outer}" in message
    )


def test_non_finite_travel_is_an_input_error(reference_vehicle):
    corner = CornerKinematics(reference_vehicle, "front", "left")
    with pytest.raises(InputError, match="finite"):
        corner.sweep_bump(np.array([0.0, np.nan]))


def test_rack_on_the_rear_is_refused(reference_vehicle):
    corner = CornerKinematics(reference_vehicle, "rear", "left")
    with pytest.raises(InputError, match="not steered"):
        corner.sweep_steer(np.array([0.01]))


def test_large_sweep_converges_by_continuation(reference_vehicle):
    """+-70 mm of travel (beyond the first-order predictor's reach) still solves exactly."""
    corner = CornerKinematics(reference_vehicle, "rear", "right")
    result = corner.sweep_bump(np.linspace(-0.07, 0.07, 15))
    _assert_links_held(result, corner)


def test_link_lengths_held_in_roll_with_steer(reference_vehicle):
    roll = np.radians(np.linspace(-3.0, 3.0, 7))[:, None]
    rack = np.linspace(-0.02, 0.02, 5)[None, :]
    result = sweep_roll(reference_vehicle, "front", roll, rack_m=rack)
    assert result["roll_centre_height_mm"].shape == (7, 5)
    for side in ("left", "right"):
        corner = CornerKinematics(reference_vehicle, "front", side)
        _assert_links_held(result[side], corner, rack_m=np.broadcast_to(rack, (7, 5)))
