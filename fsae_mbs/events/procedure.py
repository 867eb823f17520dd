"""What the FSAE procedures share: their road, the standing start and the choice of gear.

Each event's procedure (a frozen dataclass with the procedure's numbers and an
``event(vehicle)`` method returning the declarative :class:`~fsae_mbs.drivers.Event`)
lives in that event's module; the vehicle supplies only what belongs to the car (launch
and shift speeds, gear count). Ground frame ISO 8855 (x forward at the start, y left);
SI inside, units in field names.
"""

from __future__ import annotations

import math

from fsae_mbs.drivers import Constant, EndCondition, MiniEvent, Step, time_over
from fsae_mbs.vehicle.vehicle import FSAE_ROAD_FRICTION

#: The FSAE events' road, every layer's default (docs/procedures.md, Road friction of the events)
ROAD_FRICTION = FSAE_ROAD_FRICTION


def road_friction(procedure, vehicle=None) -> float:
    """The road friction a procedure runs on: its own value, else the vehicle's road (a
    stand-in vehicle without one, such as a test plant's, runs on the FSAE road)."""
    if procedure.road_friction is not None:
        return procedure.road_friction
    return getattr(vehicle, "road_friction", ROAD_FRICTION)


def standing_start(
    procedure, vehicle, name: str, until: EndCondition, max_duration_s: float
) -> list[MiniEvent]:
    """The standing start of the brake and acceleration tests (docs/procedures.md, Standing
    start): 'clutch' (throttle up, clutch open, to the launch speed), 'release' of the
    clutch, then mini-event ``name`` (throttle stepped to full, clutch engaged, first gear)
    ``until`` its condition holds, for at most ``max_duration_s``.

    ``procedure`` gives the launch settings (``launch_speed_rpm``, ``release_s``,
    ``clutch_throttle_step_s``, ``throttle_step_s``); its ``launch_speed_rpm`` None takes
    the car's.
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


def select_gear(powertrain, speed_m_per_s: float, wheel_radius_m: float = 0.2325,
                max_fraction: float = 0.8) -> int:  # fmt: skip
    """Lowest gear whose engine speed at ``speed_m_per_s`` stays below ``max_fraction`` of
    the up-shift speed (a responsive gear with margin), else top gear.

    ``wheel_radius_m`` default: the reference car's loaded radius, 232.45 mm.
    """
    wheel = speed_m_per_s / wheel_radius_m
    for gear in range(1, len(powertrain.gear_ratios) + 1):
        rpm = wheel * powertrain.overall_ratio(gear) * 30.0 / math.pi
        if rpm <= max_fraction * powertrain.upshift_speed_rpm:
            return gear
    return len(powertrain.gear_ratios)
