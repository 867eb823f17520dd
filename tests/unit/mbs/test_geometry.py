"""Model bodies: the mass split adds up to the car; geometry checks; joint frames."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from fsae_mbs.errors import AssemblyError
from fsae_mbs.mbs import geometry
from fsae_mbs.vehicle import CORNERS, Hardpoint


def test_bodies_add_up_to_vehicle_mass_properties(reference_vehicle):
    """Chassis + rockers + rack + uprights + wheel spin = the listed car (origin tensor
    converted by the loader to the centre of mass)."""
    corners = geometry.corners(reference_vehicle)
    masses = geometry.model_masses(reference_vehicle, corners)
    total = masses.total()
    mass = reference_vehicle.mass
    assert total.mass_kg == pytest.approx(mass.total_mass_kg, rel=1e-12)
    np.testing.assert_allclose(total.centre_m, mass.centre_of_mass_m, atol=1e-12)
    np.testing.assert_allclose(total.inertia_kg_m2, mass.inertia_kg_m2, atol=1e-9)
    # docs/fsae_reference.md: about 40 / 185 / 195 kg m^2 about the centre of mass for the whole car
    assert np.diag(total.inertia_kg_m2) == pytest.approx([40.0, 185.0, 195.0], rel=0.01)
    # the chassis is the sprung mass less the rockers and the steering rack
    sprung_mass, _, _ = reference_vehicle.sprung_mass_properties()
    others = 4 * geometry.ROCKER_MASS_KG + geometry.RACK_MASS_KG
    assert masses.chassis.mass_kg == pytest.approx(sprung_mass - others)
    # the rack sits midway between the front inner tie-rod points
    inner = [c.points["tierod_inner"] for c in corners if c.steered]
    np.testing.assert_allclose(masses.rack.centre_m, 0.5 * (inner[0] + inner[1]), atol=1e-12)


def test_corners_in_order_with_unit_axes(reference_vehicle):
    corners = geometry.corners(reference_vehicle)
    assert [(c.axle, c.side) for c in corners] == list(CORNERS)
    for c in corners:
        assert np.linalg.norm(c.spin_axis) == pytest.approx(1.0)
        assert c.spin_axis[1] > 0.99  # points +y on both sides at zero camber/toe
        assert np.linalg.norm(c.rocker_axis) == pytest.approx(1.0)
        assert set(c.links) == {"lca_front", "lca_rear", "uca_front", "uca_rear", "tierod"}
        assert c.steered == (c.axle == "front")


def test_coincident_hardpoints_cannot_assemble(reference_vehicle):
    front = reference_vehicle.front
    points = dict(front.hardpoints)
    points["BC_center"] = Hardpoint(points["BC_axis"].position, True)
    broken = dataclasses.replace(
        reference_vehicle, front=dataclasses.replace(front, hardpoints=points)
    )
    with pytest.raises(AssemblyError, match="rocker axis"):
        geometry.corners(broken)


def test_frame_with_z_is_a_rotation():
    for axis in ([1.0, 0.0, 0.0], [0.3, -0.2, 0.9], [0.0, 1.0, 0.0]):
        frame = geometry.frame_with_z(np.array(axis))
        np.testing.assert_allclose(frame.T @ frame, np.eye(3), atol=1e-12)
        assert np.linalg.det(frame) == pytest.approx(1.0)
        np.testing.assert_allclose(frame[:, 2], np.array(axis) / np.linalg.norm(axis))
