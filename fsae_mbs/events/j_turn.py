"""J-turn / step-steer response (docs/procedures.md, J-turn; after ISO 7401): at constant
speed, one quick steering-wheel step, then held; the response times to 90 % and to the
peak and the overshoots of yaw rate, side-slip and lateral acceleration, and the TB factor.

Passes when the run completes and the yaw rate settles (a response still moving at the
end of the hold has no steady value to measure against).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from fsae_mbs.drivers import Constant, Event, Machine, MiniEvent, Road, SpinAbort, Step, time_over
from fsae_mbs.events import analysis, bend
from fsae_mbs.events.definition import EventDefinition
from fsae_mbs.events.formatting import number
from fsae_mbs.events.procedure import road_friction, select_gear
from fsae_mbs.events.runner import EventRun, Verdict
from fsae_mbs.result import Outcome
from fsae_mbs.units import KPH, G

NAME = "j-turn"
#: The responses measured: summary prefix, trace key, factor to the reported unit.
RESPONSES = (("yaw_rate", "yaw_rate_rad_per_s", math.degrees(1.0), "deg_per_s"),
             ("side_slip", "side_slip_rad", math.degrees(1.0), "deg"),
             ("lat_acc", "ay_m_per_s2", 1.0, "m_per_s2"))  # fmt: skip


@dataclass(frozen=True)
class JTurn:
    """60 km/h held by the speed controller; a 1 s straight, then a steering-wheel step of
    10 deg to the left in 0.05 s (200 deg/s), held 3 s."""

    speed_kph: float = 60.0
    steering_wheel_deg: float = 10.0
    step_time_s: float = 0.05
    lead_in_s: float = 1.0
    hold_s: float = 3.0
    steady_window_s: float = 0.5  #: the steady values: means over the end of the hold
    max_steady_spread_deg_per_s: float = 1.0  #: yaw-rate spread there for a steady response
    max_side_slip_deg: float = 25.0
    road_friction: float | None = None  #: None: the vehicle's road
    gear: int | None = None

    def quick(self) -> JTurn:
        return dataclasses.replace(self, lead_in_s=0.5, hold_s=2.0)

    @property
    def end_time_s(self) -> float:
        """How long the model may run, s."""
        return self.lead_in_s + self.hold_s + 1.0

    def event(self, vehicle) -> Event:
        speed = self.speed_kph * KPH
        gear = self.gear or select_gear(vehicle.powertrain, speed)
        held = dict(throttle=Machine(speed), brake=Machine(speed), clutch=Constant(0.0),
                    gear=Constant(gear))  # fmt: skip
        straight = MiniEvent("straight", (time_over(self.lead_in_s),), steering=Constant(0.0),
                             **held)  # fmt: skip
        step = Step(math.radians(self.steering_wheel_deg), self.step_time_s)
        turn = MiniEvent("turn", (time_over(self.hold_s),), steering=step,
                         max_duration_s=self.hold_s + 1.0, **held)  # fmt: skip
        return Event(
            NAME, (straight, turn), aborts=(SpinAbort(self.max_side_slip_deg),),
            initial_speed_m_per_s=speed, initial_gear=gear,
            road=Road(friction_scale=road_friction(self, vehicle)),
            description=f"J-turn: {self.steering_wheel_deg:g} deg step at {self.speed_kph:g} km/h",
        )  # fmt: skip


def judge(verdict: Verdict, summary: dict, run: EventRun) -> Verdict:
    """Failed when the yaw rate did not settle by the end of the hold."""
    spread = summary["yaw_rate_steady_spread_deg_per_s"]
    if verdict.passed and (spread is None or spread > run.procedure.max_steady_spread_deg_per_s):
        verdict.fail(f"the yaw rate did not settle (spread {number(spread, '{:.2f}')} deg/s)")
    return verdict


def figures(run: EventRun) -> dict:
    """Per response: steady value, peak, response times, overshoot; the TB factor."""
    output, procedure = run.output, run.procedure
    trace = output.trace
    turn = bend.record(output, "turn")
    values: dict = {"speed_kph": procedure.speed_kph,
                    "steering_wheel_deg": procedure.steering_wheel_deg}  # fmt: skip
    keys = [f"{prefix}_{item}" for prefix, _, _, unit in RESPONSES
            for item in (f"steady_{unit}", f"peak_{unit}", "response_time_s",
                         "peak_response_time_s", "overshoot")]  # fmt: skip
    values.update(dict.fromkeys(keys))
    extra = ("tb_factor_s_deg", "yaw_rate_gain_per_s", "yaw_rate_steady_spread_deg_per_s",
             "reference_time_s", "lat_acc_steady_g")  # fmt: skip
    values.update(dict.fromkeys(extra))
    if turn is None or turn.end_time_s is None:
        return values
    time_s = trace["time_s"]
    inside = time_s >= turn.start_time_s
    time_s = time_s[inside]
    reference = turn.start_time_s + 0.5 * procedure.step_time_s  # half the step (smooth step)
    values["reference_time_s"] = reference
    for prefix, key, factor, unit in RESPONSES:
        response = analysis.step_response(time_s, factor * trace[key][inside], reference,
                                          procedure.steady_window_s, min_steady=0.05)  # fmt: skip
        values[f"{prefix}_steady_{unit}"] = response["steady"]
        values[f"{prefix}_peak_{unit}"] = response["peak"]
        for item in ("response_time_s", "peak_response_time_s", "overshoot"):
            values[f"{prefix}_{item}"] = response[item]
    yaw_deg = np.degrees(trace["yaw_rate_rad_per_s"][inside])
    values["yaw_rate_steady_spread_deg_per_s"] = analysis.steady_spread(
        time_s, yaw_deg, float(time_s[-1]), procedure.steady_window_s
    )
    steady_yaw = math.radians(values["yaw_rate_steady_deg_per_s"])
    values["yaw_rate_gain_per_s"] = steady_yaw / math.radians(procedure.steering_wheel_deg)
    peak_time = values["yaw_rate_peak_response_time_s"]
    slip = values["side_slip_steady_deg"]
    values["tb_factor_s_deg"] = None if peak_time is None else peak_time * abs(slip)
    values["lat_acc_steady_g"] = values["lat_acc_steady_m_per_s2"] / G
    return values


def key_figures(summary: dict) -> str:
    """The J-turn line of the events table."""
    return (
        f"yaw T90 {number(summary.get('yaw_rate_response_time_s'), '{:.3f}')} s, "
        f"Tpeak {number(summary.get('yaw_rate_peak_response_time_s'), '{:.3f}')} s, "
        f"O {number(summary.get('yaw_rate_overshoot'), '{:.3f}')}, "
        f"TB {number(summary.get('tb_factor_s_deg'), '{:.3f}')} s deg"
    )


def write_plots(outcome: Outcome, folder: Path) -> list[Path]:
    """``j_turn.png``: inputs and responses against time, the reference time marked."""
    mark = outcome.summary.get("reference_time_s")
    return bend.motion_plot(outcome, folder, "j_turn.png",
                            "J-turn (ISO 7401 step steer)", [mark])  # fmt: skip


EVENT = EventDefinition(
    name=NAME,
    title="step steer: response times, overshoots, TB factor",
    procedure=JTurn,
    analysis=figures,
    verdict=judge,
    key_figures=key_figures,
    plots=write_plots,
    progress_line=lambda p: f"j-turn: {p.steering_wheel_deg:g} deg at {p.speed_kph:g} km/h",
    order=130,
)
