"""Hairpin: at a low constant speed, the steering wheel stepped to the left and held; the
steady turn's lateral acceleration, yaw rate, radius and side-slip.

A team's own event, declared as fsae_mbs declares its own (``EVENT`` below) and registered
by this package's entry point: ``fsae-mbs event hairpin VEHICLE_DIR``. ISO 8855: a left
turn has a positive steering-wheel angle, yaw rate and lateral acceleration. Passes when
the run completes (a spin fails it).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import Constant, Event, Machine, MiniEvent, Road, SpinAbort, Step, time_over
from fsae_mbs.events import analysis, plots
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction, select_gear
from fsae_mbs.events.runner import EventRun
from fsae_mbs.units import KPH, G


@dataclass(frozen=True)
class Hairpin:
    """15 km/h held by the speed controller; a 1 s straight, then the steering wheel to
    90 deg left in 0.3 s, held 4 s."""

    speed_kph: float = 15.0
    steering_wheel_deg: float = 90.0
    step_time_s: float = 0.3
    lead_in_s: float = 1.0
    hold_s: float = 4.0
    steady_window_s: float = 1.0  #: the steady figures: means over the end of the hold
    road_friction: float | None = None  #: None: the vehicle's road

    def quick(self) -> Hairpin:
        return dataclasses.replace(self, lead_in_s=0.5, hold_s=2.0, steady_window_s=0.5)

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return self.lead_in_s + self.hold_s + 1.0

    def event(self, vehicle) -> Event:
        speed = self.speed_kph * KPH
        gear = select_gear(vehicle.powertrain, speed)
        held = dict(throttle=Machine(speed), brake=Machine(speed), clutch=Constant(0.0),
                    gear=Constant(gear))  # fmt: skip
        straight = MiniEvent("straight", (time_over(self.lead_in_s),), steering=Constant(0.0),
                             **held)  # fmt: skip
        turn = MiniEvent(
            "hairpin", (time_over(self.hold_s),),
            steering=Step(math.radians(self.steering_wheel_deg), self.step_time_s),
            max_duration_s=self.hold_s + 1.0, **held,
        )  # fmt: skip
        return Event(
            "hairpin", (straight, turn), aborts=(SpinAbort(),),
            initial_speed_m_per_s=speed, initial_gear=gear,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"hairpin: {self.steering_wheel_deg:g} deg at {self.speed_kph:g} km/h",
        )  # fmt: skip


def figures(run: EventRun) -> dict:
    """Means over the end of the hold: speed, lateral acceleration, yaw rate, the radius
    v / r, side-slip and steering-wheel angle."""
    trace = run.output.trace

    def steady(key: str) -> float:
        end = float(trace["time_s"][-1])
        return analysis.steady_mean(trace["time_s"], trace[key], end, run.procedure.steady_window_s)

    speed, yaw_rate, lat_acc = (steady(key) for key in ("speed_m_per_s", "yaw_rate_rad_per_s",
                                                         "ay_m_per_s2"))  # fmt: skip
    return {
        "steady_speed_m_per_s": speed,
        "steady_lat_acc_m_per_s2": lat_acc,
        "steady_lat_acc_g": lat_acc / G,
        "steady_yaw_rate_rad_per_s": yaw_rate,
        "turn_radius_m": speed / yaw_rate if abs(yaw_rate) > 1e-6 else None,
        "steady_side_slip_deg": math.degrees(steady("side_slip_rad")),
        "steady_steering_wheel_deg": math.degrees(steady("steering_wheel_rad")),
    }


def key_figures(summary: dict) -> str:
    """The hairpin's line of the events table."""
    return (
        f"a_y {number(summary.get('steady_lat_acc_g'), '{:.2f}')} g, "
        f"R {number(summary.get('turn_radius_m'), '{:.1f}')} m"
    )


def write_plots(outcome, folder: Path) -> list[Path]:
    """``hairpin.png``: steering-wheel angle, yaw rate and lateral acceleration."""
    trace = outcome.channels.get("driver_trace")
    if trace is None:
        return []
    series = {
        "steering wheel [deg]": np.degrees(trace["steering_wheel_rad"]),
        "yaw rate [deg/s]": np.degrees(trace["yaw_rate_rad_per_s"]),
        "lat. acc. [g]": trace["ay_m_per_s2"] / G,
    }
    return [plots.time_plot(trace["time_s"], series, Path(folder) / "hairpin.png", "Hairpin")]


EVENT = EventDefinition(
    name="hairpin",
    title="hairpin: steady turn at 15 km/h, steering wheel held at 90 deg",
    procedure=Hairpin,
    analysis=figures,
    key_figures=key_figures,
    plots=write_plots,
    progress_line=lambda p: f"hairpin: {p.steering_wheel_deg:g} deg at {p.speed_kph:g} km/h",
)
