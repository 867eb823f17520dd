"""The FSAE test procedures (methods.md section 2) as data: parameters and mini-event lists.

Each procedure is a frozen dataclass holding the procedure's numbers (defaults from
methods.md) with an ``event(vehicle)`` method that returns the declarative
:class:`~fsae_mbs.drivers.Event`; the vehicle supplies only what belongs to the car
(launch and shift speeds, gear count). ``quick()`` gives a shorter variant for tests.
Ground frame ISO 8855 (x forward at the start, y left); SI inside, units in field names.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from fsae_mbs.drivers import (
    HOLD,
    Constant,
    EndCondition,
    Event,
    LeftPathAbort,
    Machine,
    MiniEvent,
    Path,
    Road,
    Segment,
    SpinAbort,
    Step,
    WheelLiftAbort,
    time_over,
)
from fsae_mbs.units import KPH
from fsae_mbs.vehicle.vehicle import FSAE_ROAD_FRICTION

#: The FSAE events' road, every layer's default (docs/procedures.md, Road friction of the events)
ROAD_FRICTION = FSAE_ROAD_FRICTION


def road_friction(procedure, vehicle=None) -> float:
    """The road friction a procedure runs on: its own value, else the vehicle's road (a
    stand-in vehicle without one, such as a test plant's, runs on the FSAE road)."""
    if procedure.road_friction is not None:
        return procedure.road_friction
    return getattr(vehicle, "road_friction", ROAD_FRICTION)


@dataclass(frozen=True)
class TiltTest:
    """Car at rest on a platform tilting about its x axis (methods.md: 1 deg/s to 60 deg).

    The platform tilts so that the car's left side rises (the left wheels are uphill).
    """

    rate_deg_per_s: float = 1.0
    max_angle_deg: float = 60.0
    settle_s: float = 0.5  #: at rest on the level platform before it starts to tilt (the
    #: model's start from its static solution rings for about 0.2 s)
    min_normal_force_n: float = 0.0  #: pass if every tyre's load stays above this
    road_friction: float | None = None  #: None: the vehicle's road

    def quick(self) -> TiltTest:
        return dataclasses.replace(self, rate_deg_per_s=5.0)

    @property
    def duration_s(self) -> float:
        return self.settle_s + self.max_angle_deg / self.rate_deg_per_s

    def event(self, vehicle=None) -> Event:
        road = Road(
            "tilt",
            friction_scale=road_friction(self, vehicle),
            parameters={
                "rate_rad_per_s": math.radians(self.rate_deg_per_s),
                "max_angle_rad": math.radians(self.max_angle_deg),
                "start_time_s": self.settle_s,
            },
        )
        hold = MiniEvent(
            "tilt",
            (time_over(self.duration_s),),
            steering=Constant(0.0),
            throttle=Constant(0.0),
            brake=Constant(1.0),
            clutch=Constant(1.0),
            gear=Constant(0),
            max_duration_s=self.duration_s + 1.0,
        )
        return Event(
            "tilt", (hold,), aborts=(WheelLiftAbort(self.min_normal_force_n),), road=road,
            initial_gear=0, description="tilt table: normal forces against platform angle",
        )  # fmt: skip


def _standing_start(
    procedure: BrakeTest | AccelerationEvent,
    vehicle,
    name: str,
    until: EndCondition,
    max_duration_s: float,
) -> list[MiniEvent]:
    """The standing start of the brake and acceleration tests (methods.md): 'clutch' (throttle
    up, clutch open, to the launch speed), 'release' of the clutch, then mini-event ``name``
    (throttle stepped to full, clutch engaged, first gear) ``until`` its condition holds, for
    at most ``max_duration_s``.

    ``procedure`` gives the launch settings; its ``launch_speed_rpm`` None takes the car's.
    """
    launch_rpm = procedure.launch_speed_rpm or vehicle.powertrain.launch_speed_rpm
    release_s = procedure.release_s
    clutch = MiniEvent(
        "clutch",
        (EndCondition("engine_speed_rpm", ">", launch_rpm),),
        steering=Constant(0.0),
        throttle=Step(1.0, procedure.clutch_throttle_step_s),
        brake=Constant(0.0),
        clutch=Constant(1.0),
        gear=Constant(1),
        max_duration_s=10.0,
    )
    release = MiniEvent(
        "release", (time_over(release_s),), clutch=Step(0.0, release_s), max_duration_s=1.0
    )
    accelerate = MiniEvent(
        name,
        (until,),
        throttle=Step(1.0, procedure.throttle_step_s, relative=False),
        clutch=Constant(0.0),
        max_duration_s=max_duration_s,
    )
    return [clutch, release, accelerate]


