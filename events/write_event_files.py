"""Write events/*.toml: every FSAE test and manoeuvre of fsae_mbs.events as a user's event
file (docs/event_files.md), from the procedures' defaults on the reference car.

Usage (from the repository root; rewrites the files in events/):
    python events/write_event_files.py
"""

import math
import sys
from pathlib import Path

import numpy as np

from fsae_mbs import load_vehicle
from fsae_mbs.drivers import (
    Constant,
    LeftPathAbort,
    Machine,
    Ramp,
    SpinAbort,
    SteeringLockAbort,
    Step,
    WheelLiftAbort,
)
from fsae_mbs.events import (
    AccelerationEvent,
    AckermannTest,
    BrakeTest,
    Skidpad,
    StepSteerSeries,
    TiltTest,
)
from fsae_mbs.events.brake_in_turn import BrakeInTurn
from fsae_mbs.events.constant_radius import ConstantRadiusTest
from fsae_mbs.events.j_turn import JTurn
from fsae_mbs.events.kerb_strike import KerbStrike
from fsae_mbs.events.lane_change import LaneChange
from fsae_mbs.events.power_on_off import PowerOnOff
from fsae_mbs.units import KPH

HERE = Path(__file__).resolve().parent
REFERENCE_CAR = HERE.parent / "vehicles" / "fsae_reference"
CHANNEL_KEYS = (("steering", "steering_wheel_deg", math.degrees(1.0)),
                ("throttle", "throttle", 1.0), ("brake", "brake", 1.0),
                ("clutch", "clutch", 1.0), ("gear", "gear", 1.0))  # fmt: skip


def number(value: float) -> str:
    """Full precision: the file plays exactly as the procedure."""
    return repr(float(value))


def control(item, factor: float) -> str:
    if isinstance(item, Machine):
        speed = item.target_speed_m_per_s
        extra = "" if speed is None else f", target_speed_kph = {number(speed / KPH)}"
        return f'{{ kind = "machine"{extra} }}'
    if isinstance(item, Constant):
        fields = f"value = {number(item.value * factor)}"
    elif isinstance(item, Step):
        fields = f"target = {number(item.target * factor)}, duration_s = {number(item.duration_s)}"
        fields += f", start_s = {number(item.start_s)}" if item.start_s else ""
    elif isinstance(item, Ramp):
        fields = f"rate_per_s = {number(item.rate_per_s * factor)}, value = {number(item.value)}"
        fields += f", start_s = {number(item.start_s)}" if item.start_s else ""
    else:
        raise TypeError(item)
    relative = ", relative = true" if item.relative else ""
    kind = type(item).__name__.lower()
    return f'{{ kind = "{kind}", {fields}{relative} }}'


def abort(item) -> str:
    if isinstance(item, SpinAbort):
        return (f'kind = "spin"\nmax_side_slip_deg = {number(item.max_side_slip_deg)}\n'
                f"min_speed_m_per_s = {number(item.min_speed_m_per_s)}\n"
                f"hold_s = {number(item.hold_s)}")  # fmt: skip
    if isinstance(item, LeftPathAbort):
        return f'kind = "left_path"\nmax_offset_m = {number(item.max_offset_m)}'
    if isinstance(item, WheelLiftAbort):
        return (f'kind = "wheel_lift"\nmin_normal_force_n = {number(item.min_normal_force_n)}\n'
                f"hold_s = {number(item.hold_s)}")  # fmt: skip
    if isinstance(item, SteeringLockAbort):
        return (f'kind = "steering_lock"\nlimit_deg = {number(item.limit_deg)}\n'
                f"lock_deg = {number(item.lock_deg)}")  # fmt: skip
    raise TypeError(item)


def condition(end) -> str:
    text = f'{{ signal = "{end.signal}", test = "{end.test}", value = {number(end.value)}'
    text += f", tolerance = {number(end.tolerance)}" if end.tolerance else ""
    text += f", hold_s = {number(end.hold_s)}" if end.hold_s else ""
    text += f', group = "{end.group}"' if end.group else ""
    return text + " }"


def event_toml(event, comment: str, path_lines: list[str], options: dict) -> str:
    lines = [f"# {line}" for line in comment.splitlines()]
    lines += ["schema_version = 1", f'name = "{event.name}"',
              f'description = "{event.description}"']  # fmt: skip
    lines += [f"{key} = {value}" for key, value in options.items()]
    lines += [f"initial_speed_kph = {number(event.initial_speed_m_per_s / KPH)}",
              f"initial_gear = {event.initial_gear}", "", "[road]",
              f'kind = "{event.road.kind}"',
              f"friction_scale = {number(event.road.friction_scale)}"]  # fmt: skip
    if event.road.parameters:
        inner = ", ".join(f"{k} = {number(v)}" for k, v in event.road.parameters.items())
        lines.append(f"parameters = {{ {inner} }}")
    lines += ["", *path_lines]
    for item in event.aborts:
        lines += ["", "[[aborts]]", abort(item)]
    for mini in event.mini_events:
        lines += ["", "[[mini_events]]", f'name = "{mini.name}"']
        for field, key, factor in CHANNEL_KEYS:
            lines.append(f"{key} = {control(getattr(mini, field), factor)}")
        lines.append("end = [" + ", ".join(condition(end) for end in mini.end) + "]")
        lines.append(f"max_duration_s = {number(mini.max_duration_s)}")
    return "\n".join(lines) + "\n"


