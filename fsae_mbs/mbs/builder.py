"""Build the Exudyn multibody model of the car from a Vehicle (with its Setup) and a road.

Frame: the ground frame of :mod:`fsae_mbs.mbs.road` (ISO 8855 axes; origin on the design
ground plane under the car's centre of mass at the start). Body frames are parallel to the
vehicle axes at design, with their origin at the body's centre of mass. SI units.

Topology (one suspension degree of freedom per corner plus wheel spin; docs/procedures.md):

- chassis, four uprights and four rockers: rigid bodies on Euler-parameter nodes;
- per upright five massless links of constant length (four wishbone arms, tie rod or
  rear toe link), each one distance constraint; the push rod is a sixth, to the rocker;
- rocker on a revolute joint to the chassis; coil-over from rocker to chassis: a linear
  spring-damper whose stiffness, damping and offset force the simulation sets each step to
  the segment of the four-slope damper and the end stops it is on (exact piecewise-linear,
  implicit within a step);
- anti-roll bar: a torsional spring on the sum of the two rockers' rotations (the roll
  component; heave is free) of rate ``K_bar (r/h)^2 / 4``, r the droplink pick-up radius
  on the rocker and h the bar's lever length (see :func:`arb_coupling_rate`);
  optional heave spring between the two rockers' coil-over pick-ups;
- wheels: each upright carries its wheel's mass and inertia; the wheel's spin relative
  to the upright is a rotational coordinate (the four spins, the differential carrier and
  the engine crank are the six coordinates of one node), and the spinning wheel's
  gyroscopic moment is applied to its upright. This replaces a wheel body on a revolute
  joint (7 coordinates and 6 constraints a wheel) at the cost of the tiny cross term of
  spin and upright rotation. Brakes, clutch and limited-slip differential are regularised
  dry-friction elements on these coordinates (implicit, so a wheel locks without chatter);
  an open differential constraint ``2 carrier = left + right``, a spool ``left = right``;
- tyre: forces and moments computed once per step at the contact point (in the
  simulation's pre-step function) and applied to the upright as force and moment about
  the wheel centre, in the upright's axes, so that they turn with it during the step (a
  load fixed in the ground frame lags the car's yaw by a step: an error of order h in
  every steady turn); the axial moment goes to the wheel's spin coordinate. Two linear
  elements carry the stiff parts of the change within the step implicitly (their value at
  the step start is taken off the explicit load): a spring-damper along the road normal
  (re-centred every step) for the vertical force, and a damper on the wheel spin for the
  change of Fx with the spin (the slip velocity ``v_sx = V_cx - Omega R_e``): the spin's
  small inertia makes that mode stiff (time constant about 3 ms at speed; at walking
  pace the carcass spring against the spin inertia rings at about 30 Hz), and
  explicitly it rings for h >= 2 ms. The slip velocity's other part, the contact
  point's speed, moves with the car's large mass and is predicted explicitly (see
  :mod:`fsae_mbs.mbs.tyre_force`). The aerodynamic and driveline loads on the chassis are
  in its axes too.

Steering: the inner tie-rod points of the steered corners sit on a rack body on a prismatic
joint along the chassis y axis. Its travel relative to the chassis is a coordinate held
towards ``p theta`` (p the rack ratio, theta the steering-wheel angle, set each step as the
element's offset) by a spring-damper of the steering system's rate ``k / p^2``
(:mod:`fsae_mbs.mbs.steering`), implicit, so the rack gives way under the tie-rod forces;
a rigid steering (no stiffness given) holds it there by a constraint.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fsae_mbs.errors import InputError
from fsae_mbs.mbs import geometry, steering
from fsae_mbs.mbs._exudyn import exu, items
from fsae_mbs.mbs.road import FlatRoad, Road
from fsae_mbs.units import G
from fsae_mbs.vehicle import CORNERS
from fsae_mbs.vehicle.differential import SLIP_ZONE_RAD_PER_S

#: Index of each rotational coordinate in the driveline node.
SPIN_FL, SPIN_FR, SPIN_RL, SPIN_RR, CARRIER, CRANK = range(6)
#: Regularisation speed of the brakes (wheel, rad/s), the limited-slip clutch packs
#: (wheel-to-wheel, rad/s) and the main clutch (crank, rad/s): friction torque grows
#: linearly from zero over this speed, so a locked wheel turns at most this fast.
BRAKE_ZONE_RAD_PER_S = 0.2
LSD_ZONE_RAD_PER_S = SLIP_ZONE_RAD_PER_S  # the differential law's speed form
CLUTCH_ZONE_RAD_PER_S = 2.0


@dataclass
class CornerItems:
    """Exudyn indices of one corner and the data the pre-step function needs."""

    corner: geometry.Corner
    index: int
    upright_node: int = -1
    upright_body: int = -1
    rocker_node: int = -1
    rocker_body: int = -1
    coilover: int = -1
    tyre_spring: int = -1
    brake: int = -1
    spin_damper: int = -1
    upright_force: int = -1
    upright_torque: int = -1
    spin_load: int = -1
    spin_marker: int = -1
    link_objects: dict = field(default_factory=dict)
    pushrod: int = -1
    spring_lock: int = -1
    spin_local_axis: np.ndarray = field(default_factory=lambda: np.array([0.0, 1.0, 0.0]))
    design_position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    ride_height_local: np.ndarray = field(default_factory=lambda: np.zeros(3))
    damper_markers: tuple = ()
    wheel_centre_marker: int = -1
    parking_spring: int = -1


@dataclass
class Model:
    """An assembled multibody model and the indices of its parts.

    Attributes
    ----------
    vehicle : Vehicle
    road : Road
    system_container, mbs : exudyn objects
    corners : list[CornerItems]
        fl, fr, rl, rr.
    masses : geometry.ModelMasses
    origin_shift : ndarray
        Ground position minus vehicle-frame position at design, m.
    static : bool
        True for the static build (wheel spin locked, parking springs).
    lock_suspension : bool
        True if the coil-overs are rigid (the build that finds the spring preloads).
    """

    vehicle: object
    road: Road
    system_container: object
    mbs: object
    corners: list
    masses: geometry.ModelMasses
    origin_shift: np.ndarray
    static: bool
    lock_suspension: bool
    gravity: float
    chassis_node: int = -1
    chassis_body: int = -1
    chassis_force: int = -1
    chassis_torque: int = -1
    drive_node: int = -1
    drive_markers: list = field(default_factory=list)
    clutch: int = -1
    lsd: object = None
    spool: object = None
    differential: int = -1
    crank_load: int = -1
    carrier_load: int = -1
    arb: dict = field(default_factory=dict)
    heave: dict = field(default_factory=dict)
    spin_locks: list = field(default_factory=list)
    #: rack node and body, and the steering element on the rack travel (a spring-damper, or
    #: a constraint if rigid); None without steered corners
    rack_node: object = None
    rack_body: object = None
    rack_connector: object = None
    preloads_n: list = field(default_factory=lambda: [0.0, 0.0, 0.0, 0.0])


def arb_coupling_rate(vehicle, axle: str, lever_ratio: float | None = None) -> float:
    """Rate of the anti-roll coupling on the sum of the rocker rotations, N m/rad.

    The bar (torsional rate ``K = G pi d^4 / (32 L)``) is fixed to the chassis at
    ``arb_center`` and carries a lever of length h (the set-up's anti-roll rocker height)
    at ``arb_bend``; each rocker's droplink turns it ``rho = r / h`` times the rocker angle
    (r the pick-up radius, :func:`fsae_mbs.mbs.geometry.arb_lever_ratio`). The droplinks
    meet the lever tip through a balance beam, so the bar twists by the roll component
    ``Phi = rho (theta_l + theta_r) / 2`` (rocker angles about mirrored axes) and heave is
    free. Energy ``K Phi^2 / 2 = k (theta_l + theta_r)^2 / 2`` with ``k = K rho^2 / 4``: a
    longer lever is softer, as h^-2.

    Parameters
    ----------
    vehicle : Vehicle
    axle : str
    lever_ratio : float, optional
        rho; default computed from the axle's left corner at design.
    """
    if lever_ratio is None:
        lever_ratio = geometry.corner(vehicle, axle, "left").arb_lever_ratio
    return vehicle.axle(axle).arb.torsional_rate_nm_per_rad * lever_ratio**2 / 4.0


def build_model(
    vehicle,
    road: Road | None = None,
    *,
    static: bool = False,
    lock_suspension: bool = False,
    preloads_n=None,
    gravity_m_per_s2: float = G,
    parking_stiffness_n_per_m: float = 2.0e4,
) -> Model:
    """Build and assemble the multibody model at design position.

    Parameters
    ----------
    vehicle : Vehicle
        The car with its set-up.
    road : Road, optional
        Road surface; default a flat road at z = 0.
    static : bool
        Build for static equilibrium: wheel spin and driveline locked, tyres as linear
        springs with in-plane parking springs at the contact points (see
        :mod:`fsae_mbs.mbs.static`).
    lock_suspension : bool
        Coil-overs rigid at design length (finds the spring preloads).
    preloads_n : sequence of 4 floats, optional
        Coil-over compression force at design length per corner, N (fl, fr, rl, rr).
    gravity_m_per_s2 : float
    parking_stiffness_n_per_m : float
        In-plane stiffness of the static build's parking springs, N/m.

    Returns
    -------
    Model

    Raises
    ------
    AssemblyError
        Coincident hardpoints, an unreachable alignment, or no physical chassis body.
    """
    road = FlatRoad() if road is None else road
    corner_list = geometry.corners(vehicle)
    masses = geometry.model_masses(vehicle, corner_list)
    cg = vehicle.mass.centre_of_mass_m
    shift = np.array([-cg[0], -cg[1], 0.0])
    sc = exu.SystemContainer()
    mbs = sc.AddSystem()
    model = Model(
        vehicle=vehicle,
        road=road,
        system_container=sc,
        mbs=mbs,
        corners=[CornerItems(c, i) for i, c in enumerate(corner_list)],
        masses=masses,
        origin_shift=shift,
        static=static,
        lock_suspension=lock_suspension,
        gravity=gravity_m_per_s2,
    )
    if preloads_n is not None:
        model.preloads_n = [float(p) for p in preloads_n]
    builder = _Builder(model, parking_stiffness_n_per_m)
    builder.build()
    mbs.Assemble()
    return model


class _Builder:
    """Adds the items of :class:`Model` to its mbs (one method per subsystem)."""

    def __init__(self, model: Model, parking_stiffness: float):
        self.model = model
        self.mbs = model.mbs
        self.parking_stiffness = parking_stiffness
        self.ground = self.mbs.AddObject(items.ObjectGround())
        self.ground_node = self.mbs.AddNode(items.NodePointGround())
        self.ground_coordinate = self.mbs.AddMarker(
            items.MarkerNodeCoordinate(nodeNumber=self.ground_node, coordinate=0)
        )

    # -- helpers -----------------------------------------------------------------
    def ground_pos(self, vehicle_point: np.ndarray) -> list[float]:
        return (np.asarray(vehicle_point, dtype=float) + self.model.origin_shift).tolist()

    def rigid_body(self, mass: geometry.BodyMass, name: str) -> tuple[int, int]:
        node = self.mbs.AddNode(
            items.NodeRigidBodyEP(
                name=name, referenceCoordinates=[*self.ground_pos(mass.centre_m), 1, 0, 0, 0]
            )
        )
        j = mass.inertia_kg_m2
        body = self.mbs.AddObject(
            items.ObjectRigidBody(
                name=name,
                nodeNumber=node,
                mass=mass.mass_kg,
                inertia=[j[0, 0], j[1, 1], j[2, 2], j[1, 2], j[0, 2], j[0, 1]],
            )
        )
        marker = self.mbs.AddMarker(items.MarkerBodyMass(bodyNumber=body))
        self.mbs.AddLoad(
            items.LoadMassProportional(
                markerNumber=marker, loadVector=[0.0, 0.0, -self.model.gravity]
            )
        )
        return node, body

    def position_marker(self, body: int, centre: np.ndarray, point: np.ndarray) -> int:
        local = (np.asarray(point, dtype=float) - centre).tolist()
        return self.mbs.AddMarker(items.MarkerBodyPosition(bodyNumber=body, localPosition=local))

    def rigid_marker(self, body: int, centre: np.ndarray, point: np.ndarray) -> int:
        local = (np.asarray(point, dtype=float) - centre).tolist()
        return self.mbs.AddMarker(items.MarkerBodyRigid(bodyNumber=body, localPosition=local))

    def joint_marker(self, body: int, centre: np.ndarray, point: np.ndarray, frame) -> int:
        """Rigid marker at ``point`` whose local axes are ``frame`` (joint z along col 3)."""
        local = np.asarray(point, dtype=float) - centre
        return self.mbs.AddMarker(
            items.MarkerBodyRigid(
                bodyNumber=body, localHT=exu.HT(rotation=np.asarray(frame), translation=local)
            )
        )

    # -- the car -----------------------------------------------------------------
    def build(self) -> None:
        model = self.model
        chassis = model.masses.chassis
        model.chassis_node, model.chassis_body = self.rigid_body(chassis, "chassis")
        com = self.rigid_marker(model.chassis_body, chassis.centre_m, chassis.centre_m)
        model.chassis_force = self.mbs.AddLoad(
            items.LoadForceVector(markerNumber=com, bodyFixed=True)
        )
        model.chassis_torque = self.mbs.AddLoad(
            items.LoadTorqueVector(markerNumber=com, bodyFixed=True)
        )
        self.build_rack()
        self.build_driveline()
        for item in model.corners:
            self.build_corner(item)
        for axle in ("front", "rear"):
            self.build_arb(axle)
            self.build_heave_spring(axle)
        if model.static:
            self.lock_driveline()

    def build_corner(self, item: CornerItems) -> None:
        model, mbs, c = self.model, self.mbs, item.corner
        chassis = model.masses.chassis
        upright = model.masses.uprights[item.index]
        rocker = model.masses.rockers[item.index]
        item.upright_node, item.upright_body = self.rigid_body(upright, f"upright_{c.code}")
        item.rocker_node, item.rocker_body = self.rigid_body(rocker, f"rocker_{c.code}")
        item.design_position = np.array(self.ground_pos(c.wheel_center))
        item.spin_local_axis = c.spin_axis.copy()
        item.ride_height_local = c.points["ride_height"] - chassis.centre_m
        for name, (inner, outer, length) in c.links.items():
            if name == "tierod" and c.steered and model.rack_body is not None:
                m_inner = self.position_marker(
                    model.rack_body, model.masses.rack.centre_m, c.points[inner]
                )
            else:
                m_inner = self.position_marker(
                    model.chassis_body, chassis.centre_m, c.points[inner]
                )
            m_outer = self.position_marker(item.upright_body, upright.centre_m, c.points[outer])
            item.link_objects[name] = mbs.AddObject(
                items.ObjectConnectorDistance(markerNumbers=[m_inner, m_outer], distance=length)
            )
        # rocker: revolute joint about BC_axis -> BC_center, push rod from the upright
        frame = geometry.frame_with_z(c.rocker_axis)
        m_pivot_c = self.joint_marker(model.chassis_body, chassis.centre_m, c.rocker_pivot, frame)
        m_pivot_r = self.joint_marker(item.rocker_body, rocker.centre_m, c.rocker_pivot, frame)
        mbs.AddObject(items.ObjectJointRevoluteZ(markerNumbers=[m_pivot_c, m_pivot_r]))
        m_prod_u = self.position_marker(
            item.upright_body, upright.centre_m, c.points["prod_outboard"]
        )
        m_prod_r = self.position_marker(item.rocker_body, rocker.centre_m, c.points["prod_inboard"])
        item.pushrod = mbs.AddObject(
            items.ObjectConnectorDistance(
                markerNumbers=[m_prod_u, m_prod_r],
                distance=c.pushrod_length_m,
            )
        )
        # coil-over: rocker (damper_outboard) to chassis (damper_inboard)
        m_damper_r = self.position_marker(
            item.rocker_body, rocker.centre_m, c.points["damper_outboard"]
        )
        m_damper_c = self.position_marker(
            model.chassis_body, chassis.centre_m, c.points["damper_inboard"]
        )
        settings = model.vehicle.setup.axle(c.axle)
        preload = model.preloads_n[item.index]
        if model.lock_suspension:
            item.spring_lock = mbs.AddObject(
                items.ObjectConnectorDistance(
                    markerNumbers=[m_damper_c, m_damper_r],
                    distance=c.damper_length_m,
                )
            )
        item.coilover = mbs.AddObject(
            items.ObjectConnectorSpringDamper(
                markerNumbers=[m_damper_c, m_damper_r],
                referenceLength=c.damper_length_m,
                stiffness=0.0 if model.lock_suspension else settings.spring_rate_n_per_m,
                damping=0.0,
                force=0.0 if model.lock_suspension else -preload,
            )
        )
        item.damper_markers = (m_damper_c, m_damper_r)
        self.build_tyre(item, upright)
        self.build_wheel(item)

    def build_tyre(self, item: CornerItems, upright: geometry.BodyMass) -> None:
        """Loads for the tyre forces and the linear spring along the road normal."""
        mbs = self.mbs
        m_wc = self.rigid_marker(item.upright_body, upright.centre_m, upright.centre_m)
        item.upright_force = mbs.AddLoad(items.LoadForceVector(markerNumber=m_wc, bodyFixed=True))
        item.upright_torque = mbs.AddLoad(items.LoadTorqueVector(markerNumber=m_wc, bodyFixed=True))
        m_ground = mbs.AddMarker(items.MarkerBodyPosition(bodyNumber=self.ground))
        item.tyre_spring = mbs.AddObject(
            items.ObjectConnectorCartesianSpringDamper(
                markerNumbers=[m_ground, m_wc],
                stiffness=[0.0, 0.0, 0.0],
                damping=[0.0, 0.0, 0.0],
                offset=item.design_position.tolist(),
            )
        )
        item.wheel_centre_marker = m_wc
        if self.model.static:
            # in-plane parking spring at the contact point (design: under the wheel centre)
            contact = item.design_position - np.array([0.0, 0.0, item.design_position[2]])
            m_contact = mbs.AddMarker(
                items.MarkerBodyPosition(
                    bodyNumber=item.upright_body,
                    localPosition=(contact - item.design_position).tolist(),
                )
            )
            m_anchor = mbs.AddMarker(
                items.MarkerBodyPosition(bodyNumber=self.ground, localPosition=contact.tolist())
            )
            k = self.parking_stiffness
            item.parking_spring = mbs.AddObject(
                items.ObjectConnectorCartesianSpringDamper(
                    markerNumbers=[m_anchor, m_contact],
                    stiffness=[k, k, 0.0],
                )
            )

    def build_wheel(self, item: CornerItems) -> None:
        """Spin coordinate load and brake of one wheel."""
        mbs = self.mbs
        item.spin_marker = self.model.drive_markers[item.index]
        item.spin_load = mbs.AddLoad(items.LoadCoordinate(markerNumber=item.spin_marker, load=0.0))
        # the tyre's Fx response to the wheel spin within the step, linearised each step
        # (implicit: the spin-slip mode is stiff)
        item.spin_damper = mbs.AddObject(
            items.ObjectConnectorCoordinateSpringDamper(
                markerNumbers=[self.ground_coordinate, item.spin_marker], damping=0.0
            )
        )
        item.brake = mbs.AddObject(
            items.ObjectConnectorCoordinateSpringDamperExt(
                markerNumbers=[self.ground_coordinate, item.spin_marker],
                dynamicFrictionForce=0.0,
                frictionProportionalZone=BRAKE_ZONE_RAD_PER_S,
            )
        )

    def build_rack(self) -> None:
        """Rack body on a prismatic joint along chassis y, and its steering element."""
        model, mbs = self.model, self.mbs
        rack = model.masses.rack
        if rack is None:
            return
        model.rack_node, model.rack_body = self.rigid_body(rack, "rack")
        chassis = model.masses.chassis
        along_y = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])  # joint x = y
        on_chassis = self.joint_marker(model.chassis_body, chassis.centre_m, rack.centre_m, along_y)
        on_rack = self.joint_marker(model.rack_body, rack.centre_m, rack.centre_m, along_y)
        mbs.AddObject(items.ObjectJointPrismaticX(markerNumbers=[on_chassis, on_rack]))
        travel = mbs.AddMarker(
            items.MarkerBodiesRelativeTranslationCoordinate(
                bodyNumbers=[model.chassis_body, model.rack_body],
                localPosition0=(rack.centre_m - chassis.centre_m).tolist(),
                localPosition1=[0.0, 0.0, 0.0],
                axis0=[0.0, 1.0, 0.0],
            )
        )
        markers = [self.ground_coordinate, travel]
        setup = model.vehicle.steering
        if setup.rigid:
            model.rack_connector = mbs.AddObject(
                items.ObjectConnectorCoordinate(markerNumbers=markers, offset=0.0)
            )
            return
        rate = steering.rack_rate_n_per_m(
            setup.torsional_stiffness_nm_per_rad, setup.rack_travel_per_steering_wheel_m_per_rad
        )
        model.rack_connector = mbs.AddObject(
            items.ObjectConnectorCoordinateSpringDamper(
                markerNumbers=markers,
                stiffness=rate,
                damping=steering.rack_damping_n_s_per_m(rate, rack.mass_kg),
                offset=0.0,
            )
        )

    def build_driveline(self) -> None:
        """One node: spin of the four wheels, differential carrier, engine crank."""
        model, mbs = self.model, self.mbs
        vehicle = model.vehicle
        spin = vehicle.mass.wheel_spin_inertia_kg_m2
        inertia = [spin] * 4 + [geometry.DRIVELINE_INERTIA_KG_M2]
        inertia.append(vehicle.powertrain.engine_inertia_kg_m2)
        model.drive_node = mbs.AddNode(
            items.NodeGenericODE2(
                name="driveline",
                numberOfODE2Coordinates=6,
                referenceCoordinates=[0.0] * 6,
                initialCoordinates=[0.0] * 6,
                initialCoordinates_t=[0.0] * 6,
            )
        )
        mbs.AddObject(
            items.ObjectGenericODE2(nodeNumbers=[model.drive_node], massMatrix=np.diag(inertia))
        )
        model.drive_markers = [
            mbs.AddMarker(items.MarkerNodeCoordinate(nodeNumber=model.drive_node, coordinate=i))
            for i in range(6)
        ]
        all_coordinates = mbs.AddMarker(items.MarkerNodeCoordinates(nodeNumber=model.drive_node))
        ground_coordinates = mbs.AddMarker(items.MarkerNodeCoordinates(nodeNumber=self.ground_node))
        scaling = np.zeros((1, 6))
        scaling[0, SPIN_RL] = scaling[0, SPIN_RR] = -1.0
        scaling[0, CARRIER] = 2.0
        model.differential = mbs.AddObject(
            items.ObjectConnectorCoordinateVector(
                markerNumbers=[all_coordinates, ground_coordinates],
                scalingMarker0=scaling,
                scalingMarker1=np.zeros((1, 0)),
            )
        )
        powertrain = vehicle.powertrain
        if powertrain.differential == "spool":
            model.spool = mbs.AddObject(
                items.ObjectConnectorCoordinate(
                    markerNumbers=[model.drive_markers[SPIN_RL], model.drive_markers[SPIN_RR]],
                )
            )
        elif powertrain.differential == "limited_slip":
            model.lsd = mbs.AddObject(
                items.ObjectConnectorCoordinateSpringDamperExt(
                    markerNumbers=[model.drive_markers[SPIN_RL], model.drive_markers[SPIN_RR]],
                    dynamicFrictionForce=powertrain.differential_preload_nm,
                    frictionProportionalZone=LSD_ZONE_RAD_PER_S,
                )
            )
        else:
            raise InputError(
                f"unknown differential '{powertrain.differential}'", key="powertrain.differential"
            )
        model.clutch = mbs.AddObject(
            items.ObjectConnectorCoordinateSpringDamperExt(
                markerNumbers=[model.drive_markers[CRANK], model.drive_markers[CARRIER]],
                factor0=1.0,
                factor1=powertrain.overall_ratio(1),
                dynamicFrictionForce=0.0,
                frictionProportionalZone=CLUTCH_ZONE_RAD_PER_S,
            )
        )
        model.crank_load = mbs.AddLoad(
            items.LoadCoordinate(markerNumber=model.drive_markers[CRANK], load=0.0)
        )
        # the driveline's losses against the carrier's drive (set each step)
        model.carrier_load = mbs.AddLoad(
            items.LoadCoordinate(markerNumber=model.drive_markers[CARRIER], load=0.0)
        )

    def lock_driveline(self) -> None:
        """Static build: every rotational coordinate held (the carrier by the differential)."""
        locked = [SPIN_FL, SPIN_FR, SPIN_RL, CRANK]
        if self.model.spool is None:
            locked.append(SPIN_RR)
        for marker in (self.model.drive_markers[i] for i in locked):
            self.model.spin_locks.append(
                self.mbs.AddObject(
                    items.ObjectConnectorCoordinate(
                        markerNumbers=[self.ground_coordinate, marker],
                    )
                )
            )

    def build_arb(self, axle: str) -> None:
        """Torsional coupling of the sum of the two rockers' rotations (roll only)."""
        model, mbs = self.model, self.mbs
        left, right = (item for item in model.corners if item.corner.axle == axle)
        ratio = 0.5 * (left.corner.arb_lever_ratio + right.corner.arb_lever_ratio)
        rate = arb_coupling_rate(model.vehicle, axle, ratio)
        chassis = model.masses.chassis
        markers = []
        for item, sense in ((left, 1.0), (right, -1.0)):
            axis = sense * item.corner.rocker_axis
            markers.append(
                mbs.AddMarker(
                    items.MarkerBodiesRelativeRotationCoordinate(
                        bodyNumbers=[model.chassis_body, item.rocker_body],
                        localPosition0=(item.corner.rocker_pivot - chassis.centre_m).tolist(),
                        localPosition1=[0.0, 0.0, 0.0],
                        axis0=axis.tolist(),
                    )
                )
            )
        model.arb[axle] = {
            "object": mbs.AddObject(
                items.ObjectConnectorCoordinateSpringDamper(markerNumbers=markers, stiffness=rate)
            ),
            "rate": rate,
            "markers": markers,
            "bar_rate": model.vehicle.axle(axle).arb.torsional_rate_nm_per_rad,
            "lever_ratio": ratio,
        }

    def build_heave_spring(self, axle: str) -> None:
        """Optional third spring between the two rockers' coil-over pick-ups."""
        model = self.model
        rate = model.vehicle.axle(axle).heave_spring_rate_n_per_m
        if rate <= 0.0:
            return
        left, right = (item for item in model.corners if item.corner.axle == axle)
        a, b = left.damper_markers[1], right.damper_markers[1]
        length = float(
            np.linalg.norm(
                left.corner.points["damper_outboard"] - right.corner.points["damper_outboard"]
            )
        )
        model.heave[axle] = self.mbs.AddObject(
            items.ObjectConnectorSpringDamper(
                markerNumbers=[a, b], referenceLength=length, stiffness=rate,
            )
        )  # fmt: skip


__all__ = ["CORNERS", "Model", "arb_coupling_rate", "build_model"]