@dataclass(frozen=True)
class BrakeTest:
    """95 m straight at road friction 0.75: launch, first-gear run to 65.7 km/h, full stop.

    ``launch_speed_rpm`` None takes the car's ``powertrain.launch_speed_rpm``.
    """

    length_m: float = 95.0
    road_friction: float | None = None  #: None: the vehicle's road
    launch_speed_rpm: float | None = None
    clutch_throttle_step_s: float = 3.0
    release_s: float = 0.1
    throttle_step_s: float = 0.5
    brake_speed_kph: float = 65.7
    throttle_off_s: float = 0.5
    brake_delay_s: float = 0.5
    brake_step_s: float = 0.2
    clutch_in_s: float = 0.5
    stop_speed_kph: float = 0.36
    #: quick variant: start the braking mini-event at ``brake_speed_kph`` (no launch run)
    rolling_start: bool = False

    def quick(self) -> BrakeTest:
        return dataclasses.replace(self, rolling_start=True)

    def event(self, vehicle) -> Event:
        braking = MiniEvent(
            "braking",
            (EndCondition("speed_kph", "<", self.stop_speed_kph),),
            steering=Constant(0.0),
            throttle=Step(0.0, self.throttle_off_s),
            brake=Step(1.0, self.brake_step_s, start_s=self.brake_delay_s),
            clutch=Step(1.0, self.clutch_in_s),
            gear=HOLD,
            max_duration_s=15.0,
        )
        if self.rolling_start:
            minis, speed = [braking], self.brake_speed_kph * KPH
        else:
            to_speed = EndCondition("speed_kph", ">", self.brake_speed_kph)
            start = _standing_start(self, vehicle, "acceleration", to_speed, 20.0)
            minis, speed = [*start, braking], 0.0
        return Event(
            "brake", tuple(minis), aborts=(SpinAbort(), LeftPathAbort(3.0)),
            path=Path([0.0, self.length_m + 50.0], [0.0, 0.0], [0.0, 0.0], name="brake straight"),
            initial_speed_m_per_s=speed, initial_gear=1,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description="brake test: all four wheels lock before the stop",
        )  # fmt: skip


@dataclass(frozen=True)
class AccelerationEvent:
    """75 m from rest, same road as the brake test, automatic up-shifts, steering at zero.

    Timed from a photocell ``photocell_m`` after the start line to the finish line.
    """

    length_m: float = 75.0
    photocell_m: float = 0.3
    road_friction: float | None = None  #: None: the vehicle's road
    launch_speed_rpm: float | None = None
    clutch_throttle_step_s: float = 3.0
    release_s: float = 0.1
    throttle_step_s: float = 0.5
    first_gear_end_rpm: float = 4000.0

    def quick(self) -> AccelerationEvent:
        return self

    def event(self, vehicle) -> Event:
        first_gear_end = EndCondition("engine_speed_rpm", ">", self.first_gear_end_rpm)
        start = _standing_start(self, vehicle, "first gear", first_gear_end, 10.0)
        full = MiniEvent(
            "full acceleration",
            (EndCondition("distance_m", ">", self.length_m),),
            steering=Constant(0.0),
            throttle=Constant(1.0),
            clutch=Machine(),
            gear=Machine(),
            max_duration_s=30.0,
        )
        return Event(
            "acceleration", (*start, full), aborts=(SpinAbort(), LeftPathAbort(3.0)),
            road=Road(friction_scale=road_friction(self, vehicle)),
            description="acceleration: 75 m from a standing start",
        )  # fmt: skip


