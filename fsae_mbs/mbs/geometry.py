"""Geometry and mass data of the multibody model, from the Vehicle. No Exudyn here.

Frame: the vehicle frame (ISO 8855 at design: x forward, y left, z up, m; ground at z = 0).

The corner geometry comes from :func:`fsae_mbs.kinematics.design_geometry` (design
position with the set-up's static camber, toe and anti-roll rocker height applied).

Bodies of the model and their mass (the vehicle's total stays exact, tested):

- chassis: everything sprung except the four rockers;
- four uprights, each carrying its corner's whole unsprung mass at the wheel centre, with
  the wheel's translational mass and its inertia (the spin inertia about the axle too, so
  that the wheel turns with the upright when the car pitches); the wheel's spin relative to
  its upright is a separate rotational coordinate with the spin inertia
  ``wheel_spin_inertia_kg_m2`` (the small cross term of the two is left out);
- four rockers (bell cranks) of ``ROCKER_MASS_KG`` each, part of the sprung mass;
- with steered corners, the steering rack of ``RACK_MASS_KG`` (rack bar and the inner ends
  of the tie rods) between their inner tie-rod points, part of the sprung mass.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from fsae_mbs.errors import AssemblyError
from fsae_mbs.kinematics.geometry import design_geometry
from fsae_mbs.vehicle import CORNER_CODES, CORNERS

#: ASSUMED: mass of one rocker (bell crank with bearings), kg; taken from the sprung mass.
ROCKER_MASS_KG = 0.30
#: ASSUMED: rocker inertia about its centre of mass, each axis, kg m^2.
ROCKER_INERTIA_KG_M2 = 3.0e-4
#: ASSUMED: mass of the steering rack (bar, inner tie-rod ends), kg; from the sprung mass.
RACK_MASS_KG = 1.0
#: ASSUMED: rack inertia about its centre of mass (a 0.4 m bar), Ixx, Iyy, Izz, kg m^2.
RACK_INERTIA_KG_M2 = (0.013, 1.0e-4, 0.013)
#: ASSUMED: unsprung inertia about the wheel centre without wheel spin (upright, hub,
#: brake and the wheel's transverse inertia), Ixx, Iyy, Izz in upright axes, kg m^2.
UPRIGHT_INERTIA_KG_M2 = (0.12, 0.05, 0.12)
#: ASSUMED: rotating inertia of gearbox output, chain/sprocket and differential, about
#: the differential axis, kg m^2.
DRIVELINE_INERTIA_KG_M2 = 0.05
#: Shortest link or axis the model accepts, m (shorter means coincident hardpoints).
MIN_LINK_LENGTH_M = 1e-3

#: Links between chassis (first) and upright (second) point.
UPRIGHT_LINKS = (
    ("lca_front", "lca_front", "lca_outer"),
    ("lca_rear", "lca_rear", "lca_outer"),
    ("uca_front", "uca_front", "uca_outer"),
    ("uca_rear", "uca_rear", "uca_outer"),
    ("tierod", "tierod_inner", "tierod_outer"),
)


@dataclass(frozen=True)
class Corner:
    """One corner of the model at design position.

    Attributes
    ----------
    axle, side, code : str
        e.g. ``"front"``, ``"left"``, ``"fl"``.
    points : dict[str, ndarray]
        Hardpoints in the vehicle frame, m (set-up applied).
    spin_axis : ndarray
        Unit wheel spin axis, pointing +y on both sides.
    links : dict[str, tuple[str, str, float]]
        Link name -> (chassis point, upright point, length m) for the five upright links.
    pushrod_length_m : float
    rocker_axis : ndarray
        Unit rocker axis (BC_axis -> BC_center).
    rocker_pivot : ndarray
        BC_center, the rocker's centre of mass and joint point, m.
    damper_length_m : float
        Coil-over length at design, m.
    arb_lever_ratio : float
        Anti-roll bar lever rotation per rocker rotation at design, about
        (pick-up radius / lever length) (see :func:`arb_lever_ratio`).
    steered : bool
    """

    axle: str
    side: str
    code: str
    points: dict
    spin_axis: np.ndarray
    links: dict
    pushrod_length_m: float
    rocker_axis: np.ndarray
    rocker_pivot: np.ndarray
    damper_length_m: float
    arb_lever_ratio: float
    steered: bool

    @property
    def wheel_center(self) -> np.ndarray:
        return self.points["wheel_center"]

    @property
    def side_sign(self) -> float:
        """+1 on the left (outboard = +y), -1 on the right."""
        return 1.0 if self.side == "left" else -1.0


def _unit(vector: np.ndarray, what: str) -> np.ndarray:
    norm = float(np.linalg.norm(vector))
    if norm < MIN_LINK_LENGTH_M:
        raise AssemblyError(f"{what} has zero length ({norm * 1e3:.3f} mm): coincident hardpoints")
    return vector / norm


def corner(vehicle, axle: str, side: str) -> Corner:
    """The model data of one corner (see :class:`Corner`).

    Raises
    ------
    AssemblyError
        For coincident hardpoints (a zero-length link or axis) or an alignment the
        suspension cannot reach.
    """
    _check_hardpoints(vehicle.axle(axle).points(side), axle, side)
    geometry = design_geometry(vehicle, axle, side)
    points = {name: np.array(value, dtype=float) for name, value in geometry.points.items()}
    spin = np.array(geometry.spin_axis, dtype=float)
    suspension = vehicle.axle(axle)
    links = {}
    for name, inner, outer in UPRIGHT_LINKS:
        length = float(np.linalg.norm(points[outer] - points[inner]))
        if length < MIN_LINK_LENGTH_M:
            raise AssemblyError(
                f"{axle} {side} corner: link {name} ({inner} - {outer}) has zero length"
            )
        links[name] = (inner, outer, length)
    pushrod = float(np.linalg.norm(points["prod_outboard"] - points["prod_inboard"]))
    damper = float(np.linalg.norm(points["damper_outboard"] - points["damper_inboard"]))
    for what, length in (("push rod", pushrod), ("coil-over", damper)):
        if length < MIN_LINK_LENGTH_M:
            raise AssemblyError(f"{axle} {side} corner: {what} has zero length")
    axis = _unit(points["BC_center"] - points["BC_axis"], f"{axle} {side} rocker axis")
    ratio = arb_lever_ratio(points, vehicle.setup.axle(axle).arb_rocker_lever_m)
    return Corner(
        axle=axle,
        side=side,
        code=CORNER_CODES[(axle, side)],
        points=points,
        spin_axis=spin / np.linalg.norm(spin),
        links=links,
        pushrod_length_m=pushrod,
        rocker_axis=axis,
        rocker_pivot=points["BC_center"].copy(),
        damper_length_m=damper,
        arb_lever_ratio=ratio,
        steered=suspension.steered,
    )


def arb_lever_ratio(points: dict, lever_m: float) -> float:
    """Anti-roll lever rotation per rocker rotation at design, rad/rad.

    The droplink from the rocker pick-up P (``arb_droplink``) to the lever end L keeps its
    length, so ``d . (a_r x (P - A)) dtheta = d . (a_b x (L - B)) dlambda`` with
    ``d = P - L``, the rocker axis ``a_r`` through A (BC_axis) and the bar axis ``a_b``
    through B (``arb_bend``). The lever end is ``arb_lever_end`` where the kinematics placed
    it, else ``lever_m`` from B along the pick-up arm's radial direction. For parallel axes
    the ratio is (pick-up radius / lever length).
    """
    a = points["BC_axis"]
    a_r = _unit(points["BC_center"] - a, "rocker axis")
    b = points["arb_bend"]
    a_b = _unit(points["arb_center"] - b, "anti-roll bar axis")
    pickup = points["arb_droplink"]
    end = points.get("arb_lever_end")
    if end is None:
        radial = pickup - a - ((pickup - a) @ a_r) * a_r
        radial = radial - (radial @ a_b) * a_b
        end = b + lever_m * _unit(radial, "anti-roll pick-up arm")
    drop = pickup - end
    lever_motion = float(drop @ np.cross(a_b, end - b))
    if abs(lever_motion) < MIN_LINK_LENGTH_M**2:
        raise AssemblyError("anti-roll droplink is in line with its lever: the bar cannot turn")
    return abs(float(drop @ np.cross(a_r, pickup - a)) / lever_motion)


#: Point pairs that must not coincide: links, pivot axes.
_DISTINCT = (
    *((name, inner, outer) for name, inner, outer in UPRIGHT_LINKS),
    ("push rod", "prod_outboard", "prod_inboard"),
    ("coil-over", "damper_outboard", "damper_inboard"),
    ("rocker axis", "BC_axis", "BC_center"),
    ("anti-roll bar axis", "arb_bend", "arb_center"),
)


def _check_hardpoints(points: dict, axle: str, side: str) -> None:
    """Refuse coincident hardpoints (zero-length links or axes) before any geometry."""
    for what, a, b in _DISTINCT:
        length = float(np.linalg.norm(points[a] - points[b]))
        if not length >= MIN_LINK_LENGTH_M:
            raise AssemblyError(
                f"{axle} {side} corner: {what} ({a} - {b}) has zero length "
                f"({length * 1e3:.3f} mm): coincident hardpoints"
            )


def corners(vehicle) -> list[Corner]:
    """All four corners in ``CORNERS`` order (fl, fr, rl, rr)."""
    return [corner(vehicle, axle, side) for axle, side in CORNERS]


def frame_with_z(axis: np.ndarray) -> np.ndarray:
    """A rotation matrix whose third column is the unit ``axis`` (for joint frames)."""
    z = axis / np.linalg.norm(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def point_inertia(mass: float, position: np.ndarray) -> np.ndarray:
    """Inertia of a point mass about the origin, kg m^2."""
    r = np.asarray(position, dtype=float)
    return mass * (float(r @ r) * np.eye(3) - np.outer(r, r))


@dataclass(frozen=True)
class BodyMass:
    """Mass, centre of mass (vehicle frame, m) and inertia about it (kg m^2)."""

    mass_kg: float
    centre_m: np.ndarray
    inertia_kg_m2: np.ndarray


@dataclass(frozen=True)
class ModelMasses:
    """Masses of the model's bodies; they add up to the vehicle's mass properties."""

    chassis: BodyMass
    uprights: tuple[BodyMass, ...]
    rockers: tuple[BodyMass, ...]
    wheel_spin_inertia_kg_m2: float
    rack: BodyMass | None = None  #: None without steered corners

    def total(self) -> BodyMass:
        """Mass, centre and inertia of all bodies together (wheel spin inertia included)."""
        bodies = [self.chassis, *self.uprights, *self.rockers]
        bodies += [] if self.rack is None else [self.rack]
        mass = sum(b.mass_kg for b in bodies)
        centre = sum(b.mass_kg * b.centre_m for b in bodies) / mass
        inertia = np.zeros((3, 3))
        for b in bodies:
            inertia += b.inertia_kg_m2 + point_inertia(b.mass_kg, b.centre_m - centre)
        return BodyMass(mass, centre, inertia)


def model_masses(vehicle, corner_list: list[Corner]) -> ModelMasses:
    """Split the vehicle's mass properties over the model's bodies (see module doc).

    Raises
    ------
    AssemblyError
        If what is left for the chassis is not a physical rigid body.
    """
    total = vehicle.mass
    m_u = total.unsprung_mass_per_corner_kg
    spin = total.wheel_spin_inertia_kg_m2
    upright_inertia = np.diag(UPRIGHT_INERTIA_KG_M2) + spin * np.diag([0.0, 1.0, 0.0])
    uprights = tuple(BodyMass(m_u, c.wheel_center.copy(), upright_inertia) for c in corner_list)
    rocker_inertia = ROCKER_INERTIA_KG_M2 * np.eye(3)
    rockers = tuple(
        BodyMass(ROCKER_MASS_KG, c.rocker_pivot.copy(), rocker_inertia) for c in corner_list
    )
    rack = _rack(corner_list)
    others = [*uprights, *rockers] + ([] if rack is None else [rack])
    m_c = total.total_mass_kg - sum(b.mass_kg for b in others)
    centre = (
        total.total_mass_kg * total.centre_of_mass_m - sum(b.mass_kg * b.centre_m for b in others)
    ) / m_c
    origin_inertia = total.inertia_kg_m2 + point_inertia(
        total.total_mass_kg, total.centre_of_mass_m
    )
    for b in others:
        origin_inertia = origin_inertia - b.inertia_kg_m2 - point_inertia(b.mass_kg, b.centre_m)
    inertia = origin_inertia - point_inertia(m_c, centre)
    inertia = 0.5 * (inertia + inertia.T)
    if m_c <= 0.0 or np.any(np.linalg.eigvalsh(inertia) <= 0.0):
        raise AssemblyError("the unsprung parts and rockers leave no physical chassis body")
    return ModelMasses(BodyMass(m_c, centre, inertia), uprights, rockers, spin, rack)


def _rack(corner_list: list[Corner]) -> BodyMass | None:
    """The steering rack, centred between the steered corners' inner tie-rod points."""
    inner = [c.points["tierod_inner"] for c in corner_list if c.steered]
    if not inner:
        return None
    centre = np.mean(inner, axis=0)
    return BodyMass(RACK_MASS_KG, centre, np.diag(RACK_INERTIA_KG_M2))
