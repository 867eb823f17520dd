"""The multibody model's result channels: their names, and their values at an instant.

Frame: ground frame (ISO 8855 axes, z up, origin under the start position of the centre
of mass); chassis-axis quantities say so. SI units inside; channel names carry units.

:class:`ChannelRecorder` reads the state and forces the :class:`~fsae_mbs.mbs.runtime.
ModelRuntime` evaluated last (the start of a step) and turns them into one row of
:data:`CHANNELS`, so that what is recorded is exactly what acted. It also keeps what is
integrated along the run for the driver: the path length travelled and the unwrapped yaw.
"""

from __future__ import annotations

import math

from fsae_mbs.mbs._exudyn import exu
from fsae_mbs.mbs.builder import CRANK, SPIN_RL, Model
from fsae_mbs.mbs.steering import steering_wheel_torque_nm
from fsae_mbs.units import RPM

OV = exu.OutputVariableType
_ACC = OV.Acceleration
_DEG = 180.0 / math.pi
CODES = ("fl", "fr", "rl", "rr")
AXLE_NAMES = ("front", "rear")


def channel_names() -> list[str]:
    """Every result channel, in the order of :meth:`ChannelRecorder.values`.

    Definitions (ground frame ISO 8855; "chassis axes" turn with the chassis):

    - ``chassis_x/y/z_m``: centre of mass; ``chassis_v*`` and ``chassis_a*``: its velocity
      and (kinematic, gravity-free) acceleration in chassis axes; ``speed_m_per_s``:
      horizontal speed; ``distance_m``: path length travelled;
    - ``chassis_roll/pitch/yaw_deg``: z-y-x (yaw, pitch, roll) angles of the chassis axes;
      roll positive right side down, pitch positive nose down, yaw positive left
      (unwrapped); rates in chassis axes; ``side_slip_deg = atan2(vy, vx)``;
    - ``ride_height_front/rear_mm``: the ``ride_height`` hardpoints above the road (along
      its normal), mean of left and right;
    - per wheel ``fx, fy, fz, mz``: tyre forces and aligning moment at the contact point
      in its ISO-W axes (``fz`` the normal load); ``slip_ratio``, ``slip_angle``: the
      transient slips fed to PAC2002 (ISO signs); ``camber``: to the road, + top outboard;
      ``toe``: to the chassis, + toe-in; ``steer``: road-wheel angle to the chassis,
      + left; ``spin``: relative to the upright, + rolling forward; ``wheel_travel``:
      wheel centre along chassis z from design, + bump; ``tyre_deflection``: radial;
    - per corner ``spring_travel`` (+ compression from design), ``spring_force`` (coil
      spring with preload, + compression), ``damper_velocity`` (+ extension),
      ``damper_force`` (four-slope curve, + resisting extension), ``end_stop_force``
      (+ bump stop, - rebound stop), ``brake_torque`` (+ resisting forward spin),
      ``drive_torque`` (driveline torque on the wheel, + driving);
    - ``arb_torque_*_nm``: torque in the anti-roll torsion bar, ``arb_twist_*_deg`` its
      twist; ``rack_travel_mm``: the rack's travel on the chassis, + towards the left (a
      compliant steering gives way from p x steering-wheel angle); ``engine_torque_nm``:
      net engine torque on the crank (before the driveline's losses);
      ``clutch_torque_nm``: torque the clutch passes from crank to gearbox (+ when the
      engine drives); ``throttle``, ``brake``, ``clutch``,
      ``gear``, ``steering_wheel_deg``: the driver's inputs; ``steering_wheel_torque_nm``:
      the torque the driver holds against the tie-rod forces (+ steering left), from the
      steering element's force on the rack.
    """
    names = [
        "time_s",
        "chassis_x_m", "chassis_y_m", "chassis_z_m",
        "chassis_vx_m_per_s", "chassis_vy_m_per_s", "chassis_vz_m_per_s", "speed_m_per_s",
        "chassis_ax_m_per_s2", "chassis_ay_m_per_s2", "chassis_az_m_per_s2",
        "chassis_roll_deg", "chassis_pitch_deg", "chassis_yaw_deg",
        "chassis_roll_rate_deg_per_s", "chassis_pitch_rate_deg_per_s", "yaw_rate_deg_per_s",
        "side_slip_deg", "distance_m",
        "ride_height_front_mm", "ride_height_rear_mm",
        "downforce_n", "drag_n",
    ]  # fmt: skip
    for code in CODES:
        names += [
            f"fx_{code}_n", f"fy_{code}_n", f"fz_{code}_n", f"mz_{code}_nm",
            f"slip_ratio_{code}", f"slip_angle_{code}_deg", f"camber_{code}_deg",
            f"toe_{code}_deg", f"steer_{code}_deg", f"spin_{code}_rad_per_s",
            f"wheel_travel_{code}_mm", f"tyre_deflection_{code}_mm",
            f"spring_travel_{code}_mm", f"spring_force_{code}_n",
            f"damper_velocity_{code}_m_per_s", f"damper_force_{code}_n",
            f"end_stop_force_{code}_n", f"brake_torque_{code}_nm", f"drive_torque_{code}_nm",
        ]  # fmt: skip
    names += [
        "arb_torque_front_nm", "arb_torque_rear_nm", "arb_twist_front_deg", "arb_twist_rear_deg",
        "steering_wheel_deg", "steering_wheel_torque_nm", "rack_travel_mm",
        "engine_speed_rpm", "engine_torque_nm", "clutch_torque_nm", "gear",
        "throttle", "brake", "clutch",
    ]  # fmt: skip
    return names