@dataclass(frozen=True)
class Skidpad:
    """Figure of eight (FSAE rules geometry) with straights before and after.

    The driving line runs along the middle of the lane: radius = inner diameter / 2 + lane
    width / 2. From the start the car drives ``straight_m``, ``laps_per_circle`` laps of
    the right circle (clockwise), as many of the left one, and ``straight_m`` out.
    """

    inner_diameter_m: float = 15.25
    lane_width_m: float = 3.0
    centre_distance_m: float = 18.25
    straight_m: float = 50.0
    laps_per_circle: int = 1
    end_distance_m: float = 210.0  #: beyond the start
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None  #: None: the lowest gear that keeps the engine below its shift speed
    max_offset_m: float | None = None  #: loss of tracking; None: half the lane width
    #: loss of tracking too: steering-wheel spread (std) over the steady part of circle 1
    max_steering_std_deg: float = 5.0
    #: loss of tracking: the steering wound past this fraction of full lock anywhere
    max_steering_fraction: float = 0.95
    #: roll-over: a wheel off the ground this long
    max_lift_s: float = 0.3
    # limit-speed search
    search_start_kph: float | None = None  #: None: a friction-circle estimate
    search_step_kph: float = 4.0
    search_tolerance_kph: float = 0.5
    search_max_runs: int = 12

    def quick(self) -> Skidpad:
        return dataclasses.replace(
            self, straight_m=15.0, end_distance_m=15.0 + 2.0 * math.pi * self.radius_m + 10.0,
            search_step_kph=4.0, search_tolerance_kph=1.5, search_max_runs=7,
        )  # fmt: skip

    @property
    def radius_m(self) -> float:
        """Radius of the driving line, m."""
        return 0.5 * self.inner_diameter_m + 0.5 * self.lane_width_m

    @property
    def circle_length_m(self) -> float:
        return 2.0 * math.pi * self.radius_m

    def path(self) -> Path:
        """The driving line: straight, right circle(s), left circle(s), straight."""
        turn = 2.0 * math.pi * self.laps_per_circle
        segments = [
            Segment.straight(self.straight_m),
            Segment.arc(-self.radius_m, turn),
            Segment.arc(self.radius_m, turn),
            Segment.straight(self.straight_m),
        ]
        return Path.from_segments(segments, name="skidpad")

    @property
    def timing_line_x_m(self) -> float:
        """x of the timing line (through the circles' common tangent point), m."""
        return self.straight_m

    def event(self, vehicle, entry_speed_m_per_s: float) -> Event:
        gear = self.gear or select_gear(vehicle.powertrain, entry_speed_m_per_s)
        drive = MiniEvent(
            "skidpad",
            (EndCondition("distance_m", ">", self.end_distance_m),),
            steering=Machine(),
            throttle=Machine(entry_speed_m_per_s),
            brake=Machine(entry_speed_m_per_s),
            clutch=Constant(0.0),
            gear=Constant(gear),
            max_duration_s=self.end_distance_m / max(entry_speed_m_per_s, 1.0) * 3.0 + 5.0,
        )
        offset = self.max_offset_m if self.max_offset_m is not None else 0.5 * self.lane_width_m
        aborts = (SpinAbort(), LeftPathAbort(offset), WheelLiftAbort(hold_s=self.max_lift_s))
        return Event(
            "skidpad", (drive,), aborts=aborts, path=self.path(),
            initial_speed_m_per_s=entry_speed_m_per_s, initial_gear=gear,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"skidpad at {entry_speed_m_per_s / KPH:.1f} km/h entry",
        )  # fmt: skip


@dataclass(frozen=True)
class AckermannTest:
    """Constant radius 50 m at about 4 km/h: slip angles vanish, front steer = l / R.

    4 km/h is below the engine's idle speed in any gear: the speed is held by slipping the
    clutch in first gear (the idle governor drives), braking only to slow down, so that
    no brake fights the engine (that would put slip on the tyres).
    """

    radius_m: float = 50.0
    speed_kph: float = 4.0
    road_friction: float | None = None  #: None: the vehicle's road
    steady_window_s: float = 3.0
    steady_tolerance_deg: float = 0.03  #: steering-wheel spread over the window
    min_time_s: float = 15.0
    max_time_s: float = 40.0

    def quick(self) -> AckermannTest:
        return dataclasses.replace(self, steady_window_s=2.0, steady_tolerance_deg=0.05,
                                   min_time_s=10.0)  # fmt: skip

    def path(self) -> Path:
        lead_in = 1.0
        arc = self.speed_kph * KPH * self.max_time_s + 10.0
        segments = [Segment.straight(lead_in), Segment.arc(self.radius_m, arc / self.radius_m)]
        return Path.from_segments(segments, spacing_m=0.05, name="ackermann circle")

    def event(self, vehicle=None) -> Event:
        speed = self.speed_kph * KPH
        steady = EndCondition(
            "steering_wheel_deg", "steady", tolerance=self.steady_tolerance_deg,
            hold_s=self.steady_window_s, group="steady",
        )  # fmt: skip
        settled = EndCondition("time_s", ">", self.min_time_s, group="steady")
        drive = MiniEvent(
            "constant radius", (steady, settled), steering=Machine(), throttle=Constant(0.0),
            brake=Machine(speed), clutch=Machine(speed), gear=Constant(1),
            max_duration_s=self.max_time_s,
        )  # fmt: skip
        return Event(
            "ackermann", (drive,), aborts=(LeftPathAbort(2.0),), path=self.path(),
            initial_speed_m_per_s=speed, initial_gear=1,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"steering ratio on R = {self.radius_m:g} m at {self.speed_kph:g} km/h",
        )  # fmt: skip


