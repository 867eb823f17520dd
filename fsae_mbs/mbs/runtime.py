"""Once per step: read the model's state, compute the external forces, set the elements.

Frame: ground frame (ISO 8855 axes, z up, origin under the start position of the centre
of mass); chassis-axis quantities say so. SI units inside; channel names carry units.

:class:`ModelRuntime` is what the simulation's pre-step function calls: it evaluates the
four tyres at their contact points, aerodynamics, engine, clutch, differential and brakes
from the state at the start of the step and the driver's inputs, writes the loads and the
friction elements' parameters, sets the coil-overs to their four-slope damper and
end-stop segments, and moves the steering rack. What it evaluated (state, tyre records,
coil-over motion, driveline torques) stays on it for the result channels of that instant
(:class:`~fsae_mbs.mbs.channels.ChannelRecorder`).
"""

from __future__ import annotations

import math

from fsae_mbs.drivers.interface import DriverInputs
from fsae_mbs.errors import SimulationError
from fsae_mbs.mbs._exudyn import exu
from fsae_mbs.mbs.builder import CARRIER, CRANK, Model
from fsae_mbs.mbs.channels import CODES
from fsae_mbs.mbs.geometry import DRIVELINE_INERTIA_KG_M2
from fsae_mbs.mbs.powertrain import (
    BrakeLaw,
    EngineLaw,
    clutch_capacity_nm,
    crank_reaction_nm,
    driveline_loss_nm,
    gear_ratio,
    rotor_gyroscopic_moment_nm,
)
from fsae_mbs.mbs.tyre_force import WheelContact, WheelTyre
from fsae_mbs.tyre.backend import FLOAT
from fsae_mbs.vehicle.differential import Differential

OV = exu.OutputVariableType
#: Lag of the limited-slip differential's torque sensing (ramp and clutch packs), s.
LSD_SENSING_TIME_CONSTANT_S = 0.05


def _to_body(rot, g) -> list[float]:
    """Ground-frame vector ``g`` in the axes of the body of rotation ``rot`` (row-major,
    body to ground): ``R^T g``, for the body-fixed loads."""
    g0, g1, g2 = g
    return [
        rot[0] * g0 + rot[3] * g1 + rot[6] * g2,
        rot[1] * g0 + rot[4] * g1 + rot[7] * g2,
        rot[2] * g0 + rot[5] * g1 + rot[8] * g2,
    ]