CHANNELS = tuple(channel_names())


def four_slope_force(damper, v: float) -> float:
    """Scalar four-slope damper force (docs/procedures.md), N, rebound (extension) positive."""
    v0r, v0b = damper.knee_rebound_m_per_s, -damper.knee_bump_m_per_s
    if v > v0r:
        return damper.rebound_high * (v - v0r) + damper.rebound_low * v0r
    if v > 0.0:
        return damper.rebound_low * v
    if v > v0b:
        return damper.bump_low * v
    return damper.bump_high * (v - v0b) + damper.bump_low * v0b


def end_stop_force(stops, extension: float) -> float:
    """Force of the bump (compression, > 0) or rebound (< 0) stop at ``extension`` (m), N."""
    if extension < -stops.bump_clearance_m:
        return -stops.bump_rate_n_per_m * (extension + stops.bump_clearance_m)
    if extension > stops.rebound_clearance_m:
        return -stops.rebound_rate_n_per_m * (extension - stops.rebound_clearance_m)
    return 0.0


class ChannelRecorder:
    """The result channels of one :class:`Model`, from its runtime's last evaluated state.

    Parameters
    ----------
    model : Model

    Attributes
    ----------
    distance : float
        Path length of the centre of mass travelled (over the accepted steps), m.
    """

    def __init__(self, model: Model):
        self.model = model
        self.mbs = model.mbs
        chassis = model.masses.chassis
        # plain floats for the per-step math (numpy scalars are ~10x slower there)
        self.ride_height_points = [
            tuple(map(float, item.ride_height_local)) for item in model.corners
        ]
        self.design_wheel_z = [
            float(item.corner.wheel_center[2] - chassis.centre_m[2]) for item in model.corners
        ]
        self.rack_per_rad = model.vehicle.steering.rack_travel_per_steering_wheel_m_per_rad
        self.distance = 0.0
        self.yaw_unwrapped = 0.0
        self.last_yaw = 0.0
        self._motion = (None, None)

    # -- chassis motion ------------------------------------------------------------
    def chassis_motion(self, state):
        """Chassis kinematics of a runtime ``state`` (for the driver and the channels;
        computed once per state): position, velocity, acceleration and angular velocity
        in chassis axes, and the (roll, pitch, yaw) angles."""
        if self._motion[0] is state:
            return self._motion[1]
        pos, vel, rot, ang = state[0]
        xc = (rot[0], rot[3], rot[6])
        yc = (rot[1], rot[4], rot[7])
        zc = (rot[2], rot[5], rot[8])
        acc = self.mbs.GetNodeOutput(self.model.chassis_node, _ACC).tolist()
        vx = vel[0] * xc[0] + vel[1] * xc[1] + vel[2] * xc[2]
        vy = vel[0] * yc[0] + vel[1] * yc[1] + vel[2] * yc[2]
        vz = vel[0] * zc[0] + vel[1] * zc[1] + vel[2] * zc[2]
        ax = acc[0] * xc[0] + acc[1] * xc[1] + acc[2] * xc[2]
        ay = acc[0] * yc[0] + acc[1] * yc[1] + acc[2] * yc[2]
        az = acc[0] * zc[0] + acc[1] * zc[1] + acc[2] * zc[2]
        yaw = math.atan2(rot[3], rot[0])
        pitch = -math.asin(max(-1.0, min(1.0, rot[6])))
        roll = math.atan2(rot[7], rot[8])
        wx = ang[0] * xc[0] + ang[1] * xc[1] + ang[2] * xc[2]
        wy = ang[0] * yc[0] + ang[1] * yc[1] + ang[2] * yc[2]
        wz = ang[0] * zc[0] + ang[1] * zc[1] + ang[2] * zc[2]
        motion = pos, (vx, vy, vz), (ax, ay, az), (roll, pitch, yaw), (wx, wy, wz)
        self._motion = (state, motion)
        return motion

    def advance_distance(self, state, dt: float) -> None:
        """Integrate the path length of the centre of mass over the accepted step of
        ``dt`` (s) that started at ``state``."""
        vel = state[0][1]
        self.distance += math.hypot(vel[0], vel[1]) * dt

    def unwrapped_yaw(self, yaw: float) -> float:
        """``yaw`` (rad) continued through +-pi from the last one asked for, rad."""
        delta = (yaw - self.last_yaw + math.pi) % (2.0 * math.pi) - math.pi
        self.last_yaw = yaw
        self.yaw_unwrapped += delta
        return self.yaw_unwrapped

    # -- one row -------------------------------------------------------------------
    def values(self, runtime, t: float) -> list[float]:
        """Every channel of :data:`CHANNELS` at the state ``runtime`` evaluated last
        (a :class:`~fsae_mbs.mbs.runtime.ModelRuntime`), time ``t`` (s)."""
        mbs, model = self.mbs, self.model
        state = runtime.state
        pos, v, a, angles, w = self.chassis_motion(state)
        roll, pitch, yaw = angles
        rot = state[0][2]
        speed = math.hypot(v[0], v[1])
        side_slip = math.atan2(v[1], v[0]) if speed > 0.5 else 0.0
        ride = self._ride_heights(state, t)
        values = [
            t, pos[0], pos[1], pos[2], v[0], v[1], v[2], speed, a[0], a[1], a[2],
            roll * _DEG, pitch * _DEG, yaw * _DEG,
            w[0] * _DEG, w[1] * _DEG, w[2] * _DEG, side_slip * _DEG, self.distance,
            ride[0] * 1e3, ride[1] * 1e3, runtime.downforce, runtime.drag,
        ]  # fmt: skip
        cpos = state[0][0]
        for i, item in enumerate(model.corners):
            record, e, n = runtime.results[i]
            fx, fy, fz, mx, my, mz, kappa, alpha, gamma = record[:9]
            side = item.corner.side
            camber = -gamma if side == "left" else gamma
            side_sign = 1.0 if side == "left" else -1.0
            # spin axis in chassis axes -> steer and toe relative to the chassis
            ex_c = e[0] * rot[0] + e[1] * rot[3] + e[2] * rot[6]
            ey_c = e[0] * rot[1] + e[1] * rot[4] + e[2] * rot[7]
            steer = math.atan2(-ex_c, ey_c)
            toe = -side_sign * steer
            # wheel travel: wheel centre along chassis z relative to design
            upos = state[i + 1][0]
            rel = (upos[0] - cpos[0], upos[1] - cpos[1], upos[2] - cpos[2])
            z_local = rel[0] * rot[2] + rel[1] * rot[5] + rel[2] * rot[8]
            design_z = self.design_wheel_z[i]
            length, damper_speed = runtime.coilover_motion[i]
            spring_travel = runtime.design_lengths[i] - length  # compression positive
            spring_force = model.preloads_n[i] + runtime.spring_rates[i] * spring_travel
            damper_force = four_slope_force(runtime.dampers[i], damper_speed)
            stop_force = end_stop_force(runtime.end_stops[i], -spring_travel)
            brake = runtime.brake_reaction(i)
            drive = _drive_torque(runtime, i)
            values += [
                fx, fy, fz, mz, kappa, alpha * _DEG, camber * _DEG, toe * _DEG, steer * _DEG,
                record[13], (z_local - design_z) * 1e3, record[9] * 1e3,
                spring_travel * 1e3, spring_force, damper_speed, damper_force, stop_force,
                brake, drive,
            ]  # fmt: skip
        twists = []
        for axle in AXLE_NAMES:  # bar twist (r/h)(theta_l + theta_r)/2 and its torque
            arb = model.arb[axle]
            rocker_sum = -mbs.GetObjectOutput(arb["object"], OV.Displacement)
            twists.append(0.5 * arb["lever_ratio"] * rocker_sum)
        values += [model.arb[a]["bar_rate"] * tw for a, tw in zip(AXLE_NAMES, twists, strict=True)]
        values += [tw * _DEG for tw in twists]
        inputs = runtime.inputs
        crank = runtime.spins[CRANK]
        rack_travel, rack_force = self._rack_output()
        wheel_torque = steering_wheel_torque_nm(rack_force, self.rack_per_rad)
        values += [
            inputs.steering_wheel_rad * _DEG, wheel_torque, rack_travel * 1e3, crank / RPM,
            runtime.engine_torque, runtime.clutch_torque,
            float(runtime.gear), inputs.throttle, inputs.brake, inputs.clutch,
        ]  # fmt: skip
        return values

    def _rack_output(self) -> tuple[float, float]:
        """Rack travel, m, and the steering element's force on it, N (0, 0 without a rack)."""
        connector = self.model.rack_connector
        if connector is None:
            return 0.0, 0.0
        travel = self.mbs.GetObjectOutput(connector, OV.Displacement)
        return float(travel), float(self.mbs.GetObjectOutput(connector, OV.Force))

    def _ride_heights(self, state, t):
        """Height of the ride-height hardpoints above the road, per axle (mean L/R), m."""
        pos, _, rot, _ = state[0]
        heights = [0.0, 0.0]
        for i, item in enumerate(self.model.corners):
            lx, ly, lz = self.ride_height_points[i]
            x = pos[0] + rot[0] * lx + rot[1] * ly + rot[2] * lz
            y = pos[1] + rot[3] * lx + rot[4] * ly + rot[5] * lz
            z = pos[2] + rot[6] * lx + rot[7] * ly + rot[8] * lz
            zr, nx, ny, nz = self.model.road.surface(x, y, t)
            h = (z - zr) * nz
            heights[0 if item.corner.axle == "front" else 1] += 0.5 * h
        return heights


def _drive_torque(runtime, i) -> float:
    """Driveline torque on wheel ``i`` (rear wheels; + driving), N m: half the carrier's
    torque, plus or minus the limited-slip differential's locking torque."""
    if i < 2 or runtime.static:
        return 0.0
    left, right = runtime.differential.wheel_torques_nm(runtime.t_carrier, runtime.lsd_force)
    return left if i == SPIN_RL else right


__all__ = ["CHANNELS", "CODES", "ChannelRecorder", "channel_names", "four_slope_force"]