@dataclass(frozen=True)
class StepSteerSeries:
    """Constant speed 50 km/h, ten steering-wheel steps of 4 deg, each held until steady."""

    speed_kph: float = 50.0
    step_deg: float = 4.0
    steps: int = 10
    step_time_s: float = 0.2  #: duration of each steering transition
    steady_window_s: float = 1.0
    steady_tolerance_deg_per_s: float = 0.3  #: yaw-rate spread over the window
    min_time_s: float = 2.0
    max_time_s: float = 8.0
    lead_in_s: float = 1.0  #: straight running at speed before the first step
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None
    max_side_slip_deg: float = 15.0  #: the car has left the linear range for good: stop

    def quick(self) -> StepSteerSeries:
        return dataclasses.replace(self, steps=5, steady_window_s=0.6, min_time_s=1.2,
                                   lead_in_s=0.5)  # fmt: skip

    def event(self, vehicle) -> Event:
        speed = self.speed_kph * KPH
        gear = self.gear or select_gear(vehicle.powertrain, speed)
        common = dict(throttle=Machine(speed), brake=Machine(speed), clutch=Constant(0.0),
                      gear=Constant(gear))  # fmt: skip
        minis = [
            MiniEvent("straight", (time_over(self.lead_in_s),), steering=Constant(0.0), **common)
        ]
        for index in range(1, self.steps + 1):
            steady = EndCondition(
                "yaw_rate_deg_per_s", "steady", tolerance=self.steady_tolerance_deg_per_s,
                hold_s=self.steady_window_s, group="steady",
            )  # fmt: skip
            settled = EndCondition("time_s", ">", self.min_time_s, group="steady")
            minis.append(
                MiniEvent(
                    f"step {index}",
                    (steady, settled, time_over(self.max_time_s)),
                    steering=Step(math.radians(self.step_deg), self.step_time_s, relative=True),
                    **common,
                    max_duration_s=self.max_time_s + 1.0,
                )  # fmt: skip
            )
        return Event(
            "step-steer", tuple(minis), aborts=(SpinAbort(self.max_side_slip_deg),),
            initial_speed_m_per_s=speed, initial_gear=gear,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"{self.steps} steering steps of {self.step_deg:g} deg at "
            f"{self.speed_kph:g} km/h",
        )  # fmt: skip


def select_gear(powertrain, speed_m_per_s: float, wheel_radius_m: float = 0.2325,
                max_fraction: float = 0.8) -> int:  # fmt: skip
    """Lowest gear whose engine speed at ``speed_m_per_s`` stays below ``max_fraction`` of
    the up-shift speed (a responsive gear with margin), else top gear.

    ``wheel_radius_m`` default: the reference car's loaded radius (car.md, 232.45 mm).
    """
    wheel = speed_m_per_s / wheel_radius_m
    for gear in range(1, len(powertrain.gear_ratios) + 1):
        rpm = wheel * powertrain.overall_ratio(gear) * 30.0 / math.pi
        if rpm <= max_fraction * powertrain.upshift_speed_rpm:
            return gear
    return len(powertrain.gear_ratios)


#: Every event of the package by CLI name, with its default procedure.
PROCEDURES = {
    "tilt": TiltTest(),
    "brake": BrakeTest(),
    "acceleration": AccelerationEvent(),
    "skidpad": Skidpad(),
    "ackermann": AckermannTest(),
    "step-steer": StepSteerSeries(),
}