class ModelRuntime:
    """Per-step force computation of one :class:`Model`.

    Parameters
    ----------
    model : Model
    road_friction_scale : float
        Road friction relative to the tyre's test surface.
    static_speed_m_per_s : float
        Static builds only: airspeed for the downforce the static solution carries.
    max_airborne_time_s : float or None
        A wheel off the road longer than this is an error (None: never).
    max_wheel_lift_m : float
        A tyre this far clear of the road is an error, m.

    Attributes
    ----------
    state, spins
        The state evaluated last (:meth:`read_state`): chassis and uprights, driveline
        speeds (rad/s).
    results : list
        Per wheel: the tyre's record, spin axis and road normal of that state
        (:meth:`~fsae_mbs.mbs.tyre_force.WheelContact.evaluate`).
    coilover_motion : list of (float, float)
        Per corner: coil-over length (m) and extension speed (m/s) of the last step.
    design_lengths, spring_rates, dampers, end_stops : list
        Per corner: coil-over length at design (m), spring rate (N/m), damper curve and
        end stops.
    downforce, drag : float
        Aerodynamic loads of that state, N.
    engine_torque, clutch_torque, t_carrier, lsd_force : float
        Engine torque on the crank, clutch torque on it, torque into the differential and
        the limited-slip differential's locking torque (to the left wheel from the right,
        :mod:`fsae_mbs.vehicle.differential`) of the last step, N m (0 parked).
    differential : Differential
        The rear differential's law.
    inputs, gear
        The driver's inputs in force and the gear engaged.
    """

    def __init__(
        self,
        model: Model,
        road_friction_scale: float = 1.0,
        static_speed_m_per_s: float = 0.0,
        max_airborne_time_s: float | None = 1.0,
        max_wheel_lift_m: float = 0.25,
    ):
        self.model = model
        self.mbs = model.mbs
        vehicle = model.vehicle
        self.static = model.static
        self.static_speed = static_speed_m_per_s
        self.max_airborne = max_airborne_time_s
        self.max_lift = max_wheel_lift_m
        tyre = vehicle.tyre  # read once, at load_vehicle
        if road_friction_scale != 1.0:
            tyre = tyre.with_road_friction(road_friction_scale)
        self.wheels = []
        for item in model.corners:
            pressure = vehicle.setup.axle(item.corner.axle).tyre_pressure_pa
            wheel_tyre = WheelTyre(tyre.for_side(item.corner.side), pressure)
            self.wheels.append(WheelContact(wheel_tyre, model.road))
        self.engine = EngineLaw(vehicle.powertrain)
        self.brakes = BrakeLaw(vehicle.brakes, vehicle.setup.brake_balance_front)
        self.powertrain = vehicle.powertrain
        self.differential = Differential.from_powertrain(vehicle.powertrain)
        self.crank_inertia = vehicle.powertrain.engine_inertia_kg_m2
        self.aero = vehicle.aero
        self.spin_inertia = vehicle.mass.wheel_spin_inertia_kg_m2
        chassis = model.masses.chassis
        # plain floats for the per-step math (numpy scalars are ~10x slower there)
        self.spin_axes = [tuple(map(float, item.spin_local_axis)) for item in model.corners]
        x_front = vehicle.front.axle_x_m - chassis.centre_m[0]
        x_rear = vehicle.rear.axle_x_m - chassis.centre_m[0]
        cp_front = vehicle.aero.centre_of_pressure_front
        self.aero_pitch_arm = float(cp_front * x_front + (1.0 - cp_front) * x_rear)
        self.aero_drag_height = float(
            vehicle.aero.centre_of_pressure_height_m - chassis.centre_m[2]
        )
        self.rack_per_rad = vehicle.steering.rack_travel_per_steering_wheel_m_per_rad
        self.rack_limit = vehicle.steering.rack_travel_limit_m
        self.wheel_limit = vehicle.steering.steering_wheel_limit_rad
        self.inputs = DriverInputs()
        self.gear = 0
        self.shift_cut_until = -1.0
        self.rack = 0.0
        # driveline torques of the last step, N m (none before the first, nor parked)
        self.engine_torque = self.clutch_torque = self.t_carrier = self.lsd_force = 0.0
        self.brake_level_next = 0.0
        self.lsd_torque = self._lsd_torque_next = 0.0
        self.airborne = [None] * 4
        self._tyre_spring = [None] * 4
        self._brakes_set = [-1.0] * 4
        self._spin_damping = [0.0] * 4
        self._segments = [None] * 4
        self._last_gear_ratio = None
        self._clutch_capacity_set = None
        self.design_lengths = [item.corner.damper_length_m for item in model.corners]
        self.spring_rates = [
            vehicle.setup.axle(item.corner.axle).spring_rate_n_per_m for item in model.corners
        ]
        self.dampers = [vehicle.damper(item.corner.axle) for item in model.corners]
        self.end_stops = [vehicle.axle(item.corner.axle).end_stops for item in model.corners]
        # coil-over length (m) and extension speed (m/s) of the last step, per corner
        self.coilover_motion = [(c, 0.0) for c in self.design_lengths]
        self._index_bodies()

    # -- inputs --------------------------------------------------------------------
    def set_inputs(self, inputs: DriverInputs, t: float) -> None:
        """Take the driver's inputs from time ``t`` (gear changes start the torque cut)."""
        gear = int(inputs.gear)
        gears = len(self.powertrain.gear_ratios)
        if not 0 <= gear <= gears:
            raise SimulationError(f"driver selected gear {gear} (car has 0-{gears})", t)
        if gear != self.gear and self.gear != 0 and gear != 0:
            self.shift_cut_until = t + self.powertrain.shift_time_s
        self.gear = gear
        self.inputs = inputs

    # -- state ---------------------------------------------------------------------
    def _index_bodies(self) -> None:
        """ODE2 offsets and reference positions of chassis and uprights, driveline offset."""
        mbs = self.mbs
        nodes = [self.model.chassis_node] + [item.upright_node for item in self.model.corners]
        self._bodies = []
        for node in nodes:
            reference = mbs.GetNodeParameter(node, "referenceCoordinates")
            self._bodies.append((mbs.GetNodeODE2Index(node), *map(float, reference[:3])))
        self._drive_index = mbs.GetNodeODE2Index(self.model.drive_node)

    def read_state(self):
        """Position, velocity, rotation (row-major) and angular velocity of chassis and
        uprights (ground frame), and the six driveline speeds, from two bulk reads.

        Euler parameters ``p``: rotation matrix as Exudyn's, angular velocity
        ``omega = 2 G(p) p_dot`` (checked against ``GetNodeOutput`` in the tests).
        """
        data = self.mbs.systemData
        q = data.GetODE2Coordinates().tolist()
        v = data.GetODE2Coordinates_t().tolist()
        state = []
        for i, rx, ry, rz in self._bodies:
            p0, p1, p2, p3 = 1.0 + q[i + 3], q[i + 4], q[i + 5], q[i + 6]
            d0, d1, d2, d3 = v[i + 3], v[i + 4], v[i + 5], v[i + 6]
            rot = (
                p0 * p0 + p1 * p1 - p2 * p2 - p3 * p3,
                2.0 * (p1 * p2 - p0 * p3),
                2.0 * (p1 * p3 + p0 * p2),
                2.0 * (p1 * p2 + p0 * p3),
                p0 * p0 - p1 * p1 + p2 * p2 - p3 * p3,
                2.0 * (p2 * p3 - p0 * p1),
                2.0 * (p1 * p3 - p0 * p2),
                2.0 * (p2 * p3 + p0 * p1),
                p0 * p0 - p1 * p1 - p2 * p2 + p3 * p3,
            )
            omega = (
                2.0 * (-p1 * d0 + p0 * d1 - p3 * d2 + p2 * d3),
                2.0 * (-p2 * d0 + p3 * d1 + p0 * d2 - p1 * d3),
                2.0 * (-p3 * d0 - p2 * d1 + p1 * d2 + p0 * d3),
            )
            state.append(([rx + q[i], ry + q[i + 1], rz + q[i + 2]], v[i : i + 3], rot, omega))
        d = self._drive_index
        return state, v[d : d + 6]

    # -- the step ------------------------------------------------------------------
    def apply(self, t: float, dt: float) -> None:
        """Evaluate the forces at the state of ``t`` and set the controls for the step."""
        self.evaluate(t, dt)
        self.apply_controls(t, dt)

    def evaluate(self, t: float, dt: float) -> None:
        """Tyre and aerodynamic forces from the state at ``t`` (start of a step of ``dt``).

        Raises
        ------
        SimulationError
            On a non-finite state or a wheel that lost the ground.
        """
        mbs = self.mbs
        state, spins = self.read_state()
        chassis = state[0]
        if not all(map(math.isfinite, (*chassis[0], *chassis[1], *spins))):
            raise SimulationError("the state is not finite (the step diverged)", t)
        self.state, self.spins = state, spins
        results = []
        for i, item in enumerate(self.model.corners):
            pos, vel, rot, ang = state[i + 1]
            force, moment, axial, e, n, record = self.wheels[i].evaluate(
                t, dt, pos, vel, rot, ang, self.spin_axes[i], spins[i]
            )
            if self.static:  # parked: only the normal force; parking springs hold in-plane
                fz = record[2]
                force = (fz * n[0], fz * n[1], fz * n[2])
                ox, oy, oz = record[14] - pos[0], record[15] - pos[1], record[16] - pos[2]
                moment = (oy * force[2] - oz * force[1], oz * force[0] - ox * force[2],
                          ox * force[1] - oy * force[0])  # fmt: skip
                axial = 0.0
            # gyroscopic moment of the wheel's spin relative to the upright (the upright's
            # own rotation, wheel inertia included, is in its rigid-body equations)
            wx, wy, wz = ang
            gyro = self.spin_inertia * spins[i]
            brake = self.brake_reaction(i)
            mx = moment[0] - gyro * (wy * e[2] - wz * e[1]) + brake * e[0]
            my = moment[1] - gyro * (wz * e[0] - wx * e[2]) + brake * e[1]
            mz = moment[2] - gyro * (wx * e[1] - wy * e[0]) + brake * e[2]
            damping = self._tyre_linearisation(i, record, n)
            mbs.SetObjectParameter(item.tyre_spring, "offset", pos)
            total = (force[0] + damping[0] * vel[0], force[1] + damping[1] * vel[1],
                     force[2] + damping[2] * vel[2])  # fmt: skip
            mbs.SetLoadParameter(item.upright_force, "loadVector", _to_body(rot, total))
            mbs.SetLoadParameter(item.upright_torque, "loadVector", _to_body(rot, (mx, my, mz)))
            spin_damping = record[17]
            if spin_damping != self._spin_damping[i]:
                self._spin_damping[i] = spin_damping
                mbs.SetObjectParameter(item.spin_damper, "damping", spin_damping)
            mbs.SetLoadParameter(item.spin_load, "load", axial + spin_damping * spins[i])
            self._check_ground(i, t, record)
            results.append((record, e, n))
        self.results = results
        self._aero(chassis)

    def apply_controls(self, t: float, dt: float) -> None:
        """Steering, brakes, driveline, coil-over segments and chassis loads for the step."""
        if not self.static:
            self.brake_level_next = self.brakes.advance(self.inputs.brake, dt)
            self._set_brakes(self.brakes.wheel_torques(self.brake_level_next))
            self._steer()
        if not self.model.lock_suspension:
            self._set_coilovers()
        torque = list(self.aero_torque)
        if not self.static:
            about_y = self._driveline(t, dt, self.spins)
            yc = self.chassis_axes[1]
            gyro = self._rotor_gyroscopic(yc)
            torque = [torque[k] + about_y * yc[k] + gyro[k] for k in range(3)]
        rot = self.state[0][2]
        self.mbs.SetLoadParameter(
            self.model.chassis_force, "loadVector", _to_body(rot, self.aero_force)
        )
        self.mbs.SetLoadParameter(self.model.chassis_torque, "loadVector", _to_body(rot, torque))

    def commit(self, t: float) -> None:
        """The step that ended at ``t`` was accepted: keep slip states and filters."""
        for wheel in self.wheels:
            wheel.commit()
        self.brakes.level = self.brake_level_next
        self.lsd_torque = self._lsd_torque_next

    # -- parts of the step ---------------------------------------------------------
    def _steer(self) -> None:
        """The rack's target travel p theta for the step (the steering element's offset)."""
        wheel = min(max(self.inputs.steering_wheel_rad, -self.wheel_limit), self.wheel_limit)
        rack = min(max(wheel * self.rack_per_rad, -self.rack_limit), self.rack_limit)
        if rack == self.rack or self.model.rack_connector is None:
            return
        self.rack = rack
        self.mbs.SetObjectParameter(self.model.rack_connector, "offset", rack)

    def _tyre_linearisation(self, i, record, n):
        """Set the linear tyre spring along the road normal; return its damping (3)."""
        rho = record[9]
        wheel = self.wheels[i].tyre
        if rho > 0.0:
            k, c = wheel.vertical_stiffness(rho), wheel.vertical_damping
        else:
            k = c = 0.0
        nx2, ny2, nz2 = n[0] * n[0], n[1] * n[1], n[2] * n[2]
        damping = (c * nx2, c * ny2, c * nz2)
        last = self._tyre_spring[i]
        if last is None or last[0] != k or last[2] != n:  # k follows the deflection
            self.mbs.SetObjectParameter(
                self.model.corners[i].tyre_spring, "stiffness", [k * nx2, k * ny2, k * nz2]
            )
        if last is None or last[1] != c or last[2] != n:  # constant on a flat road
            self.mbs.SetObjectParameter(self.model.corners[i].tyre_spring, "damping", list(damping))
        self._tyre_spring[i] = (k, c, n)
        return damping

    def brake_reaction(self, i) -> float:
        """Brake torque of the disc, N m: on the upright about the spin axis (the reaction)
        and the ``brake_torque`` channel (0 with the brake off, without asking Exudyn)."""
        if self._brakes_set[i] <= 0.0:
            return 0.0
        return float(self.mbs.GetObjectOutput(self.model.corners[i].brake, OV.Force))

    def _set_brakes(self, torques) -> None:
        for i, item in enumerate(self.model.corners):
            torque = torques[i]
            if torque != self._brakes_set[i]:
                self._brakes_set[i] = torque
                self.mbs.SetObjectParameter(item.brake, "dynamicFrictionForce", torque)

    def _check_ground(self, i, t, record):
        if self.static:
            return
        if record[2] > 0.0:
            self.airborne[i] = None
            return
        if self.airborne[i] is None:
            self.airborne[i] = t
        limit = self.max_airborne
        lift = -record[9]
        if lift > self.max_lift:
            raise SimulationError(
                f"wheel {CODES[i]} lost the ground: its tyre is {lift * 1e3:.0f} mm clear of "
                f"the road",
                t,
            )
        if limit is not None and t - self.airborne[i] > limit:
            raise SimulationError(
                f"wheel {CODES[i]} lost the ground: airborne since t = {self.airborne[i]:.3f} s",
                t,
            )

    def _set_coilovers(self) -> None:
        """Coil-over element on the four-slope damper segment and end stop it is on."""
        mbs = self.mbs
        for i, item in enumerate(self.model.corners):
            disp = mbs.GetObjectOutput(item.coilover, OV.Displacement).tolist()
            vel = mbs.GetObjectOutput(item.coilover, OV.Velocity).tolist()
            # the length as Exudyn's Distance output computes it, one call fewer per corner
            length = math.sqrt(disp[0] * disp[0] + disp[1] * disp[1] + disp[2] * disp[2])
            speed = (disp[0] * vel[0] + disp[1] * vel[1] + disp[2] * vel[2]) / length
            self.coilover_motion[i] = (length, speed)
            travel = length - self.design_lengths[i]  # extension positive
            stops = self.end_stops[i]
            k_s = self.spring_rates[i]
            offset = -self.model.preloads_n[i]
            stiffness = k_s
            if travel < -stops.bump_clearance_m:
                stiffness += stops.bump_rate_n_per_m
                offset += stops.bump_rate_n_per_m * stops.bump_clearance_m
                stop = -1
            elif travel > stops.rebound_clearance_m:
                stiffness += stops.rebound_rate_n_per_m
                offset -= stops.rebound_rate_n_per_m * stops.rebound_clearance_m
                stop = 1
            else:
                stop = 0
            d = self.dampers[i]
            if speed > d.knee_rebound_m_per_s:
                slope, segment = d.rebound_high, 2
                offset += (d.rebound_low - d.rebound_high) * d.knee_rebound_m_per_s
            elif speed > 0.0:
                slope, segment = d.rebound_low, 1
            elif speed > -d.knee_bump_m_per_s:
                slope, segment = d.bump_low, -1
            else:
                slope, segment = d.bump_high, -2
                offset -= (d.bump_low - d.bump_high) * d.knee_bump_m_per_s
            key = (stop, segment)
            if self._segments[i] != key:
                self._segments[i] = key
                mbs.SetObjectParameter(item.coilover, "stiffness", stiffness)
                mbs.SetObjectParameter(item.coilover, "damping", slope)
                mbs.SetObjectParameter(item.coilover, "force", offset)

    def _aero(self, chassis) -> None:
        """Downforce (with its pitch arm) and drag on the chassis, ground axes."""
        pos, vel, rot, ang = chassis
        xc = (rot[0], rot[3], rot[6])
        yc = (rot[1], rot[4], rot[7])
        zc = (rot[2], rot[5], rot[8])
        self.chassis_axes = (xc, yc, zc)
        if self.static:
            u, drag = self.static_speed, 0.0
        else:
            u = vel[0] * xc[0] + vel[1] * xc[1] + vel[2] * xc[2]
            drag = math.copysign(self.aero.drag_n(u), u)
        lift = self.aero.downforce_n(u)
        self.downforce, self.drag = lift, drag
        self.aero_force = tuple(-drag * xc[k] - lift * zc[k] for k in range(3))
        # about the centre of mass, chassis axes: downforce at x = arm, drag at z = h
        my_c = self.aero_pitch_arm * lift - self.aero_drag_height * drag
        self.aero_torque = (my_c * yc[0], my_c * yc[1], my_c * yc[2])

    def _driveline(self, t, dt, spins) -> float:
        """Set engine torque, clutch, gear ratio, losses and LSD; return the driveline's
        reaction on the chassis about its y axis (wheel drive and crank acceleration)."""
        mbs, model, inputs = self.mbs, self.model, self.inputs
        crank = spins[CRANK]
        cut = t < self.shift_cut_until
        engine_torque = self.engine.torque_nm(crank, inputs.throttle, cut)
        self.engine_torque = engine_torque
        mbs.SetLoadParameter(model.crank_load, "load", engine_torque)
        ratio = gear_ratio(self.powertrain, self.gear)
        if ratio != self._last_gear_ratio:
            self._last_gear_ratio = ratio
            mbs.SetObjectParameter(model.clutch, "factor1", ratio)
        capacity = clutch_capacity_nm(self.powertrain, inputs.clutch, self.gear)
        if capacity != self._clutch_capacity_set:  # constant while the pedal is
            self._clutch_capacity_set = capacity
            mbs.SetObjectParameter(model.clutch, "dynamicFrictionForce", capacity)
        clutch_force = mbs.GetObjectOutput(model.clutch, OV.Force)
        self.clutch_torque = -clutch_force  # torque from the clutch on the crank, N m
        t_carrier = -clutch_force * ratio
        loss = driveline_loss_nm(t_carrier, self.powertrain.driveline_efficiency)
        mbs.SetLoadParameter(model.carrier_load, "load", -loss)
        t_carrier -= loss  # into the differential
        if model.lsd is not None:
            # the clutch packs follow the input torque with a lag (ramp and pack build-up);
            # without it the explicit capacity update rings with the engine inertia
            blend = math.exp(-dt / LSD_SENSING_TIME_CONSTANT_S) if dt > 0.0 else 1.0
            self._lsd_torque_next = t_carrier + (self.lsd_torque - t_carrier) * blend
            capacity = self.differential.capacity_nm(self._lsd_torque_next, FLOAT)
            mbs.SetObjectParameter(model.lsd, "dynamicFrictionForce", capacity)
            self.lsd_force = mbs.GetObjectOutput(model.lsd, OV.Force)
        elif model.spool is not None:  # the lock's reaction: the split the tyres demand
            self.lsd_force = mbs.GetObjectOutput(model.spool, OV.Force)
        else:
            self.lsd_force = 0.0
        self.t_carrier = t_carrier
        return -t_carrier + crank_reaction_nm(engine_torque, self.clutch_torque)

    def _rotor_gyroscopic(self, spin_axis) -> tuple[float, float, float]:
        """Gyroscopic moment of the crank and carrier spinning about the chassis y axis."""
        spins = self.spins
        momentum = self.crank_inertia * spins[CRANK] + DRIVELINE_INERTIA_KG_M2 * spins[CARRIER]
        return rotor_gyroscopic_moment_nm(self.state[0][3], spin_axis, momentum)


__all__ = ["ModelRuntime"]