def segments(*items) -> list[str]:
    parts = []
    for item in items:
        if item[0] == "straight":
            parts.append(f"{{ straight_m = {number(item[1])} }}")
        else:
            radius, angle = number(item[1]), number(item[2])
            parts.append(f"{{ arc_radius_m = {radius}, arc_angle_deg = {angle} }}")
    return ["[path]", "segments = [" + ", ".join(parts) + "]"]


def ackermann_path(test) -> list[str]:
    """The Ackermann test's circle (fsae_mbs.events.ackermann.AckermannTest.path)."""
    arc_m = test.speed_kph * KPH * test.max_time_s + 10.0
    return segments(("straight", 1.0), ("arc", test.radius_m, math.degrees(arc_m / test.radius_m)))


def constant_radius_path(test: ConstantRadiusTest) -> list[str]:
    """The constant-radius test's circle (ConstantRadiusTest.path)."""
    arc_m = test.end_speed_kph * KPH * test.end_time_s + 10.0
    return segments(("straight", 2.0), ("arc", test.radius_m, math.degrees(arc_m / test.radius_m)))


def main() -> int:
    vehicle = load_vehicle(REFERENCE_CAR)
    skid = Skidpad()
    lane = LaneChange()
    lane_csv = HERE / "lane_change_path.csv"
    x = np.arange(0.0, lane.length_m + 0.25, 0.25)
    rows = "\n".join(f"{a:.3f},{b:.6f}" for a, b in zip(x, lane.lane_centre_m(x), strict=True))
    lane_csv.write_text("x_m,y_m\n" + rows + "\n")
    bend = lambda p, turns: segments(("straight", p.straight_m), ("arc", p.radius_m, 360 * turns))  # noqa: E731
    files = {
        "tilt": (TiltTest().event(vehicle), [], "tilt"),
        "brake": (BrakeTest().event(vehicle), segments(("straight", 145.0)), "brake"),
        "acceleration": (
            AccelerationEvent().event(vehicle),
            segments(("straight", 200.0)),
            "acceleration",
        ),  # fmt: skip
        "ackermann": (
            AckermannTest().event(vehicle),
            ackermann_path(AckermannTest()),
            "ackermann",
        ),  # fmt: skip
        "skidpad": (
            skid.event(vehicle, 36.0 * KPH),
            segments(
                ("straight", skid.straight_m),
                ("arc", -skid.radius_m, 360.0),
                ("arc", skid.radius_m, 360.0),
                ("straight", skid.straight_m),
            ),
            "generic",
        ),  # fmt: skip
        "step_steer": (StepSteerSeries().event(vehicle), [], "step-steer"),
        "constant_radius": (
            ConstantRadiusTest().event(vehicle),
            constant_radius_path(ConstantRadiusTest()),
            "constant-radius",
        ),  # fmt: skip
        "lane_change": (
            lane.event(vehicle),
            ["[path]", f'file = "{lane_csv.name}"'],
            "lane-change",
        ),  # fmt: skip
        "j_turn": (JTurn().event(vehicle), [], "j-turn"),
        "power_on_off": (PowerOnOff().event(vehicle), bend(PowerOnOff(), 3.0), "power-on-off"),
        "brake_in_turn": (
            BrakeInTurn().event(vehicle),
            bend(BrakeInTurn(), 1.5),
            "brake-in-turn",
        ),  # fmt: skip
        "kerb_strike": (KerbStrike().event(vehicle), bend(KerbStrike(), 1.0), "kerb-strike"),
    }
    for stem, (event, path_lines, analysis) in files.items():
        note = f"{event.description}: the package's '{analysis}' procedure as an event file"
        if analysis == "generic":
            note = f"{event.description}: one skidpad run at a fixed entry speed (no search)"
        comment = (f"{note}.\nWritten by events/write_event_files.py from the defaults on the "
                   "reference car;\ncopy and edit (docs/event_files.md). Run: "
                   f"fsae-mbs event events/{stem}.toml VEHICLE_DIR")  # fmt: skip
        options = {"analysis": f'"{analysis}"'}
        (HERE / f"{stem}.toml").write_text(event_toml(event, comment, path_lines, options))
    return 0


if __name__ == "__main__":
    sys.exit(main())
